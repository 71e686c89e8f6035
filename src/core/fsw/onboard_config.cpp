#include "cubesat_adcs/core/fsw/onboard_config.h"

#include <stdexcept>

#include "cubesat_adcs/core/common/shared_config.h"

namespace adcs {

OnboardConfig loadOnboardConfig(const MapParamSource& config) {
  const MapParamSource source = sideView(config, ConfigSide::kOnboard);
  OnboardConfig c;
  static_cast<SharedConfig&>(c) = loadSharedConfig(source);
  c.sun = loadSunParams(ParamReader(source, "environment"), c.orbit.earth_radius_m);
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
  return c;
}

}  // namespace adcs
