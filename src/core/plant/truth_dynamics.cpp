#include "cubesat_adcs/core/plant/truth_dynamics.h"

#include <cmath>
#include <stdexcept>

#include "cubesat_adcs/core/common/rotations.h"

namespace adcs {

namespace {
// One Newton step of the polar decomposition: quadratic convergence near a rotation.
Mat3 reorthonormalize(const Mat3& A) {
  const Mat3 B = 1.5 * A - 0.5 * A * A.transpose() * A;
  return isRotation(B, 1e-6) ? B : orthonormalize(A);
}
}  // namespace

TruthDynamics::TruthDynamics(const Spacecraft& sc, const JetSet& jets, const WheelSet& wheels,
                             Environment& environment, const TorqueSet& torques,
                             std::uint64_t run_seed, int substeps)
    : sc_(sc),
      jets_(jets),
      wheels_(wheels),
      env_(environment),
      torques_(torques),
      dipole_noise_(makeGenerator(run_seed, "truth/dipole_activity")),
      substeps_(substeps) {
  if (substeps < 1) throw std::invalid_argument("truth: substeps must be at least 1");
}

TruthState TruthDynamics::initialState(double t0_s, const Mat3& A_BN, const Vec3& omega_BN_B,
                                       const Vec4& h_rw_Nms) {
  if (!isRotation(A_BN, 1e-6)) throw std::invalid_argument("truth: initial A_BN is not a rotation");
  if (!omega_BN_B.allFinite() || !h_rw_Nms.allFinite()) {
    throw std::invalid_argument("truth: initial rate and wheel momenta must be finite");
  }
  TruthState s;
  s.t_s = t0_s;
  s.A_BN = orthonormalize(A_BN);
  s.omega_BN_B = omega_BN_B;
  s.h_rw_Nms = h_rw_Nms;
  const double sigma = sc_.dipole_noise_sigma_Am2;
  for (int i = 0; i < 3; ++i) s.dipole_activity_B(i) = sigma * dipole_noise_.normal();
  have_cached_ = false;
  return s;
}

TruthDynamics::Deriv TruthDynamics::derivative(const EnvironmentSample& e, const Mat3& A,
                                               const Vec3& w, const Vec4& h, const Vec4& h_dot,
                                               const Vec3& T_jets, const Vec3& dipole_B) const {
  const Vec3 T_ext = env_.torques(e, sc_, A, dipole_B, torques_).total_B();
  const Vec3 H_B = sc_.inertia_B * w + wheels_.A_rw * h;
  Deriv d;
  d.A_dot = -skew(w) * A;
  d.omega_dot = sc_.inertia_inv_B * (T_ext + T_jets - w.cross(H_B) - wheels_.A_rw * h_dot);
  return d;
}

const EnvironmentSample& TruthDynamics::environmentAt(double t_s) {
  // Tolerance: callers may count time as k * dt while steps add dt (1 ulp apart).
  if (!have_cached_ || std::abs(cached_.t_s - t_s) > 1e-9) {
    cached_ = env_.sample(t_s);
    have_cached_ = true;
  }
  return cached_;
}

ActuatorEffect TruthDynamics::step(TruthState& s, double dt, const ActuatorCommand& u) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("truth: dt must be positive");
  ActuatorEffect eff;
  for (int j = 0; j < 4; ++j) {
    if (u.jet_on[static_cast<std::size_t>(j)]) {
      eff.T_jets_B += jets_.torque_B.col(j);
      ++eff.jets_open;
    }
  }
  eff.h_dot_rw_Nm = limitWheelRates(u.h_dot_rw_Nm, s.h_rw_Nms, wheels_, dt);

  // Dipole activity: exact discretisation of the first-order Gauss-Markov process.
  if (sc_.dipole_noise_sigma_Am2 > 0.0) {
    const double phi = std::exp(-dt / sc_.dipole_noise_tau_s);
    const double q = sc_.dipole_noise_sigma_Am2 * std::sqrt(1.0 - phi * phi);
    for (int i = 0; i < 3; ++i)
      s.dipole_activity_B(i) = phi * s.dipole_activity_B(i) + q * dipole_noise_.normal();
  }
  const Vec3 dipole_B = sc_.residual_dipole_B + s.dipole_activity_B;

  const EnvironmentSample e0 = environmentAt(s.t_s);
  const EnvironmentSample e1 = env_.sample(s.t_s + dt);
  const double h_sub = dt / substeps_;
  const Vec4& hd = eff.h_dot_rw_Nm;
  for (int k = 0; k < substeps_; ++k) {
    const double f0 = static_cast<double>(k) / substeps_;
    const double f1 = static_cast<double>(k + 1) / substeps_;
    const EnvironmentSample ea = (k == 0) ? e0 : blend(e0, e1, f0);
    const EnvironmentSample em = blend(e0, e1, 0.5 * (f0 + f1));
    const EnvironmentSample& eb = (k + 1 == substeps_) ? e1 : blend(e0, e1, f1);
    const Mat3& A = s.A_BN;
    const Vec3& w = s.omega_BN_B;
    const Vec4& h = s.h_rw_Nms;
    const Deriv k1 = derivative(ea, A, w, h, hd, eff.T_jets_B, dipole_B);
    const Deriv k2 = derivative(em, A + 0.5 * h_sub * k1.A_dot, w + 0.5 * h_sub * k1.omega_dot,
                                h + 0.5 * h_sub * hd, hd, eff.T_jets_B, dipole_B);
    const Deriv k3 = derivative(em, A + 0.5 * h_sub * k2.A_dot, w + 0.5 * h_sub * k2.omega_dot,
                                h + 0.5 * h_sub * hd, hd, eff.T_jets_B, dipole_B);
    const Deriv k4 = derivative(eb, A + h_sub * k3.A_dot, w + h_sub * k3.omega_dot, h + h_sub * hd,
                                hd, eff.T_jets_B, dipole_B);
    s.A_BN = reorthonormalize(A + (h_sub / 6.0) *
                                      (k1.A_dot + 2.0 * k2.A_dot + 2.0 * k3.A_dot + k4.A_dot));
    s.omega_BN_B =
        w + (h_sub / 6.0) * (k1.omega_dot + 2.0 * k2.omega_dot + 2.0 * k3.omega_dot + k4.omega_dot);
    s.h_rw_Nms = h + h_sub * hd;
  }
  s.t_s += dt;
  s.propellant_used_kg += eff.jets_open * jets_.massFlowPerJet_kg_s() * dt;
  cached_ = e1;
  have_cached_ = true;
  return eff;
}

DisturbanceTorques TruthDynamics::disturbances(const TruthState& s) {
  const Vec3 dipole_B = sc_.residual_dipole_B + s.dipole_activity_B;
  return env_.torques(environmentAt(s.t_s), sc_, s.A_BN, dipole_B, torques_);
}

Vec3 TruthDynamics::angularMomentum_N(const TruthState& s) const {
  return s.A_BN.transpose() * (sc_.inertia_B * s.omega_BN_B + wheels_.A_rw * s.h_rw_Nms);
}

double TruthDynamics::kineticEnergy_J(const TruthState& s) const {
  return 0.5 * s.omega_BN_B.dot(sc_.inertia_B * s.omega_BN_B);
}

}  // namespace adcs
