#pragma once
// Experiment configs: YAML validated as a whole against the declared parameters
// of the core sections and of every plugin chosen by `type:`, before anything is
// constructed. Every problem is reported at once, each naming file, line,
// column, YAML path, value and the violated rule.

#include <filesystem>
#include <map>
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
  /// With PluginLoading::kNone, the plugin sections left unchecked
  /// ("planner 'sbe'"), their parameters unresolved; empty otherwise.
  std::vector<std::string> unchecked_plugins;
  /// Where each key given was written: "file:line:column", or the
  /// "--set key=value" that set it. Keys left to their defaults are absent.
  std::map<std::string, std::string> locations;
};

/// Where `path` (a dotted key, "scene.start") or its nearest given parent
/// was written, for an error found after validation (a scene's start inside
/// the structure); the config file's name when neither was written.
std::string configLocation(const LoadedConfig& config, const std::string& path);

/// Whether loading a config may load plugin libraries. A config's
/// plugin_paths names libraries, and loading one runs its code: kNone checks
/// everything but the plugin sections without loading anything, for a config
/// that is not trusted (`surfscout validate --no-plugins`).
enum class PluginLoading { kLoad, kNone };

/// Reads `file`, applies `overrides`, loads the libraries named by
/// `plugin_paths` into `host` (kLoad), then validates the whole tree against
/// `schema`.
/// Throws ConfigError listing every problem found.
LoadedConfig loadConfig(const std::filesystem::path& file, const std::vector<Override>& overrides,
                        const ParamSpecs& schema, PluginHost& host,
                        PluginLoading loading = PluginLoading::kLoad);

/// Validates an in-memory YAML text (tests).
LoadedConfig loadConfigText(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides, const ParamSpecs& schema,
                            PluginHost& host);

/// The resolved tree as YAML (what config.resolved.yaml holds).
std::string toYaml(const ParamSet& params);

}  // namespace surfscout
