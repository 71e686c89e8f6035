#include "cubesat_adcs/config/yaml_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

namespace adcs {

namespace {

bool parseDouble(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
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
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      double d = 0.0;
      if (node.Tag() != "!" && parseDouble(text, d)) {
        out.set(key, d);
      } else if (node.Tag() != "!" && (text == "true" || text == "false")) {
        out.set(key, text == "true");
      } else {
        out.set(key, text);
      }
      return;
    }
    case YAML::NodeType::Sequence: {
      std::vector<double> nums;
      std::vector<std::string> texts;
      for (const auto& item : node) {
        if (!item.IsScalar()) throw ConfigError(where + ": lists may hold only scalars");
        double d = 0.0;
        if (parseDouble(item.Scalar(), d)) {
          nums.push_back(d);
        }
        texts.push_back(item.Scalar());
      }
      if (!texts.empty() && nums.size() == texts.size()) {
        out.set(key, nums);
      } else if (nums.empty()) {
        out.set(key, texts);
      } else {
        throw ConfigError(where + ": a list must hold only numbers or only strings");
      }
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
