// Common linear-algebra types and physical constants of adcs_core.
// Units are SI everywhere inside the core (m, s, rad, kg, N, T).
#pragma once

#include <Eigen/Dense>

namespace adcs {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
/// Astronomical unit (IAU 2012 definition) [m].
constexpr double kAstronomicalUnit_m = 149597870700.0;
/// Speed of light in vacuum [m/s].
constexpr double kSpeedOfLight_m_s = 299792458.0;
/// Standard gravity (used to turn specific impulse into exhaust velocity) [m/s^2].
constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr double kSecondsPerDay = 86400.0;
constexpr double kSecondsPerHour = 3600.0;

}  // namespace adcs
