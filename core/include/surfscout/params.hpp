#pragma once
// Declared parameters. Every plugin (and every core config section) declares each
// of its parameters exactly once: name, type, default, unit, allowed range or set
// and a one-line doc. The config validator checks YAML against these
// declarations before anything is constructed, and the resolved values (defaults
// filled in) are what plugins receive and what is written beside every result.

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace surfscout {

/// kPath is a string naming a file; relative paths are resolved against the
/// config file's folder (or the working directory for --set values).
/// kSection is a nested map of declared keys (a core config section).
enum class ParamType { kBool, kInt, kDouble, kString, kPath, kDoubleList, kStringList, kPlugin, kSection };

const char* toString(ParamType type);

struct ParamSet;
class ParamSpecs;

/// A nested plugin choice: the plugin name (`type:` in YAML) and its parameters.
struct PluginChoice {
  std::string type;
  std::shared_ptr<const ParamSet> params;  // shared: ParamSets are copied cheaply
};

/// A nested core section.
struct Section {
  std::shared_ptr<const ParamSet> params;
};

using ParamValue = std::variant<bool, long long, double, std::string, std::vector<double>,
                                std::vector<std::string>, PluginChoice, Section>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::optional<ParamValue> default_value;  // none: the key is required
  std::string unit;                         // "m", "rad", "s", "" for dimensionless
  std::optional<double> min;                // inclusive, numbers and list elements
  std::optional<double> max;                // inclusive
  std::vector<std::string> allowed;         // strings: the allowed set (empty = any)
  std::size_t list_size = 0;                // double lists: exact length (0 = any)
  std::string plugin_interface;             // kPlugin: interface of the nested plugin
  std::shared_ptr<const ParamSpecs> section;  // kSection: the nested declarations
  std::string doc;

  /// Human-readable rule, e.g. "number in [0.1, 10] m" (used in error messages).
  std::string rule() const;
};

/// Fluent builders so declarations read as one line each.
class ParamSpecs {
 public:
  ParamSpecs& boolean(std::string name, bool def, std::string doc);
  ParamSpecs& integer(std::string name, long long def, std::optional<double> min,
                      std::optional<double> max, std::string unit, std::string doc);
  ParamSpecs& real(std::string name, double def, std::optional<double> min,
                   std::optional<double> max, std::string unit, std::string doc);
  ParamSpecs& text(std::string name, std::string def, std::vector<std::string> allowed,
                   std::string doc);
  ParamSpecs& requiredText(std::string name, std::string doc);
  ParamSpecs& path(std::string name, std::string def, std::string doc);
  ParamSpecs& textList(std::string name, std::vector<std::string> def, std::string doc);
  ParamSpecs& list(std::string name, std::vector<double> def, std::size_t size,
                   std::optional<double> min, std::optional<double> max, std::string unit,
                   std::string doc);
  ParamSpecs& requiredList(std::string name, std::size_t size, std::string unit,
                           std::string doc);
  /// A nested plugin of `interface`, defaulting to plugin `default_type` with its defaults.
  ParamSpecs& plugin(std::string name, std::string interface, std::string default_type,
                     std::string doc);
  ParamSpecs& section(std::string name, ParamSpecs nested, std::string doc);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  ParamSpecs& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Resolved, validated parameter values of one plugin or config section.
struct ParamSet {
  std::string owner;  // YAML path, e.g. "planner.sampler", for error messages
  std::map<std::string, ParamValue> values;

  bool getBool(const std::string& name) const;
  long long getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;
  const std::string& getString(const std::string& name) const;
  const std::vector<double>& getList(const std::string& name) const;
  const std::vector<std::string>& getTextList(const std::string& name) const;
  const PluginChoice& getPlugin(const std::string& name) const;
  const ParamSet& getSection(const std::string& name) const;

 private:
  const ParamValue& at(const std::string& name) const;
};

}  // namespace surfscout
