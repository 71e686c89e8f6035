// Actuator hardware of the spacecraft: the four on/off jets and the four reaction wheels.
// Geometry is in BODY axes; lever arms are taken from the centre of mass.
#pragma once

#include <array>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Four constant-thrust on/off jets (report section 6.1, docs/model.md "Actuators").
struct JetSet {
  double thrust_N = 0.0;              ///< thrust of one open jet [N]
  double isp_s = 0.0;                 ///< specific impulse [s]
  double min_impulse_bit_Ns = 0.0;    ///< smallest impulse a jet can deliver [N s]
  std::array<Vec3, 4> position_B{};   ///< nozzle position from the CoM, BODY [m]
  std::array<Vec3, 4> direction_B{};  ///< unit thrust direction, BODY
  Mat34 force_B = Mat34::Zero();      ///< column j: force of jet j when open, BODY [N]
  Mat34 torque_B = Mat34::Zero();     ///< T_thr, column j: torque of jet j about CoM, BODY [N m]
  /// A latch valve upstream of every jet is fitted (beyond the report): closing it stops
  /// every jet, one stuck open included (actuators/jets/latch_valve)
  bool latch_valve = false;

  /// Propellant mass flow of one open jet, F / (Isp g0) [kg/s].
  double massFlowPerJet_kg_s() const { return thrust_N / (isp_s * kStandardGravity_m_s2); }
};

/// Four reaction wheels (report section 6.2).
struct WheelSet {
  Mat34 A_rw = Mat34::Zero();       ///< column i: spin axis of wheel i, BODY (unit)
  Mat43 A_rw_pinv = Mat43::Zero();  ///< Moore-Penrose pseudo-inverse A^T (A A^T)^-1
  double max_torque_Nm = 0.0;       ///< per-wheel torque limit |h_dot_i| [N m]
  double max_momentum_Nms = 0.0;    ///< per-wheel momentum limit |h_i| [N m s]
};

/// What a wheel can do over one tick of dt_s, used by the truth (what the hardware does) and
/// by the allocator (what it commands), so both agree: each |h_dot_i| <= max_torque_Nm, then
/// h_i + h_dot_i dt_s is kept within +-max_momentum_Nms (a wheel already beyond the limit may
/// only move back toward it). Both steps only shrink |h_dot_i|. Throws std::invalid_argument
/// when dt_s is not positive.
Vec4 limitWheelRates(const Vec4& h_dot_cmd_Nm, const Vec4& h_rw_Nms, const WheelSet& wheels,
                     double dt_s);

/// The torque the actuators deliver to the body over a tick, T_p = T_jets - A h_dot - w x A h
/// (BODY, N m; docs/model.md "Attitude determination", the T_p of the observer), with
/// A_h_B = A_RW h: the truth (what the hardware did) and the allocator (what it commands) use
/// this one definition.
inline Vec3 deliveredTorque_B(const Vec3& T_jets_B, const WheelSet& wheels, const Vec4& h_dot_rw_Nm,
                              const Vec3& omega_B, const Vec3& A_h_B) {
  return T_jets_B - wheels.A_rw * h_dot_rw_Nm - omega_B.cross(A_h_B);
}

/// The scalar keys of "actuators/jets/..." and "actuators/wheels/..." and their bounds;
/// makeJetSet and makeWheelSet check their arguments against them.
const ParamTable<JetSet>& jetSetTable();
const ParamTable<WheelSet>& wheelSetTable();

/// Build the jet set from its datasheet values. positions_G are from the geometric
/// centre (as in the report's table 7), inclinations_rad are the table-7 angles
/// (thrust direction d = [0, -cos(delta), sin(delta)]), com_G is the centre of mass from
/// the geometric centre. Throws std::invalid_argument on non-physical values.
JetSet makeJetSet(double thrust_N, double isp_s, double min_impulse_bit_Ns,
                  const std::array<Vec3, 4>& positions_G,
                  const std::array<double, 4>& inclinations_rad, const Vec3& com_G);

/// Build the wheel set from spin axes (normalised here) and limits. Throws
/// std::invalid_argument when the axes do not span 3-D space (singular A A^T) or a limit
/// is not positive.
WheelSet makeWheelSet(const std::array<Vec3, 4>& axes_B, double max_torque_Nm,
                      double max_momentum_Nms);

/// Load "actuators/jets/..." and "actuators/wheels/..." (see config/actuators.yaml). Every
/// child map of jets/wheels other than their scalar keys is one unit; exactly 4 are required,
/// taken in sorted name order. Throws ConfigError naming the key.
JetSet loadJetSet(const ParamReader& actuators, const Vec3& com_G);
WheelSet loadWheelSet(const ParamReader& actuators);

}  // namespace adcs
