#include "cubesat_adcs/bridge/ground/msg_conversions.h"

#include <cstring>
#include <vector>

namespace adcs::bridge {

cubesat_adcs::MissionMetadata metadataMsg(const PlantConfig& plant, const MapParamSource& params,
                                          const std::string& actuators,
                                          const std::string& software_version,
                                          const ros::Time& stamp) {
  cubesat_adcs::MissionMetadata m;
  m.header.stamp = stamp;
  m.software_version = software_version;
  m.epoch_utc = plant.epoch_utc;
  m.control_period = plant.control_period_s;
  m.duration = plant.duration_s();
  m.orbit_period = plant.orbitPeriod_s();
  m.seed = plant.mission.seed;
  m.actuators = actuators;
  m.wheel_max_momentum = plant.wheels.max_momentum_Nms;
  m.jet_thrust = plant.jets.thrust_N;
  m.plant_config_yaml = toText(sideView(params, ConfigSide::kPlant));
  m.onboard_config_yaml = toText(sideView(params, ConfigSide::kOnboard));
  return m;
}

ros::Time headerStamp(const topic_tools::ShapeShifter& m) {
  std::vector<std::uint8_t> buf(m.size());
  ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
  m.write(out);
  if (buf.size() < 12) return ros::Time();
  std::uint32_t secs = 0, nsecs = 0;
  std::memcpy(&secs, buf.data() + 4, 4);
  std::memcpy(&nsecs, buf.data() + 8, 4);
  return ros::Time(secs, nsecs);
}

}  // namespace adcs::bridge
