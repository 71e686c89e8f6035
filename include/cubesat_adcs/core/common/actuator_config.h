// The two actuator configurations of the report (section 9): which actuators track the
// commanded control torque T_c.
#pragma once

#include <string>

namespace adcs {

/// Which actuators track T_c (the two configurations of the report, section 9).
enum class ActuatorConfig {
  kJets,           ///< jets only: T_c goes to jet selection, wheels hold h_dot = 0
  kWheelsAndJets,  ///< wheels track T_c; jets fire only while desaturating
};

/// "jets" or "wheels_and_jets"; throws std::invalid_argument otherwise.
ActuatorConfig parseActuatorConfig(const std::string& name);
/// Inverse of parseActuatorConfig: "jets" or "wheels_and_jets".
std::string toString(ActuatorConfig config);

}  // namespace adcs
