#include "cubesat_adcs/core/plant/torques.h"

#include <sstream>
#include <stdexcept>

namespace adcs {

TorqueSet TorqueSet::parse(const std::string& text) {
  if (text == "all") return all();
  if (text == "none") return none();
  TorqueSet s = none();
  std::stringstream ss(text);
  std::string item;
  bool any = false;
  while (std::getline(ss, item, ',')) {
    if (item == "gg") {
      s.gravity_gradient = true;
    } else if (item == "ad") {
      s.drag = true;
    } else if (item == "mf") {
      s.magnetic = true;
    } else if (item == "srp") {
      s.srp = true;
    } else {
      throw std::invalid_argument("unknown torque '" + item +
                                  "' (expected all, none, or a comma list of gg, ad, mf, srp)");
    }
    any = true;
  }
  if (!any) throw std::invalid_argument("empty torque list");
  return s;
}

std::string TorqueSet::toString() const {
  std::string s;
  auto add = [&s](bool on, const char* name) {
    if (on) s += (s.empty() ? "" : ",") + std::string(name);
  };
  add(gravity_gradient, "gg");
  add(drag, "ad");
  add(magnetic, "mf");
  add(srp, "srp");
  return s.empty() ? "none" : s;
}

Vec3 gravityGradientTorque(double mu, const Vec3& r_B, const Mat3& I) {
  const double r = r_B.norm();
  const Vec3 c = r_B / r;
  return (3.0 * mu / (r * r * r)) * c.cross(I * c);
}

Vec3 dragTorque(const Spacecraft& sc, double rho, const Vec3& v_rel_B) {
  const double v2 = v_rel_B.squaredNorm();
  if (!(v2 > 0.0)) return Vec3::Zero();
  const Vec3 v_hat = v_rel_B / std::sqrt(v2);
  const double q = 0.5 * rho * sc.drag_coefficient * v2;
  Vec3 T = Vec3::Zero();
  for (const Surface& s : sc.surfaces) {
    const double cos_i = s.normal_B.dot(v_hat);
    if (cos_i > 0.0) T += s.lever_B.cross(-q * s.area_m2 * cos_i * v_hat);
  }
  return T;
}

Vec3 magneticTorque(const Vec3& m_B, const Vec3& b_B) { return m_B.cross(b_B); }

Vec3 srpTorque(const Spacecraft& sc, double P, const Vec3& s_B) {
  Vec3 T = Vec3::Zero();
  if (!(P > 0.0)) return T;
  for (const Surface& f : sc.surfaces) {
    const double c = s_B.dot(f.normal_B);
    if (c > 0.0) {
      const Vec3 F =
          -P * f.area_m2 * c *
          ((1.0 - f.rho_s) * s_B + (2.0 * f.rho_s * c + (2.0 / 3.0) * f.rho_d) * f.normal_B);
      T += f.lever_B.cross(F);
    }
  }
  return T;
}

}  // namespace adcs
