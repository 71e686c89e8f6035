// On-board guidance of the flight software: what it knows about the orbit and the Sun
// without looking at the truth (docs/architecture.md "Node graph"): the configured orbit and Sun
// models propagated on board, the eclipse state, pericenter passages and the LVLH and SUN
// target frames with their angular velocities.
#pragma once

#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/common/kepler.h"
#include "cubesat_adcs/core/common/sun.h"

namespace adcs {

struct GuidanceSample {
  double t_s = 0.0;
  Vec3 r_N = Vec3::Zero();  ///< on-board position, ECI [m]
  Vec3 v_N = Vec3::Zero();  ///< on-board velocity, ECI [m/s]
  double true_anomaly_rad = 0.0;
  Vec3 sun_dir_N = Vec3::UnitX();   ///< unit vector to the Sun, ECI
  bool sunlit = true;               ///< lit fraction above one half
  bool pericenter_crossed = false;  ///< a pericenter passage in (previous call, t]
  Mat3 A_LN = Mat3::Identity();     ///< ECI -> LVLH (Earth-pointing target)
  Vec3 omega_LN_L = Vec3::Zero();   ///< LVLH rate, LVLH axes [rad/s]
  Mat3 A_SN = Mat3::Identity();     ///< ECI -> SUN (Sun-pointing target)
  Vec3 omega_SN_S = Vec3::Zero();   ///< SUN frame rate, SUN axes [rad/s] (docs/model.md)
};

class OnboardGuidance {
 public:
  OnboardGuidance(const OrbitParams& orbit, const SunParams& sun, const MissionClock& clock);
  /// Guidance at t. Not const: the Sun ephemeris caches knots and pericenter detection
  /// remembers the previous call's time.
  GuidanceSample at(double t_s);
  const KeplerOrbit& orbit() const { return orbit_; }

 private:
  KeplerOrbit orbit_;
  SunModel sun_;
  double year_rate_rad_s_;
  double last_t_s_;
  bool have_last_ = false;
};

}  // namespace adcs
