#include "cubesat_adcs/core/common/map_param_source.h"

#include <algorithm>
#include <iomanip>
#include <set>
#include <sstream>

namespace adcs {

namespace {
bool isUnder(const std::string& leaf, const std::string& key) {
  return leaf.size() > key.size() && leaf.compare(0, key.size(), key) == 0 &&
         leaf[key.size()] == '/';
}

// What a value of the wrong type is, for "must be a number, got ...".
std::string describeValue(const MapParamSource::Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) {
    std::string text = "'" + *s + "'";
    // PyYAML (rosparam) and adcs_sim's reader resolve plain scalars the YAML 1.1 way, where a
    // float needs a '.' and a signed exponent: 1e-3 is a string.
    std::size_t used = 0;
    try {
      std::stod(*s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != 0 && used == s->size() && s->find_first_of("eE") != std::string::npos) {
      text +=
          " (YAML 1.1 reads a number with an exponent as text unless it has a '.' and a "
          "signed exponent, e.g. 1.0e-3)";
    }
    return text;
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (std::holds_alternative<double>(v)) return "a number";
  if (std::holds_alternative<std::vector<double>>(v)) return "a list of numbers";
  return "a list of strings";
}

// Levenshtein distance: the fewest single-character insertions, deletions and substitutions
// that turn a into b.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The candidate nearest to `key` (the first in order among equals), "" when there is none.
std::string closest(const std::string& key, const std::set<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(key, c);
    if (best.empty() || d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

constexpr int kUnknownKeysListed = 10;
}  // namespace

MapParamSource::MapParamSource(const MapParamSource& other)
    : ParamSource(other),
      values_(other.values_),
      base_(other.base_),
      origin_(other.origin_),
      view_side_(other.view_side_),
      reads_(other.reads_ ? std::make_shared<Reads>(*other.reads_) : std::make_shared<Reads>()) {}

MapParamSource::Reads::Reads(const Reads& other) {
  const std::lock_guard<std::mutex> lock(other.mutex);
  direct = other.direct;
  plant = other.plant;
  onboard = other.onboard;
}

MapParamSource& MapParamSource::operator=(const MapParamSource& other) {
  if (this != &other) *this = MapParamSource(other);
  return *this;
}

void MapParamSource::noteRead(const std::string& key) const {
  if (!reads_) return;
  const std::lock_guard<std::mutex> lock(reads_->mutex);
  if (!view_side_) {
    reads_->direct.insert(key);
  } else if (*view_side_ == ConfigSide::kPlant) {
    reads_->plant.insert(key);
  } else {
    reads_->onboard.insert(key);
  }
}

std::set<std::string> MapParamSource::knownKeys() const {
  if (!reads_) return {};
  const std::lock_guard<std::mutex> lock(reads_->mutex);
  std::set<std::string> known = reads_->direct;
  for (const auto* side : {&reads_->plant, &reads_->onboard}) {
    const std::string prefix =
        configSideName(side == &reads_->plant ? ConfigSide::kPlant : ConfigSide::kOnboard);
    for (const std::string& key : *side) {
      known.insert(key);
      known.insert(prefix + "/" + key);
    }
  }
  return known;
}

MapParamSource::Value makeList(const std::string& key,
                               const std::vector<std::optional<MapParamSource::Value>>& items) {
  std::vector<double> numbers;
  std::vector<std::string> texts;
  for (const auto& item : items) {
    if (const double* d = item ? std::get_if<double>(&*item) : nullptr) {
      numbers.push_back(*d);
    } else if (const auto* t = item ? std::get_if<std::string>(&*item) : nullptr) {
      texts.push_back(*t);
    } else {
      numbers.clear();
      texts.clear();
      break;
    }
  }
  if (numbers.size() == items.size()) return numbers;
  if (texts.size() == items.size()) return texts;
  throw ConfigError(key + ": a list must hold only numbers or only strings");
}

void refuseDateTime(const std::string& key) {
  throw ConfigError(key +
                    ": a date or time is not a configuration value (quote it to make it "
                    "a string)");
}

void requireKnownKeys(const MapParamSource& config, const std::vector<std::string>& subtrees) {
  const std::set<std::string> known = config.knownKeys();
  std::string message;
  int unknown = 0;
  for (const auto& [key, value] : config.values()) {
    const bool checked =
        subtrees.empty() || std::any_of(subtrees.begin(), subtrees.end(),
                                        [&](const auto& s) { return key == s || isUnder(key, s); });
    if (!checked || known.count(key) != 0) continue;
    if (++unknown > kUnknownKeysListed) continue;
    const std::string suggestion = closest(key, known);
    message += (message.empty() ? "" : "; ") + key + ": unknown key" +
               (suggestion.empty() ? "" : " (did you mean " + suggestion + "?)");
  }
  if (unknown > kUnknownKeysListed) {
    message += "; and " + std::to_string(unknown - kUnknownKeysListed) + " more unknown keys";
  }
  if (!message.empty()) throw ConfigError(message);
}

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
  noteRead(key);
  if (values_.count(key) != 0) return true;
  auto it = values_.lower_bound(key + "/");
  return it != values_.end() && isUnder(it->first, key);
}

const MapParamSource::Value& MapParamSource::find(const std::string& key,
                                                  const char* expected) const {
  noteRead(key);
  auto it = values_.find(key);
  if (it == values_.end()) {
    throw ConfigError(describeKey(key) + ": missing (expected " + expected + ")");
  }
  return it->second;
}

double MapParamSource::getDouble(const std::string& key) const {
  const Value& v = find(key, "a number");
  if (const double* d = std::get_if<double>(&v)) return *d;
  throw ConfigError(describeKey(key) + ": must be a number, got " + describeValue(v));
}

std::vector<double> MapParamSource::getDoubleList(const std::string& key) const {
  const Value& v = find(key, "a list of numbers");
  if (const auto* d = std::get_if<std::vector<double>>(&v)) return *d;
  if (const auto* s = std::get_if<std::vector<std::string>>(&v); s != nullptr && s->empty())
    return {};
  throw ConfigError(describeKey(key) + ": must be a list of numbers, got " + describeValue(v));
}

std::string MapParamSource::getString(const std::string& key) const {
  const Value& v = find(key, "a string");
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw ConfigError(describeKey(key) + ": must be a string, got " + describeValue(v));
}

bool MapParamSource::getBool(const std::string& key) const {
  const Value& v = find(key, "true or false");
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  throw ConfigError(describeKey(key) + ": must be true or false, got " + describeValue(v));
}

std::vector<std::string> MapParamSource::getStringList(const std::string& key) const {
  const Value& v = find(key, "a list of strings");
  if (const auto* s = std::get_if<std::vector<std::string>>(&v)) return *s;
  // An empty list carries no element type (YAML "[]" and the parameter server's empty array).
  if (const auto* d = std::get_if<std::vector<double>>(&v); d != nullptr && d->empty()) return {};
  throw ConfigError(describeKey(key) + ": must be a list of strings, got " + describeValue(v));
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
  view.reads_ = all.reads_;
  view.view_side_ = side;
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
