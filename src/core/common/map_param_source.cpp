#include "cubesat_adcs/core/common/map_param_source.h"

#include <iomanip>
#include <set>
#include <sstream>

namespace adcs {

namespace {
bool isUnder(const std::string& leaf, const std::string& key) {
  return leaf.size() > key.size() && leaf.compare(0, key.size(), key) == 0 &&
         leaf[key.size()] == '/';
}
}  // namespace

void MapParamSource::eraseTree(const std::string& key) {
  for (auto it = values_.begin(); it != values_.end();) {
    if (it->first == key || isUnder(it->first, key)) {
      it = values_.erase(it);
    } else {
      ++it;
    }
  }
}

bool MapParamSource::has(const std::string& key) const {
  if (values_.count(key) != 0) return true;
  auto it = values_.lower_bound(key + "/");
  return it != values_.end() && isUnder(it->first, key);
}

const MapParamSource::Value& MapParamSource::find(const std::string& key,
                                                  const char* expected) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    throw ConfigError(describeKey(key) + ": missing (expected " + expected + ")");
  }
  return it->second;
}

double MapParamSource::getDouble(const std::string& key) const {
  const Value& v = find(key, "a number");
  if (const double* d = std::get_if<double>(&v)) return *d;
  throw ConfigError(describeKey(key) + ": must be a number");
}

std::vector<double> MapParamSource::getDoubleList(const std::string& key) const {
  const Value& v = find(key, "a list of numbers");
  if (const auto* d = std::get_if<std::vector<double>>(&v)) return *d;
  if (const auto* s = std::get_if<std::vector<std::string>>(&v); s != nullptr && s->empty())
    return {};
  throw ConfigError(describeKey(key) + ": must be a list of numbers");
}

std::string MapParamSource::getString(const std::string& key) const {
  const Value& v = find(key, "a string");
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw ConfigError(describeKey(key) + ": must be a string");
}

bool MapParamSource::getBool(const std::string& key) const {
  const Value& v = find(key, "true or false");
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  throw ConfigError(describeKey(key) + ": must be true or false");
}

std::vector<std::string> MapParamSource::getStringList(const std::string& key) const {
  const Value& v = find(key, "a list of strings");
  if (const auto* s = std::get_if<std::vector<std::string>>(&v)) return *s;
  // An empty list carries no element type (YAML "[]" and the parameter server's empty array).
  if (const auto* d = std::get_if<std::vector<double>>(&v); d != nullptr && d->empty()) return {};
  throw ConfigError(describeKey(key) + ": must be a list of strings");
}

std::string MapParamSource::describeKey(const std::string& key) const {
  const auto it = origin_.find(key);
  return it == origin_.end() ? key : it->second;
}

const char* configSideName(ConfigSide side) {
  return side == ConfigSide::kPlant ? "plant" : "onboard";
}

MapParamSource sideView(const MapParamSource& all, ConfigSide side) {
  const std::string own = configSideName(side);
  MapParamSource view(all.baseDirectory());
  for (const auto& [key, value] : all.values_) {
    if (key.rfind("plant/", 0) != 0 && key.rfind("onboard/", 0) != 0) view.values_[key] = value;
  }
  const std::string prefix = own + "/";
  for (auto it = all.values_.lower_bound(prefix);
       it != all.values_.end() && it->first.compare(0, prefix.size(), prefix) == 0; ++it) {
    const std::string key = it->first.substr(prefix.size());
    view.values_[key] = it->second;
    view.origin_[key] = it->first;
  }
  return view;
}

std::vector<std::string> MapParamSource::childKeys(const std::string& key) const {
  std::set<std::string> names;
  const std::string prefix = key + "/";
  for (auto it = values_.lower_bound(prefix); it != values_.end() && isUnder(it->first, key);
       ++it) {
    const std::string rest = it->first.substr(prefix.size());
    names.insert(rest.substr(0, rest.find('/')));
  }
  if (names.empty()) throw ConfigError(key + ": missing (expected a map)");
  return {names.begin(), names.end()};
}

}  // namespace adcs

namespace adcs {

namespace {
// One value in the syntax shared by toText and toJson; `text` writes a quoted string.
template <class Quote>
void writeValue(std::ostream& os, const MapParamSource::Value& value, Quote text) {
  if (const double* d = std::get_if<double>(&value)) {
    os << *d;
  } else if (const bool* b = std::get_if<bool>(&value)) {
    os << (*b ? "true" : "false");
  } else if (const std::string* t = std::get_if<std::string>(&value)) {
    text(*t);
  } else if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    os << "[";
    for (std::size_t i = 0; i < v->size(); ++i) os << (i ? ", " : "") << (*v)[i];
    os << "]";
  } else if (const auto* l = std::get_if<std::vector<std::string>>(&value)) {
    os << "[";
    for (std::size_t i = 0; i < l->size(); ++i) {
      os << (i ? ", " : "");
      text((*l)[i]);
    }
    os << "]";
  }
}
}  // namespace

std::string toText(const MapParamSource& config) {
  std::ostringstream os;
  os << std::setprecision(17);
  for (const auto& [key, value] : config.values()) {
    os << key << ": ";
    writeValue(os, value, [&os](const std::string& t) { os << std::quoted(t); });
    os << "\n";
  }
  return os.str();
}

std::string toJson(const MapParamSource& config) {
  std::ostringstream os;
  os << std::setprecision(17) << "{";
  auto text = [&os](const std::string& t) {
    os << '"';
    for (char c : t) {
      if (c == '"' || c == '\\') os << '\\';
      os << c;
    }
    os << '"';
  };
  bool first = true;
  for (const auto& [key, value] : config.values()) {
    os << (first ? "" : ", ");
    first = false;
    text(key);
    os << ": ";
    writeValue(os, value, text);
  }
  os << "}";
  return os.str();
}

}  // namespace adcs
