#pragma once
// Experiment configs: YAML validated as a whole against the declared parameters
// of the core sections and of every plugin chosen by `type:`, before anything is
// constructed. Every problem is reported at once, each naming file, line,
// column, YAML path, value and the violated rule.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"

namespace surfscout {

class PluginHost;
class Registry;

struct Diagnostic {
  std::string source;  // file name, or "--set key=value"
  int line = 0;        // 1-based; 0 when unknown
  int column = 0;      // 1-based; 0 when unknown
  std::string path;    // YAML path, e.g. "planner.sampler.edge_length_m"
  std::string value;   // offending value as written ("" when missing)
  std::string rule;    // what was expected

  /// "file:line:col: path = value: rule"
  std::string format() const;
};

/// Every problem found in a config, each a Diagnostic; the message lists them.
class ConfigError : public InputError {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// One `--set a.b.c=VALUE` from the command line; VALUE is parsed as YAML.
struct Override {
  std::string path;
  std::string value;
};

/// Throws ConfigError when `arg` is not of the form key.path=value.
Override parseOverride(const std::string& arg);

struct LoadedConfig {
  std::filesystem::path file;
  ParamSet root;  // every key resolved, defaults filled in
};

/// Reads `file`, applies `overrides`, loads the libraries named by
/// `plugin_paths` into `host`, then validates the whole tree against `schema`.
/// Throws ConfigError listing every problem found.
LoadedConfig loadConfig(const std::filesystem::path& file, const std::vector<Override>& overrides,
                        const ParamSpecs& schema, PluginHost& host);

/// Validates an in-memory YAML text (tests).
LoadedConfig loadConfigText(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides, const ParamSpecs& schema,
                            PluginHost& host);

/// The resolved tree as YAML (what config.resolved.yaml holds).
std::string toYaml(const ParamSet& params);

}  // namespace surfscout
