// Small command-line helpers shared by the tools: flags of the form "--name value" or
// "--name=value", errors that name the flag, exit status 2 on usage errors.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/types.h"

namespace adcs::cli {

/// A usage error: the message names the flag; tools print it and exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string name;  ///< without the leading "--"
  bool takes_value;
  std::string help;
};

class Args {
 public:
  /// Parse argv[first..]; unknown flags and missing values throw UsageError. Non-flag words
  /// are collected as positionals.
  Args(int argc, char** argv, int first, const std::vector<FlagSpec>& specs);
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string text(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;
  double positiveNumber(const std::string& name, double fallback) const;
  int integer(const std::string& name, int fallback, int lo, int hi) const;
  /// Comma-separated numbers, exactly `count` of them.
  std::vector<double> numbers(const std::string& name, std::size_t count) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

/// Parse a whole string as a finite double; throws UsageError naming `what`.
double parseNumber(const std::string& text, const std::string& what);

/// "--name VALUE  help" lines for a usage message.
std::string describeFlags(const std::vector<FlagSpec>& specs);

/// Run a tool's body: a UsageError prints "<tool>: <message>" with a --help hint and
/// returns 2, any other exception prints "<tool>: <message>" and returns 1.
int guarded(const char* tool, const std::function<int()>& body);

/// main() of a tool that takes flags only: parse them, answer --help with `usage` and the
/// flag list, refuse positional arguments, then `run`; errors as guarded().
int runFlagTool(const char* tool, const std::string& usage, int argc, char** argv,
                const std::vector<FlagSpec>& specs, const std::function<int(const Args&)>& run);

/// The configuration directory: --config, else $ADCS_CONFIG_DIR, else the build's.
std::string configDirectory(const Args& args, const char* compiled_default);

/// The configuration in configDirectory, checked whole as the node graph's simulator checks
/// it: the plant's and the flight software's loaders accept it, and every leaf is a key one of
/// them reads (an unknown key or a misspelt override is a ConfigError naming it, with the
/// closest known key: requireKnownKeys).
MapParamSource loadConfiguration(const Args& args, const char* compiled_default);

}  // namespace adcs::cli
