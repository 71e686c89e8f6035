// Truth rigid-body dynamics with four reaction wheels and four jets (docs/model.md
// "Actuators": the full coupled form), fixed-step RK4 with the DCM re-orthonormalised
// after every step. The actuator command is held over the step.
#pragma once

#include <array>
#include <cstdint>

#include "cubesat_adcs/core/common/actuators.h"
#include "cubesat_adcs/core/common/interfaces.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/common/spacecraft.h"
#include "cubesat_adcs/core/plant/environment.h"

namespace adcs {

struct TruthState {
  double t_s = 0.0;                ///< sim time since the epoch [s]
  Mat3 A_BN = Mat3::Identity();    ///< attitude, ECI -> BODY
  Vec3 omega_BN_B = Vec3::Zero();  ///< body rate w.r.t. ECI, BODY [rad/s]
  Vec4 h_rw_Nms = Vec4::Zero();    ///< wheel momenta along their axes [N m s]
  double propellant_used_kg = 0.0;
  Vec3 dipole_activity_B = Vec3::Zero();  ///< Gauss-Markov part of the dipole [A m^2]
};

/// What the actuators actually did over a step (after hardware limits and faults).
struct ActuatorEffect {
  Vec3 T_jets_B = Vec3::Zero();     ///< jet torque about the CoM [N m]
  Vec4 h_dot_rw_Nm = Vec4::Zero();  ///< applied wheel momentum rates [N m]
  int jets_open = 0;
};

class TruthDynamics {
 public:
  /// `substeps` RK4 steps per call of step(); the environment is sampled once per call
  /// (start and end) and blended inside.
  TruthDynamics(const Spacecraft& sc, const JetSet& jets, const WheelSet& wheels,
                Environment& environment, const TorqueSet& torques, std::uint64_t run_seed,
                int substeps = 1);

  /// Initial state: A_BN, omega, wheel momenta at t0; the dipole activity is drawn from its
  /// stationary distribution.
  TruthState initialState(double t0_s, const Mat3& A_BN, const Vec3& omega_BN_B,
                          const Vec4& h_rw_Nms);

  /// Advance the state by dt with the command held. Returns what the actuators did.
  ActuatorEffect step(TruthState& s, double dt_s, const ActuatorCommand& u);

  /// Disturbance torques at the state's time and attitude (for logging).
  DisturbanceTorques disturbances(const TruthState& s);
  /// The environment sample at the state's time (cached from the last step).
  const EnvironmentSample& environmentAt(double t_s);

  /// Total angular momentum (body + wheels) in ECI [N m s].
  Vec3 angularMomentum_N(const TruthState& s) const;
  /// Kinetic energy of the rigid body, 1/2 w.I w [J]. With the wheels held (h_dot = 0) and
  /// no external torque it is conserved, since w . (w x H) = 0.
  double kineticEnergy_J(const TruthState& s) const;

  const Spacecraft& spacecraft() const { return sc_; }
  const JetSet& jets() const { return jets_; }
  const WheelSet& wheels() const { return wheels_; }
  Environment& environment() { return env_; }
  const TorqueSet& torqueSet() const { return torques_; }

 private:
  struct Deriv {
    Mat3 A_dot;
    Vec3 omega_dot;
  };
  Deriv derivative(const EnvironmentSample& e, const Mat3& A, const Vec3& w, const Vec4& h,
                   const Vec4& h_dot, const Vec3& T_jets, const Vec3& dipole_B) const;

  Spacecraft sc_;
  JetSet jets_;
  WheelSet wheels_;
  Environment& env_;
  TorqueSet torques_;
  NormalSource dipole_noise_;
  int substeps_;
  EnvironmentSample cached_;
  bool have_cached_ = false;
};

}  // namespace adcs
