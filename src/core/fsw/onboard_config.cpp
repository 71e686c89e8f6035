#include "cubesat_adcs/core/fsw/onboard_config.h"

#include <stdexcept>

#include "cubesat_adcs/core/common/epoch.h"

namespace adcs {

OnboardConfig loadOnboardConfig(const MapParamSource& config) {
  const MapParamSource source = sideView(config, ConfigSide::kOnboard);
  OnboardConfig c;
  const ParamReader mission(source, "mission");
  c.epoch_utc = mission.text("epoch_utc");
  try {
    parseIso8601(c.epoch_utc);
  } catch (const std::invalid_argument& e) {
    mission.fail("epoch_utc", e.what());
  }
  c.control_period_s = mission.inRange("control_period_s", 1e-4, 10.0);
  c.spacecraft = loadSpacecraft(ParamReader(source, "spacecraft"));
  const ParamReader act(source, "actuators");
  c.jets = loadJetSet(act, c.spacecraft.com_G);
  c.wheels = loadWheelSet(act);
  c.orbit = loadOrbitParams(ParamReader(source, "orbit"));
  try {
    KeplerOrbit check(c.orbit);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("orbit: ") + e.what());
  }
  c.sun = loadSunParams(ParamReader(source, "environment"), c.orbit.earth_radius_m);
  const ParamReader sensors(source, "sensors");
  c.gyro = loadGyroParams(sensors);
  c.star_tracker = loadStarTrackerParams(sensors, c.orbit.earth_radius_m);
  c.estimator = loadEstimatorParams(ParamReader(source, "estimator"));
  // The filter's noise model is the on-board sensor datasheet.
  c.estimator.mekf.gyro_arw_rad_sqrt_s = c.gyro.arw_rad_sqrt_s;
  c.estimator.mekf.gyro_rrw_rad_s_sqrt_s = c.gyro.rrw_rad_s_sqrt_s;
  c.estimator.mekf.star_sigma_rad = c.star_tracker.sigma_rad;
  try {
    validate(c.estimator.mekf);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("estimator/mekf: ") + e.what());
  }
  const ParamReader control(source, "control");
  c.control = loadControlParams(control);
  c.modes = loadModeParams(control);
  const ParamReader allocation(source, "allocation");
  c.allocation = loadAllocationParams(allocation);
  c.fault_detection = loadFaultDetectionParams(allocation);
  checkSensorRates(sensors, c.gyro, c.star_tracker, c.control_period_s);
  return c;
}

}  // namespace adcs
