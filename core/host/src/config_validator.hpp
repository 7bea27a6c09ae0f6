#pragma once
// The config validator behind loadConfig (config.cpp): checks a YAML tree
// against the parameters the host and every plugin it names declare, resolves
// defaults, paths and plugin choices, and collects every error with its file,
// line and column or its --set, not only the first.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/registry.hpp"

namespace surfscout {

/// A node as an error message shows it: its scalar, or what kind it is.
std::string describe(const YAML::Node& node);

class Validator {
 public:
  Validator(const Registry& registry, std::string source, std::filesystem::path base_dir,
            std::map<std::string, std::string> overrides, PluginLoading loading)
      : registry_(registry),
        source_(std::move(source)),
        base_dir_(std::move(base_dir)),
        overrides_(std::move(overrides)),
        loading_(loading) {}

  /// Every error found so far, in the order found.
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }
  /// Plugins named but not loaded (PluginLoading::kNone): their keys are unchecked.
  const std::vector<std::string>& uncheckedPlugins() const { return unchecked_; }
  /// Where each key given was written: "file:line:column" or its --set.
  const std::map<std::string, std::string>& locations() const { return locations_; }

  /// Records an error at `node`'s place, or at the --set that wrote `path`.
  void report(const YAML::Node& node, const std::string& path, std::string value, std::string rule);
  /// The values of `specs` read from the map `node` at `path` (absent or null:
  /// all defaults); unknown, duplicate, missing and invalid keys are reported.
  /// `has_type_key`: a plugin's map, whose `type` key names the plugin.
  ParamSet validateMap(const YAML::Node& node, const ParamSpecs& specs, const std::string& path,
                       bool has_type_key);

 private:
  // The innermost: `--set scene.mesh=…` creates `scene`, yet a wrong
  // `scene.start` belongs to `--set scene.start=…`.
  const std::string* overrideFor(const std::string& path) const;
  void recordLocation(const YAML::Node& node, const std::string& path);
  std::string unknownKeyRule(const std::string& key, const ParamSpecs& specs) const;
  // long double: its 64-bit mantissa holds every long long exactly, so an
  // integer one past a bound of 2^53 is not rounded onto the bound.
  bool checkRange(const YAML::Node& node, const ParamSpec& spec, const std::string& path,
                  long double x, const std::string& text);
  std::optional<ParamValue> validateValue(const YAML::Node& node, const ParamSpec& spec,
                                          const std::string& path);
  std::string resolvePath(const std::string& text, const std::string& path) const;
  std::optional<ParamValue> validateList(const YAML::Node& node, const ParamSpec& spec,
                                         const std::string& path);
  std::optional<ParamValue> validatePlugin(const YAML::Node& node, const ParamSpec& spec,
                                           const std::string& path);

  const Registry& registry_;
  std::string source_;
  std::filesystem::path base_dir_;
  std::map<std::string, std::string> overrides_;
  PluginLoading loading_;
  std::vector<std::string> unchecked_;
  std::map<std::string, std::string> locations_;
  std::vector<Diagnostic> diagnostics_;
  std::vector<std::string> default_chain_;  // the default plugins being expanded
};

}  // namespace surfscout
