// One description per numeric parameter: its configuration key, the struct member it fills,
// the key's unit and its conversion to the member's SI unit, its admissible values and what
// it means. The loader (loadFields) and the validation of a struct built in code
// (validateFields) both read the same table, so each bound is written once.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// The admissible values of a number, in the unit of its configuration key. Every bound
/// also requires a finite number.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself excluded
  bool hi_open = false;  ///< hi itself excluded
  bool whole = false;    ///< a whole number

  static Bounds any() { return Bounds(); }
  static Bounds positive() { return {0.0, kInf, true, false, false}; }      ///< (0, inf)
  static Bounds nonNegative() { return {0.0, kInf, false, false, false}; }  ///< [0, inf)
  static Bounds closed(double lo, double hi) { return {lo, hi, false, false, false}; }
  static Bounds open(double lo, double hi) { return {lo, hi, true, true, false}; }
  static Bounds openClosed(double lo, double hi) { return {lo, hi, true, false, false}; }
  static Bounds closedOpen(double lo, double hi) { return {lo, hi, false, true, false}; }
  /// Whole numbers in [lo, hi].
  static Bounds integers(double lo, double hi) { return {lo, hi, false, false, true}; }

  bool contains(double v) const;
  /// "must be positive", "must not be negative", "must be in (0, 1)", "must be an integer in
  /// [1, 1000]", ...: the requirement as an error message states it.
  std::string describe() const;
  /// describe() and the offending value: "must be positive, got -1".
  std::string violation(double v) const;
  /// The same bounds through a monotonic conversion (a key's unit to SI); an infinite end
  /// maps to an open end (the conversion of 1/x maps (0, inf) to (0, inf)).
  Bounds mapped(double (*to_si)(double)) const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

/// A key's unit and its conversion to the SI unit of the member (monotonic, so bounds map to
/// bounds: a decreasing one, a period to a rate, swaps them; from_si is its inverse, for
/// messages).
struct Unit {
  const char* name;
  double (*to_si)(double);
  double (*from_si)(double);
};

namespace units {
inline double same(double v) { return v; }
/// A key already in the member's unit.
inline Unit si(const char* name) { return {name, &same, &same}; }
Unit deg();           ///< deg -> rad
Unit degPerS();       ///< deg/s -> rad/s
Unit degPerH();       ///< deg/h -> rad/s
Unit degSqrtH();      ///< deg/sqrt(h) -> rad/sqrt(s) (angle random walk)
Unit degPerHSqrtH();  ///< deg/h/sqrt(h) -> rad/s/sqrt(s) (rate random walk)
Unit km();            ///< km -> m
Unit km3PerS2();      ///< km^3/s^2 -> m^3/s^2
Unit days();          ///< d -> s
Unit kmPerH();        ///< km/h -> m/s
Unit us();            ///< microseconds -> s
Unit periodToRate();  ///< a period [s] -> its angular rate 2 pi / period [rad/s] (decreasing)
}  // namespace units

/// One numeric member of S: a double or an int.
template <class S>
struct Field {
  /// Key relative to the table's reader ("persistence_s"); nullptr for a member another
  /// loader fills (validateFields checks it, loadFields skips it).
  const char* key;
  const char* member;  ///< the C++ member's name, as validateFields names it
  double S::*real;     ///< the member, when a double
  int S::*whole;       ///< the member, when an int
  Unit unit;
  Bounds bounds;  ///< in the key's unit
  const char* doc;

  Field(const char* k, const char* m, double S::*p, Unit u, Bounds b, const char* d)
      : key(k), member(m), real(p), whole(nullptr), unit(u), bounds(b), doc(d) {}
  Field(const char* k, const char* m, int S::*p, Bounds b, const char* d)
      : key(k), member(m), real(nullptr), whole(p), unit(units::si("-")), bounds(b), doc(d) {
    bounds.whole = true;
  }
};

/// One Vec3 member of S whose three elements share the bounds (in the key's unit): a list of
/// three numbers under the key.
template <class S>
struct Vec3Field {
  const char* key;     ///< as Field::key; nullptr for a member another loader fills
  const char* member;  ///< the C++ member's name
  Vec3 S::*vec;
  Unit unit;
  Bounds bounds;  ///< of every element, in the key's unit
  const char* doc;
};

/// The numeric parameters of struct S; `type` names S in validateFields' messages.
template <class S>
struct ParamTable {
  ParamTable(const char* t, std::vector<Field<S>> f, std::vector<Vec3Field<S>> v = {})
      : type(t), fields(std::move(f)), vectors(std::move(v)) {}
  const char* type;
  std::vector<Field<S>> fields;
  std::vector<Vec3Field<S>> vectors;
};

/// Read every field with a key from r (each key relative to r), checked against its bounds in
/// the key's unit, converted and stored in s. Throws ConfigError naming the full key.
template <class S>
void loadFields(const ParamReader& r, const ParamTable<S>& table, S& s) {
  for (const Field<S>& f : table.fields) {
    if (f.key == nullptr) continue;
    const double v = r.bounded(f.key, f.bounds);
    if (f.real != nullptr) {
      s.*(f.real) = f.unit.to_si(v);
    } else {
      s.*(f.whole) = static_cast<int>(v);
    }
  }
  for (const Vec3Field<S>& f : table.vectors) {
    if (f.key == nullptr) continue;
    const Vec3 v = r.vec3(f.key);
    for (int i = 0; i < 3; ++i) {
      if (!f.bounds.contains(v(i))) r.fail(f.key, "every element " + f.bounds.violation(v(i)));
    }
    s.*(f.vec) = Vec3(f.unit.to_si(v(0)), f.unit.to_si(v(1)), f.unit.to_si(v(2)));
  }
}

/// The message of a member outside its bounds: "<type>.<member> (key <key>): <violation in
/// the key's unit>".
std::string fieldViolation(const char* type, const char* member, const char* key,
                           const Bounds& bounds, double value_in_key_unit);

/// Check every field of s against its bounds (mapped to the member's unit, so a loaded value
/// always passes); throws std::invalid_argument "<type>.<member> (key <key>): must ...".
template <class S>
void validateFields(const ParamTable<S>& table, const S& s) {
  for (const Field<S>& f : table.fields) {
    if (f.real != nullptr) {
      const double v = s.*(f.real);
      if (!f.bounds.mapped(f.unit.to_si).contains(v)) {
        throw std::invalid_argument(
            fieldViolation(table.type, f.member, f.key, f.bounds, f.unit.from_si(v)));
      }
    } else {
      const double v = static_cast<double>(s.*(f.whole));
      if (!f.bounds.contains(v)) {
        throw std::invalid_argument(fieldViolation(table.type, f.member, f.key, f.bounds, v));
      }
    }
  }
  for (const Vec3Field<S>& f : table.vectors) {
    const Bounds si = f.bounds.mapped(f.unit.to_si);
    for (int i = 0; i < 3; ++i) {
      const double v = (s.*(f.vec))(i);
      if (!si.contains(v)) {
        throw std::invalid_argument(
            fieldViolation(table.type, f.member, f.key, f.bounds, f.unit.from_si(v)) +
            " (element " + std::to_string(i) + ")");
      }
    }
  }
}

/// A list parameter whose every element has the same bounds: throws ConfigError naming the
/// full key, "every element must be positive, got -1" (loaders), ...
void checkElements(const ParamReader& r, const std::string& name, const std::vector<double>& v,
                   const Bounds& bounds);

}  // namespace adcs
