#include "cli.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/plant/plant_config.h"

namespace adcs::cli {

double parseNumber(const std::string& text, const std::string& what) {
  try {
    return adcs::parseFiniteNumber(text, what);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

Args::Args(int argc, char** argv, int first, const std::vector<FlagSpec>& specs) {
  for (int i = first; i < argc; ++i) {
    std::string word = argv[i];
    if (word.rfind("--", 0) != 0 || word == "--") {
      positionals_.push_back(word);
      continue;
    }
    std::string name = word.substr(2);
    std::string value;
    bool inline_value = false;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const FlagSpec* spec = nullptr;
    for (const auto& s : specs) {
      if (s.name == name) spec = &s;
    }
    if (spec == nullptr) throw UsageError("unknown flag --" + name);
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= argc) throw UsageError("--" + name + ": missing value");
      value = argv[++i];
    } else if (!spec->takes_value && inline_value) {
      throw UsageError("--" + name + ": takes no value");
    }
    values_[name] = value;
  }
}

std::string Args::text(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : parseNumber(it->second, "--" + name);
}

double Args::positiveNumber(const std::string& name, double fallback) const {
  const double v = number(name, fallback);
  if (!(v > 0.0)) throw UsageError("--" + name + ": must be positive");
  return v;
}

int Args::integer(const std::string& name, int fallback, int lo, int hi) const {
  const double v = number(name, fallback);
  if (v != std::floor(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "--" << name << ": must be an integer in [" << lo << ", " << hi << "]";
    throw UsageError(os.str());
  }
  return static_cast<int>(v);
}

std::vector<double> Args::numbers(const std::string& name, std::size_t count) const {
  const std::string text = values_.at(name);
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(parseNumber(item, "--" + name));
  if (out.size() != count || (!text.empty() && text.back() == ',')) {
    std::ostringstream os;
    os << "--" << name << ": expected " << count << " comma-separated numbers, got '" << text
       << "'";
    throw UsageError(os.str());
  }
  return out;
}

std::string describeFlags(const std::vector<FlagSpec>& specs) {
  std::ostringstream os;
  for (const auto& s : specs) {
    std::string head = "  --" + s.name + (s.takes_value ? " VALUE" : "");
    if (head.size() < 26) head.resize(26, ' ');
    os << head << " " << s.help << "\n";
  }
  return os.str();
}

int guarded(const char* tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n(%s --help for usage)\n", tool, e.what(), tool);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    return 1;
  }
}

int runFlagTool(const char* tool, const std::string& usage, int argc, char** argv,
                const std::vector<FlagSpec>& specs, const std::function<int(const Args&)>& run) {
  return guarded(tool, [&] {
    const Args args(argc, argv, 1, specs);
    if (args.has("help")) {
      std::cout << usage << "flags:\n" << describeFlags(specs);
      return 0;
    }
    if (!args.positionals().empty()) {
      throw UsageError("unexpected argument '" + args.positionals()[0] + "'");
    }
    return run(args);
  });
}

std::string configDirectory(const Args& args, const char* compiled_default) {
  if (args.has("config")) return args.text("config", "");
  if (const char* env = std::getenv("ADCS_CONFIG_DIR")) return env;
  return compiled_default;
}

MapParamSource loadConfiguration(const Args& args, const char* compiled_default) {
  MapParamSource config = loadConfigDirectory(configDirectory(args, compiled_default));
  loadPlantConfig(config);
  loadOnboardConfig(config);
  requireKnownKeys(config);
  return config;
}

}  // namespace adcs::cli
