#include "cubesat_adcs/core/mission/desaturation_log.h"

#include <cmath>
#include <cstdio>

namespace adcs {

void DesaturationLog::add(const TickRecord& r) {
  const bool desaturating = r.command.mode == Mode::DESATURATION;
  const Vec3 h_B = A_rw_ * r.truth.h_rw_Nms;
  if (desaturating && !in_window_) {
    in_window_ = true;
    open_.t_start_s = r.t_s;
    open_.lit_fraction_start = r.environment.lit_fraction;
    const Vec3 n_N = r.environment.orbit.r_N.cross(r.environment.orbit.v_N).normalized();
    open_.beta_start_deg = std::asin(n_N.dot(r.environment.sun_dir_N)) * kRadToDeg;
    open_.h_start_B = h_B;
    open_.interval_s = r.t_s - interval_start_s_;
    propellant_start_kg_ = r.truth.propellant_used_kg;
  } else if (!desaturating && in_window_) {
    in_window_ = false;
    open_.t_end_s = r.t_s;
    open_.h_end_B = h_B;
    open_.propellant_g = (r.truth.propellant_used_kg - propellant_start_kg_) * 1e3;
    open_.next_mode = modeName(r.command.mode);
    windows_.push_back(open_);
    open_ = DesaturationWindow{};
    interval_start_s_ = r.t_s;
  }
  if (!in_window_) {
    // ECI impulse of each torque over the tick (the attitude of the tick's start).
    const Mat3 A_NB = r.truth.A_BN.transpose();
    const Vec3 ad_N = A_NB * r.disturbances.ad_B * dt_s_;
    open_.impulse_gg_N += A_NB * r.disturbances.gg_B * dt_s_;
    open_.impulse_ad_N += ad_N;
    if (r.command.mode == Mode::SUN_POINTING) open_.impulse_ad_sun_N += ad_N;
    open_.impulse_mf_N += A_NB * r.disturbances.mf_B * dt_s_;
    open_.impulse_srp_N += A_NB * r.disturbances.srp_B * dt_s_;
  }
}

std::string DesaturationLog::csvHeader() {
  return "t_start,t_end,lit_fraction_start,h_start_x,h_start_y,h_start_z,h_end_x,h_end_y,"
         "h_end_z,propellant_g,next_mode,interval_s,impulse_gg,impulse_ad,impulse_mf,"
         "impulse_srp,impulse_total,beta_deg,impulse_ad_sun\n";
}

std::string DesaturationLog::csvRow(const DesaturationWindow& w) {
  char row[512];
  std::snprintf(row, sizeof(row),
                "%.1f,%.1f,%.3f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6f,%s,%.1f,%.6e,%.6e,%.6e,%.6e,"
                "%.6e,%.3f,%.6e\n",
                w.t_start_s, w.t_end_s, w.lit_fraction_start, w.h_start_B.x(), w.h_start_B.y(),
                w.h_start_B.z(), w.h_end_B.x(), w.h_end_B.y(), w.h_end_B.z(), w.propellant_g,
                w.next_mode.c_str(), w.interval_s, w.impulse_gg_N.norm(), w.impulse_ad_N.norm(),
                w.impulse_mf_N.norm(), w.impulse_srp_N.norm(),
                (w.impulse_gg_N + w.impulse_ad_N + w.impulse_mf_N + w.impulse_srp_N).norm(),
                w.beta_start_deg, w.impulse_ad_sun_N.norm());
  return row;
}

}  // namespace adcs
