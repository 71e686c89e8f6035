#include "cubesat_adcs/core/common/actuator_config.h"

#include <stdexcept>

namespace adcs {

ActuatorConfig parseActuatorConfig(const std::string& name) {
  if (name == "jets") return ActuatorConfig::kJets;
  if (name == "wheels_and_jets") return ActuatorConfig::kWheelsAndJets;
  throw std::invalid_argument("actuator config: must be 'jets' or 'wheels_and_jets', got '" + name +
                              "'");
}

std::string toString(ActuatorConfig config) {
  return config == ActuatorConfig::kJets ? "jets" : "wheels_and_jets";
}

}  // namespace adcs
