#include "cubesat_adcs/core/common/param_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

double parseFiniteNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw std::invalid_argument(what + ": '" + text + "' is not a finite number");
  }
  return v;
}

ParamReader::ParamReader(const ParamSource& source, std::string prefix)
    : source_(&source), prefix_(std::move(prefix)) {}

ParamReader ParamReader::sub(const std::string& child) const {
  return ParamReader(*source_, key(child));
}

std::string ParamReader::key(const std::string& name) const {
  return prefix_.empty() ? name : prefix_ + "/" + name;
}

bool ParamReader::has(const std::string& name) const { return source_->has(key(name)); }

void ParamReader::fail(const std::string& name, const std::string& what) const {
  throw ConfigError(source_->describeKey(key(name)) + ": " + what);
}

double ParamReader::number(const std::string& name) const {
  const double v = source_->getDouble(key(name));
  if (!std::isfinite(v)) fail(name, "must be a finite number");
  return v;
}

double ParamReader::bounded(const std::string& name, const Bounds& bounds) const {
  const double v = number(name);
  if (!bounds.contains(v)) fail(name, bounds.violation(v));
  return v;
}

double ParamReader::positive(const std::string& name) const {
  return bounded(name, Bounds::positive());
}

double ParamReader::nonNegative(const std::string& name) const {
  return bounded(name, Bounds::nonNegative());
}

double ParamReader::inRange(const std::string& name, double lo, double hi) const {
  return bounded(name, Bounds::closed(lo, hi));
}

int ParamReader::integer(const std::string& name, int lo, int hi) const {
  return static_cast<int>(bounded(name, Bounds::integers(lo, hi)));
}

bool ParamReader::flag(const std::string& name) const { return source_->getBool(key(name)); }

std::string ParamReader::text(const std::string& name) const {
  return source_->getString(key(name));
}

std::string ParamReader::choice(const std::string& name,
                                const std::vector<std::string>& allowed) const {
  const std::string v = text(name);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(name, "must be one of {" + list + "}, got '" + v + "'");
  }
  return v;
}

std::vector<std::string> ParamReader::textList(const std::string& name) const {
  return source_->getStringList(key(name));
}

std::vector<double> ParamReader::numbers(const std::string& name, int expected_size) const {
  std::vector<double> v = source_->getDoubleList(key(name));
  if (expected_size >= 0 && static_cast<int>(v.size()) != expected_size) {
    std::ostringstream os;
    os << "must have " << expected_size << " elements, got " << v.size();
    fail(name, os.str());
  }
  for (double x : v) {
    if (!std::isfinite(x)) fail(name, "all elements must be finite numbers");
  }
  return v;
}

Vec3 ParamReader::vec3(const std::string& name) const {
  const auto v = numbers(name, 3);
  return Vec3(v[0], v[1], v[2]);
}

Mat3 ParamReader::mat3(const std::string& name) const {
  const auto v = numbers(name, 9);
  Mat3 m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

std::vector<std::string> ParamReader::children(const std::string& name) const {
  return source_->childKeys(key(name));
}

std::string ParamReader::filePath(const std::string& name) const {
  std::string path = text(name);
  if (path.empty()) fail(name, "must name a file");
  if (path.front() != '/') path = source_->baseDirectory() + "/" + path;
  std::ifstream f(path);
  if (!f.good()) fail(name, "cannot read file '" + path + "'");
  return path;
}

}  // namespace adcs
