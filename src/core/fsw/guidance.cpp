#include "cubesat_adcs/core/fsw/guidance.h"

#include "cubesat_adcs/core/common/frames.h"

namespace adcs {

OnboardGuidance::OnboardGuidance(const OrbitParams& orbit, const SunParams& sun,
                                 const MissionClock& clock)
    : orbit_(orbit),
      sun_(sun, clock),
      year_rate_rad_s_(kTwoPi / sun.year_length_s),
      last_t_s_(0.0) {}

GuidanceSample OnboardGuidance::at(double t_s) {
  GuidanceSample g;
  g.t_s = t_s;
  const OrbitState o = orbit_.at(t_s);
  g.r_N = o.r_N;
  g.v_N = o.v_N;
  g.true_anomaly_rad = o.true_anomaly_rad;
  const Vec3 sun_N = sun_.position_N(t_s);
  g.sun_dir_N = sun_N.normalized();
  g.sunlit = sun_.litFraction(o.r_N, sun_N) > 0.5;
  g.pericenter_crossed = have_last_ && orbit_.pericenterBetween(last_t_s_, t_s);
  last_t_s_ = t_s;
  have_last_ = true;
  g.A_LN = A_LN(o.r_N, o.v_N);
  g.omega_LN_L = omega_LN_L(o.r_N, o.v_N);
  g.A_SN = A_SN(g.sun_dir_N, g.A_LN.row(1).transpose());
  g.omega_SN_S = Vec3(0.0, year_rate_rad_s_, 0.0);
  return g;
}

}  // namespace adcs
