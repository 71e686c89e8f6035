#include "cubesat_adcs/config/yaml_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <regex>
#include <sstream>

namespace adcs {

namespace {

// Plain (unquoted, untagged) scalars get their type the YAML 1.1 way, as PyYAML's SafeLoader
// gives it: roslaunch and rosparam load the same files with it, so a value means the same to
// adcs_sim and to the node graph (".nan" is a NaN, "1e-3" and "nan" are strings, "yes" is
// true). The patterns are PyYAML's resolver's.
const std::regex kYamlFloat(
    "[-+]?[0-9][0-9_]*\\.[0-9_]*([eE][-+][0-9]+)?|\\.[0-9][0-9_]*([eE][-+][0-9]+)?"
    "|[-+]?[0-9][0-9_]*(:[0-5]?[0-9])+\\.[0-9_]*|[-+]?\\.(inf|Inf|INF)|\\.(nan|NaN|NAN)");
const std::regex kYamlInt(
    "[-+]?0b[0-1_]+|[-+]?0[0-7_]+|[-+]?(0|[1-9][0-9_]*)|[-+]?0x[0-9a-fA-F_]+"
    "|[-+]?[1-9][0-9_]*(:[0-5]?[0-9])+");
const std::regex kYamlTrue("yes|Yes|YES|true|True|TRUE|on|On|ON");
const std::regex kYamlFalse("no|No|NO|false|False|FALSE|off|Off|OFF");
const std::regex kYamlNull("~|null|Null|NULL|");
const std::regex kYamlTimestamp(
    "[0-9]{4}-[0-9]{2}-[0-9]{2}|[0-9]{4}-[0-9]{1,2}-[0-9]{1,2}([Tt]|[ \\t]+)[0-9]{1,2}:[0-9]{2}"
    ":[0-9]{2}(\\.[0-9]*)?([ \\t]*(Z|[-+][0-9]{1,2}(:[0-9]{2})?))?");

// The value of a YAML 1.1 int or float (matched above): '_' separators, a sign, 0b / 0x / 0
// (octal) prefixes of ints, base-60 "1:30" forms, .inf and .nan.
double yamlNumber(std::string text, bool is_float) {
  text.erase(std::remove(text.begin(), text.end(), '_'), text.end());
  double sign = 1.0;
  if (text[0] == '-' || text[0] == '+') {
    if (text[0] == '-') sign = -1.0;
    text.erase(0, 1);
  }
  if (is_float && (text == ".inf" || text == ".Inf" || text == ".INF")) return sign * HUGE_VAL;
  if (is_float && (text == ".nan" || text == ".NaN" || text == ".NAN")) return std::nan("");
  if (text.find(':') != std::string::npos) {
    double value = 0.0;
    std::istringstream parts(text);
    for (std::string part; std::getline(parts, part, ':');) value = value * 60.0 + std::stod(part);
    return sign * value;
  }
  if (is_float || text == "0") return sign * std::stod(text);
  int base = 10;
  std::size_t digits = 0;
  if (text.compare(0, 2, "0b") == 0) {
    base = 2;
    digits = 2;
  } else if (text.compare(0, 2, "0x") == 0) {
    base = 16;
    digits = 2;
  } else if (text[0] == '0') {
    base = 8;
    digits = 1;
  }
  double value = 0.0;
  for (std::size_t i = digits; i < text.size(); ++i) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
    value = value * base + (c >= 'a' ? c - 'a' + 10 : c - '0');
  }
  return sign * value;
}

// One scalar as a configuration value, by its tag: "?" plain (resolved as above), "!" quoted
// (a string), or an explicit standard tag.
MapParamSource::Value scalarValue(const YAML::Node& node, const std::string& key,
                                  const std::string& where) {
  const std::string& text = node.Scalar();
  const std::string tag = node.Tag();
  const std::string standard = "tag:yaml.org,2002:";
  const bool plain = tag == "?";
  const bool numeric = plain || tag == standard + "float" || tag == standard + "int";
  const bool boolean = plain || tag == standard + "bool";
  if (tag == "!" || tag == standard + "str") return text;
  if (numeric && std::regex_match(text, kYamlFloat)) return yamlNumber(text, true);
  if (numeric && std::regex_match(text, kYamlInt)) return yamlNumber(text, false);
  if (boolean && std::regex_match(text, kYamlTrue)) return true;
  if (boolean && std::regex_match(text, kYamlFalse)) return false;
  if (plain && std::regex_match(text, kYamlNull)) throw ConfigError(where + ": has no value");
  if (plain && std::regex_match(text, kYamlTimestamp)) refuseDateTime(key);
  if (plain) return text;
  throw ConfigError(where + ": '" + text + "' is not a value of the YAML tag " + tag);
}

void flatten(const YAML::Node& node, const std::string& key, const std::string& file,
             MapParamSource& out) {
  const std::string where = file + ": " + key;
  switch (node.Type()) {
    case YAML::NodeType::Map:
      for (const auto& kv : node) {
        const std::string child = kv.first.as<std::string>();
        flatten(kv.second, key.empty() ? child : key + "/" + child, file, out);
      }
      return;
    case YAML::NodeType::Scalar:
      out.set(key, scalarValue(node, key, where));
      return;
    case YAML::NodeType::Sequence: {
      std::vector<std::optional<MapParamSource::Value>> items;
      for (const auto& item : node) {
        if (item.IsScalar()) {
          items.emplace_back(scalarValue(item, key, where));
        } else {
          items.emplace_back(std::nullopt);
        }
      }
      out.set(key, makeList(key, items));
      return;
    }
    case YAML::NodeType::Null:
      throw ConfigError(where + ": has no value");
    case YAML::NodeType::Undefined:
      throw ConfigError(where + ": undefined");
  }
}

}  // namespace

void loadYamlFile(const std::string& path, MapParamSource& out) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a map");
  flatten(root, "", path, out);
}

MapParamSource loadConfigDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError(dir + ": not a configuration directory");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  if (ec) throw ConfigError(dir + ": cannot list directory: " + ec.message());
  if (files.empty()) throw ConfigError(dir + ": no *.yaml files");
  std::sort(files.begin(), files.end());
  MapParamSource src(dir);
  for (const auto& f : files) loadYamlFile(f, src);
  return src;
}

}  // namespace adcs
