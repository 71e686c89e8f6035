// One record per desaturation window, with the interval before it, to attribute the
// propellant a long mission spends (adcs_sim --desat-log): what the wheels held when the
// window opened and closed, what the jets burnt, and the external angular impulse each
// disturbance torque delivered, in ECI, since the previous window ended (the momentum the
// jets must eventually remove: the wheels only move momentum between body and wheels).
#pragma once

#include <string>
#include <vector>

#include "cubesat_adcs/core/mission/simulation.h"

namespace adcs {

struct DesaturationWindow {
  double t_start_s = 0.0, t_end_s = 0.0;
  double lit_fraction_start = 0.0;
  double beta_start_deg = 0.0;  ///< the Sun's elevation above the orbit plane at the start
  Vec3 h_start_B = Vec3::Zero(), h_end_B = Vec3::Zero();  ///< A_rw h, the wheels' [N m s]
  double propellant_g = 0.0;                              ///< burnt inside the window [g]
  std::string next_mode;                                  ///< the mode that closed it
  double interval_s = 0.0;  ///< from the previous window's end (or the log's start) [s]
  /// Integral of each torque over that interval, ECI [N m s].
  Vec3 impulse_gg_N = Vec3::Zero(), impulse_ad_N = Vec3::Zero(), impulse_mf_N = Vec3::Zero(),
       impulse_srp_N = Vec3::Zero();
  Vec3 impulse_ad_sun_N = Vec3::Zero();  ///< the drag impulse received in SUN_POINTING
};

class DesaturationLog {
 public:
  /// A_rw: the wheels' spin axes in BODY (the plant's); dt_s: the control period.
  DesaturationLog(const Mat34& A_rw, double dt_s) : A_rw_(A_rw), dt_s_(dt_s) {}
  /// Every tick, in order.
  void add(const TickRecord& r);
  const std::vector<DesaturationWindow>& windows() const { return windows_; }
  static std::string csvHeader();
  static std::string csvRow(const DesaturationWindow& w);

 private:
  Mat34 A_rw_;
  double dt_s_;
  std::vector<DesaturationWindow> windows_;
  DesaturationWindow open_;  ///< the interval being integrated, then the open window
  bool in_window_ = false;
  double interval_start_s_ = 0.0, propellant_start_kg_ = 0.0;
};

}  // namespace adcs
