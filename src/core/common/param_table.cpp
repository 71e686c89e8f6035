#include "cubesat_adcs/core/common/param_table.h"

#include <cmath>
#include <sstream>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Bounds of whole numbers print as whole numbers (2147483647, not 2.14748e+09).
std::string bound(double v, bool whole) {
  if (whole && std::isfinite(v)) return std::to_string(static_cast<long long>(v));
  return number(v);
}

}  // namespace

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (whole && v != std::floor(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  return hi_open ? v < hi : v <= hi;
}

std::string Bounds::describe() const {
  const bool low = std::isfinite(lo), high = std::isfinite(hi);
  if (whole) {
    if (!high) return "must be an integer of at least " + bound(lo, true);
    return "must be an integer in [" + bound(lo, true) + ", " + bound(hi, true) + "]";
  }
  if (!low && !high) return "must be a finite number";
  if (!high && lo == 0.0) return lo_open ? "must be positive" : "must not be negative";
  if (!high) return std::string(lo_open ? "must be above " : "must be at least ") + number(lo);
  if (!low) return std::string(hi_open ? "must be below " : "must be at most ") + number(hi);
  return std::string("must be in ") + (lo_open ? "(" : "[") + number(lo) + ", " + number(hi) +
         (hi_open ? ")" : "]");
}

std::string Bounds::violation(double v) const {
  return (std::isfinite(v) ? describe() : std::string("must be a finite number")) + ", got " +
         number(v);
}

Bounds Bounds::mapped(double (*to_si)(double)) const {
  Bounds b = *this;
  // Every conversion is monotonic: two points tell increasing from decreasing. An infinite end is
  // never reached (every bound requires a finite number): open.
  const bool lo_end_open = lo_open || !std::isfinite(lo);
  const bool hi_end_open = hi_open || !std::isfinite(hi);
  const double a = std::isfinite(lo) ? to_si(lo) : lo;
  const double c = std::isfinite(hi) ? to_si(hi) : hi;
  if (to_si(1.0) <= to_si(2.0)) {
    b.lo = a;
    b.hi = c;
    b.lo_open = lo_open;
    b.hi_open = hi_open;
  } else {  // decreasing: the image of an infinite end is the limit of the conversion there
    b.lo = std::isfinite(hi) ? c : to_si(hi);
    b.hi = std::isfinite(lo) ? a : to_si(lo);
    b.lo_open = hi_end_open;
    b.hi_open = lo_end_open;
  }
  return b;
}

namespace units {
// Each conversion is written as the loaders always computed it, so the loaded values do not
// change by a bit.
Unit deg() {
  return {"deg", [](double v) { return v * kDegToRad; }, [](double v) { return v / kDegToRad; }};
}
Unit degPerS() {
  return {"deg/s", [](double v) { return v * kDegToRad; }, [](double v) { return v / kDegToRad; }};
}
Unit degPerH() {
  return {"deg/h", [](double v) { return v * kDegToRad / kSecondsPerHour; },
          [](double v) { return v * kSecondsPerHour / kDegToRad; }};
}
Unit degSqrtH() {
  // 1/sqrt(h) = 1/sqrt(3600 s).
  return {"deg/sqrt(h)", [](double v) { return v * kDegToRad / std::sqrt(kSecondsPerHour); },
          [](double v) { return v * std::sqrt(kSecondsPerHour) / kDegToRad; }};
}
Unit degPerHSqrtH() {
  return {"deg/h/sqrt(h)",
          [](double v) { return v * kDegToRad / (kSecondsPerHour * std::sqrt(kSecondsPerHour)); },
          [](double v) { return v * (kSecondsPerHour * std::sqrt(kSecondsPerHour)) / kDegToRad; }};
}
Unit km() {
  return {"km", [](double v) { return v * 1e3; }, [](double v) { return v * 1e-3; }};
}
Unit km3PerS2() {
  return {"km^3/s^2", [](double v) { return v * 1e9; }, [](double v) { return v * 1e-9; }};
}
Unit days() {
  return {"d", [](double v) { return v * kSecondsPerDay; },
          [](double v) { return v / kSecondsPerDay; }};
}
Unit kmPerH() {
  return {"km/h", [](double v) { return v / 3.6; }, [](double v) { return v * 3.6; }};
}
Unit us() {
  return {"us", [](double v) { return v * 1e-6; }, [](double v) { return v * 1e6; }};
}
Unit periodToRate() {
  return {"s (period)", [](double v) { return kTwoPi / v; }, [](double v) { return kTwoPi / v; }};
}
}  // namespace units

std::string fieldViolation(const char* type, const char* member, const char* key,
                           const Bounds& bounds, double value_in_key_unit) {
  std::string name = std::string(type) + "." + member;
  if (key != nullptr && std::string(key) != member) name += " (key " + std::string(key) + ")";
  return name + ": " + bounds.violation(value_in_key_unit);
}

void checkElements(const ParamReader& r, const std::string& name, const std::vector<double>& v,
                   const Bounds& bounds) {
  for (double x : v) {
    if (!bounds.contains(x)) r.fail(name, "every element " + bounds.violation(x));
  }
}

}  // namespace adcs
