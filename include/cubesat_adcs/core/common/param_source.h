// Abstract source of configuration parameters, so that one loader with one set of
// validation rules serves both the YAML files (headless tools) and the ROS parameter
// server (nodes). Keys are '/'-separated paths such as "spacecraft/mass_kg".
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

/// Invalid or missing configuration. The message always names the key (or file).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Bounds;  // param_table.h

class ParamSource {
 public:
  virtual ~ParamSource() = default;
  virtual bool has(const std::string& key) const = 0;
  /// Throw ConfigError naming the key when it is missing or of the wrong type.
  virtual double getDouble(const std::string& key) const = 0;
  virtual std::vector<double> getDoubleList(const std::string& key) const = 0;
  virtual std::string getString(const std::string& key) const = 0;
  virtual bool getBool(const std::string& key) const = 0;
  virtual std::vector<std::string> getStringList(const std::string& key) const = 0;
  /// Names of the children of a map-valued key, sorted, so every source lists them in
  /// the same order.
  virtual std::vector<std::string> childKeys(const std::string& key) const = 0;
  /// Directory that relative file names in this configuration are resolved against.
  virtual std::string baseDirectory() const = 0;
  /// The name a key has where the user wrote it (error messages use it): a side view
  /// (sideView) reports "plant/spacecraft/mass_kg" for an overridden "spacecraft/mass_kg".
  virtual std::string describeKey(const std::string& key) const { return key; }
};

/// A whole string as one finite number, e.g. a value in a fault specification or a
/// command-line flag; throws std::invalid_argument "<what>: '<text>' is not a finite number".
double parseFiniteNumber(const std::string& text, const std::string& what);

/// Typed, validated access on top of a ParamSource. Every accessor throws ConfigError
/// with a message of the form "<key>: <what is wrong>".
class ParamReader {
 public:
  explicit ParamReader(const ParamSource& source, std::string prefix = "");

  ParamReader sub(const std::string& child) const;
  std::string key(const std::string& name) const;
  bool has(const std::string& name) const;

  double number(const std::string& name) const;  ///< any finite value
  double positive(const std::string& name) const;
  double nonNegative(const std::string& name) const;
  double inRange(const std::string& name, double lo, double hi) const;  ///< lo <= x <= hi
  int integer(const std::string& name, int lo, int hi) const;
  /// A finite number within `bounds` (param_table.h), in the key's unit.
  double bounded(const std::string& name, const Bounds& bounds) const;
  bool flag(const std::string& name) const;
  std::string text(const std::string& name) const;
  std::string choice(const std::string& name, const std::vector<std::string>& allowed) const;
  std::vector<std::string> textList(const std::string& name) const;
  /// A list of finite numbers; size checked when expected_size >= 0.
  std::vector<double> numbers(const std::string& name, int expected_size = -1) const;
  Vec3 vec3(const std::string& name) const;
  /// Nine numbers, row-major.
  Mat3 mat3(const std::string& name) const;
  std::vector<std::string> children(const std::string& name) const;
  /// A file name, resolved against the source's base directory when relative; the file
  /// must exist and be readable.
  std::string filePath(const std::string& name) const;

  [[noreturn]] void fail(const std::string& name, const std::string& what) const;

 private:
  const ParamSource* source_;
  std::string prefix_;
};

}  // namespace adcs
