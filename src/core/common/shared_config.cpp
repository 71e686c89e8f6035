#include "cubesat_adcs/core/common/shared_config.h"

#include <stdexcept>

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

SharedConfig loadSharedConfig(const ParamSource& source) {
  SharedConfig c;
  const ParamReader mission(source, "mission");
  c.epoch_utc = mission.text("epoch_utc");
  try {
    parseIso8601(c.epoch_utc);
  } catch (const std::invalid_argument& e) {
    mission.fail("epoch_utc", e.what());
  }
  c.control_period_s =
      mission.bounded("control_period_s", Bounds::closed(kMinControlPeriod_s, kMaxControlPeriod_s));
  c.spacecraft = loadSpacecraft(ParamReader(source, "spacecraft"));
  const ParamReader actuators(source, "actuators");
  c.jets = loadJetSet(actuators, c.spacecraft.com_G);
  c.wheels = loadWheelSet(actuators);
  c.orbit = loadOrbitParams(ParamReader(source, "orbit"));
  try {
    KeplerOrbit check(c.orbit);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("orbit: ") + e.what());
  }
  const ParamReader sensors(source, "sensors");
  c.gyro = loadGyroParams(sensors);
  c.star_tracker = loadStarTrackerParams(sensors, c.orbit.earth_radius_m);
  checkSensorRates(sensors, c.gyro, c.star_tracker, c.control_period_s);
  return c;
}

}  // namespace adcs
