#include "cubesat_adcs/core/mission/desaturation_log.h"

#include <cstdio>

namespace adcs {

void DesaturationLog::add(const TickRecord& r) {
  const bool desaturating = r.command.mode == Mode::DESATURATION;
  const double h_Nms = (A_rw_ * r.truth.h_rw_Nms).norm();
  if (desaturating && !in_window_) {
    in_window_ = true;
    open_.t_start_s = r.t_s;
    open_.lit_fraction_start = r.environment.lit_fraction;
    open_.h_start_Nms = h_Nms;
    open_.interval_s = r.t_s - interval_start_s_;
    propellant_start_kg_ = r.truth.propellant_used_kg;
  } else if (!desaturating && in_window_) {
    in_window_ = false;
    open_.t_end_s = r.t_s;
    open_.h_end_Nms = h_Nms;
    open_.propellant_g = (r.truth.propellant_used_kg - propellant_start_kg_) * 1e3;
    open_.next_mode = modeName(r.command.mode);
    windows_.push_back(open_);
    open_ = DesaturationWindow{};
    interval_start_s_ = r.t_s;
  }
  if (!in_window_) {
    // ECI impulse of each torque over the tick (the attitude of the tick's start).
    const Mat3 A_NB = r.truth.A_BN.transpose();
    open_.impulse_gg_N += A_NB * r.disturbances.gg_B * dt_s_;
    open_.impulse_ad_N += A_NB * r.disturbances.ad_B * dt_s_;
    open_.impulse_mf_N += A_NB * r.disturbances.mf_B * dt_s_;
    open_.impulse_srp_N += A_NB * r.disturbances.srp_B * dt_s_;
  }
}

std::string DesaturationLog::csvHeader() {
  return "t_start,t_end,lit_fraction_start,h_start,h_end,propellant_g,next_mode,interval_s,"
         "impulse_gg,impulse_ad,impulse_mf,impulse_srp,impulse_total\n";
}

std::string DesaturationLog::csvRow(const DesaturationWindow& w) {
  char row[512];
  std::snprintf(row, sizeof(row),
                "%.1f,%.1f,%.3f,%.6e,%.6e,%.6f,%s,%.1f,%.6e,%.6e,%.6e,%.6e,%.6e\n", w.t_start_s,
                w.t_end_s, w.lit_fraction_start, w.h_start_Nms, w.h_end_Nms, w.propellant_g,
                w.next_mode.c_str(), w.interval_s, w.impulse_gg_N.norm(), w.impulse_ad_N.norm(),
                w.impulse_mf_N.norm(), w.impulse_srp_N.norm(),
                (w.impulse_gg_N + w.impulse_ad_N + w.impulse_mf_N + w.impulse_srp_N).norm());
  return row;
}

}  // namespace adcs
