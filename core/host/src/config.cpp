#include "surfscout/host/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "surfscout/host/plugin_host.hpp"
#include "surfscout/host/yaml_document.hpp"
#include "surfscout/sdk/registry.hpp"

namespace surfscout {

namespace {

/// A value (or a --set holding one) is echoed so the user can find it, not
/// whole: a 1 MB string would bury the message.
std::string abbreviated(const std::string& text) {
  constexpr std::size_t kMaxChars = 120;
  constexpr std::size_t kKeptChars = 100;
  if (text.size() <= kMaxChars) return text;
  return text.substr(0, kKeptChars) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace

std::string Diagnostic::format() const {
  std::ostringstream out;
  out << abbreviated(source);
  if (line > 0) out << ":" << line << ":" << column;
  out << ": " << (path.empty() ? "<root>" : path);
  if (!value.empty()) out << " = " << abbreviated(value);
  out << ": " << rule;
  return out.str();
}

namespace {

std::string joinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string text = std::to_string(diagnostics.size()) + " config error" +
                     (diagnostics.size() == 1 ? "" : "s") + ":";
  for (const auto& d : diagnostics) text += "\n  " + d.format();
  return text;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string describe(const YAML::Node& node) {
  if (!node || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "<list>";
  return "<map>";
}

std::optional<double> parseDouble(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parseInt(const std::string& text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

class Validator {
 public:
  Validator(const Registry& registry, std::string source, std::filesystem::path base_dir,
            std::map<std::string, std::string> overrides, PluginLoading loading)
      : registry_(registry),
        source_(std::move(source)),
        base_dir_(std::move(base_dir)),
        overrides_(std::move(overrides)),
        loading_(loading) {}

  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }
  const std::vector<std::string>& uncheckedPlugins() const { return unchecked_; }
  const std::map<std::string, std::string>& locations() const { return locations_; }

  void report(const YAML::Node& node, const std::string& path, std::string value,
              std::string rule) {
    Diagnostic d;
    d.path = path;
    d.value = std::move(value);
    d.rule = std::move(rule);
    if (const auto* set = overrideFor(path)) {
      d.source = *set;
    } else {
      d.source = source_;
      if (node && node.Mark().line >= 0) {
        d.line = node.Mark().line + 1;
        d.column = node.Mark().column + 1;
      }
    }
    diagnostics_.push_back(std::move(d));
  }

  ParamSet validateMap(const YAML::Node& node, const ParamSpecs& specs, const std::string& path,
                       bool has_type_key) {
    ParamSet out;
    out.owner = path;
    const bool absent = !node || node.IsNull();
    if (!absent && !node.IsMap()) {
      report(node, path, describe(node), "expected a map");
      return out;
    }
    std::set<std::string> seen;
    if (!absent) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string key = it->first.Scalar();
        const std::string key_path = joinParamPath(path, key);
        if (!seen.insert(key).second) {
          report(it->first, key_path, "", "duplicate key");
          continue;
        }
        if (has_type_key && key == "type") continue;
        if (!specs.find(key)) report(it->first, key_path, "", unknownKeyRule(key, specs));
      }
    }
    for (const auto& spec : specs.specs()) {
      const std::string key_path = joinParamPath(path, spec.name);
      const YAML::Node child = absent ? YAML::Node() : node[spec.name];
      if (child.IsDefined() && !absent && child.IsNull() && spec.type == ParamType::kPlugin) {
        // `planner: ~` or `--set planner=null` would otherwise swap in the
        // default plugin without a word.
        report(child, key_path, "null",
               spec.rule() + "; leave the key out to get the default ('" +
                   std::get<PluginChoice>(*spec.default_value).type + "')");
      } else if (child.IsDefined() && !absent) {
        recordLocation(child, key_path);
        if (auto value = validateValue(child, spec, key_path)) out.values[spec.name] = *value;
      } else if (spec.type == ParamType::kPlugin || spec.type == ParamType::kSection) {
        if (auto value = validateValue(YAML::Node(), spec, key_path)) {
          out.values[spec.name] = *value;
        }
      } else if (spec.default_value) {
        out.values[spec.name] = *spec.default_value;
      } else {
        report(node, key_path, "", "missing required key (" + spec.rule() + ")");
      }
    }
    return out;
  }

 private:
  // The innermost: `--set scene.mesh=…` creates `scene`, yet a wrong
  // `scene.start` belongs to `--set scene.start=…`.
  const std::string* overrideFor(const std::string& path) const {
    const std::string* best = nullptr;
    std::size_t best_length = 0;
    for (const auto& [set_path, text] : overrides_) {
      if ((path == set_path || path.starts_with(set_path + ".") ||
           path.starts_with(set_path + "[")) &&
          (best == nullptr || set_path.size() > best_length)) {
        best = &text;
        best_length = set_path.size();
      }
    }
    return best;
  }

  void recordLocation(const YAML::Node& node, const std::string& path) {
    if (const auto* set = overrideFor(path)) {
      locations_[path] = *set;
    } else if (node.Mark().line >= 0) {
      locations_[path] = source_ + ":" + std::to_string(node.Mark().line + 1) + ":" +
                         std::to_string(node.Mark().column + 1);
    }
  }

  std::string unknownKeyRule(const std::string& key, const ParamSpecs& specs) const {
    std::string known, closest;
    std::size_t best = 3;  // suggest only near misses
    for (const auto& spec : specs.specs()) {
      known += (known.empty() ? "" : ", ") + spec.name;
      if (const std::size_t d = editDistance(key, spec.name); d < best) {
        best = d;
        closest = spec.name;
      }
    }
    std::string rule = "unknown key";
    if (!closest.empty()) rule += " (did you mean '" + closest + "'?)";
    return rule + "; known keys: " + (known.empty() ? "(none)" : known);
  }

  // long double: its 64-bit mantissa holds every long long exactly, so an
  // integer one past a bound of 2^53 is not rounded onto the bound.
  bool checkRange(const YAML::Node& node, const ParamSpec& spec, const std::string& path,
                  long double x, const std::string& text) {
    if ((spec.min && x < static_cast<long double>(*spec.min)) ||
        (spec.max && x > static_cast<long double>(*spec.max))) {
      report(node, path, text, "out of range: " + spec.rule());
      return false;
    }
    return true;
  }

  std::optional<ParamValue> validateValue(const YAML::Node& node, const ParamSpec& spec,
                                          const std::string& path) {
    const bool scalar = node && node.IsScalar();
    const std::string text = describe(node);
    switch (spec.type) {
      case ParamType::kBool:
        if (scalar && (text == "true" || text == "false")) return text == "true";
        break;
      case ParamType::kInt:
        if (scalar) {
          if (auto x = parseInt(text)) {
            if (!checkRange(node, spec, path, static_cast<long double>(*x), text)) {
              return std::nullopt;
            }
            return *x;
          }
        }
        break;
      case ParamType::kDouble:
        if (scalar) {
          if (auto x = parseDouble(text)) {
            if (!checkRange(node, spec, path, *x, text)) return std::nullopt;
            return *x;
          }
        }
        break;
      case ParamType::kString:
        if (scalar) {
          if (!spec.allowed.empty() &&
              std::find(spec.allowed.begin(), spec.allowed.end(), text) == spec.allowed.end()) {
            report(node, path, text, "not allowed: " + spec.rule());
            return std::nullopt;
          }
          return text;
        }
        break;
      case ParamType::kPath:
        if (scalar) return resolvePath(text, path);
        break;
      case ParamType::kDoubleList:
        return validateList(node, spec, path);
      case ParamType::kStringList:
        if (node && node.IsSequence()) {
          std::vector<std::string> items;
          bool ok = true;
          for (std::size_t i = 0; i < node.size(); ++i) {
            if (!node[i].IsScalar()) {
              report(node[i], path + "[" + std::to_string(i) + "]", describe(node[i]),
                     "expected a string");
              ok = false;
            } else {
              items.push_back(node[i].Scalar());
            }
          }
          if (ok) return items;
          return std::nullopt;
        }
        break;
      case ParamType::kPlugin:
        return validatePlugin(node, spec, path);
      case ParamType::kSection:
        return Section{std::make_shared<const ParamSet>(
            validateMap(node, *spec.section, path, /*has_type_key=*/false))};
    }
    report(node, path, text, spec.rule());
    return std::nullopt;
  }

  std::string resolvePath(const std::string& text, const std::string& path) const {
    // Empty means "the bundled default"; "builtin:NAME" names a generated resource.
    if (text.empty() || text.starts_with("builtin:")) return text;
    std::filesystem::path p(text);
    if (p.is_absolute()) return p.lexically_normal().string();
    const std::filesystem::path base =
        overrideFor(path) ? std::filesystem::current_path() : base_dir_;
    return (base / p).lexically_normal().string();
  }

  std::optional<ParamValue> validateList(const YAML::Node& node, const ParamSpec& spec,
                                         const std::string& path) {
    if (!node || !node.IsSequence()) {
      report(node, path, describe(node), spec.rule());
      return std::nullopt;
    }
    if (spec.list_size && node.size() != spec.list_size) {
      report(node, path, "<list of " + std::to_string(node.size()) + ">", spec.rule());
      return std::nullopt;
    }
    std::vector<double> items;
    bool ok = true;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      auto x = node[i].IsScalar() ? parseDouble(node[i].Scalar()) : std::nullopt;
      if (!x) {
        report(node[i], item_path, describe(node[i]), spec.rule());
        ok = false;
      } else if (!checkRange(node[i], spec, item_path, *x, node[i].Scalar())) {
        ok = false;
      } else {
        items.push_back(*x);
      }
    }
    if (!ok) return std::nullopt;
    return items;
  }

  std::optional<ParamValue> validatePlugin(const YAML::Node& node, const ParamSpec& spec,
                                           const std::string& path) {
    const bool absent = !node || node.IsNull();
    if (!absent && !node.IsMap()) {
      report(node, path, describe(node), spec.rule());
      return std::nullopt;
    }
    std::string type = std::get<PluginChoice>(*spec.default_value).type;
    const bool has_type = !absent && node["type"];
    // A fresh node, not an assignment: yaml-cpp's operator= writes through to
    // the node referred to.
    const YAML::Node type_node = has_type ? node["type"] : node;
    if (has_type) {
      if (!type_node.IsScalar()) {
        report(type_node, joinParamPath(path, "type"), describe(type_node),
               "expected a plugin name");
        return std::nullopt;
      }
      type = type_node.Scalar();
    }
    if (type.empty()) {
      report(node, joinParamPath(path, "type"), "", "missing required key (" + spec.rule() + ")");
      return std::nullopt;
    }
    const PluginInfo* info = registry_.find(spec.plugin_interface, type);
    if (!info && loading_ == PluginLoading::kNone) {
      unchecked_.push_back(spec.plugin_interface + " '" + type + "' (" + path + ")");
      return PluginChoice{type, std::make_shared<ParamSet>()};
    }
    if (!info) {
      std::string known;
      for (const auto& name : registry_.names(spec.plugin_interface)) {
        known += (known.empty() ? "" : ", ") + name;
      }
      report(type_node, joinParamPath(path, "type"), type,
             "unknown " + spec.plugin_interface +
                 " plugin; known: " + (known.empty() ? "(none loaded)" : known));
      return std::nullopt;
    }
    // Only defaults can nest without end (YAML text is finite): A's default
    // nested plugin B whose default nested plugin is A again.
    const std::string key = spec.plugin_interface + " '" + type + "'";
    if (absent) {
      if (const auto cycle = defaultCycle(default_chain_, key)) {
        report(node, path, type,
               "the defaults nest without end (" + *cycle + "); give " + path +
                   " explicitly, or fix the plugins' declared defaults");
        return std::nullopt;
      }
      default_chain_.push_back(key);
    }
    auto params = std::make_shared<ParamSet>(validateMap(node, info->params, path, true));
    if (absent) default_chain_.pop_back();
    return PluginChoice{type, std::move(params)};
  }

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

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// Applies one --set to the tree; returns a diagnostic when it cannot. The
// maps it had to create are appended to `created` (dotted paths): what is
// wrong inside them is the --set's doing, not the config file's.
std::optional<Diagnostic> applyOverride(YAML::Node& root, const Override& o,
                                        const std::string& source,
                                        std::vector<std::string>& created) {
  auto fail = [&](std::string rule) {
    return Diagnostic{source, 0, 0, o.path, o.value, std::move(rule)};
  };
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    return fail("value is not valid YAML: " + e.msg);
  }
  const auto parts = splitPath(o.path);
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (!part.empty() && std::all_of(part.begin(), part.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; })) {
      std::string list;
      for (std::size_t k = 0; k < i; ++k) list += (k ? "." : "") + parts[k];
      return fail("a list is set whole, not by element: --set " + list + "=[...]");
    }
  }
  YAML::Node cursor = root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (i ? "." : "") + parts[i];
    YAML::Node next = cursor[parts[i]];
    if (!next || next.IsNull()) {
      cursor[parts[i]] = YAML::Node(YAML::NodeType::Map);
      created.push_back(path);
    } else if (!next.IsMap()) {
      return fail("cannot set a key inside '" + parts[i] + "', which is not a map");
    }
    cursor.reset(cursor[parts[i]]);
  }
  cursor[parts.back()] = value;
  return std::nullopt;
}

LoadedConfig loadTree(YAML::Node root, const std::filesystem::path& file, const std::string& source,
                      const std::filesystem::path& base_dir, const std::vector<Override>& overrides,
                      const ParamSpecs& schema, PluginHost& host, PluginLoading loading) {
  std::vector<Diagnostic> early;
  // Every key has a default, so an empty file would run the whole default
  // experiment for hours: what was meant is almost surely another file.
  if (!root || root.IsNull() || (root.IsMap() && root.size() == 0)) {
    throw ConfigError({Diagnostic{source, 0, 0, "", "",
                                  "the config holds no keys (empty, or comments only); a config "
                                  "chooses at least its scene and planner, e.g. "
                                  "configs/quick_sbe.yaml"}});
  }
  if (!root.IsMap()) {
    throw ConfigError({Diagnostic{source, root.Mark().line + 1, root.Mark().column + 1, "",
                                  describe(root), "the config must be a map"}});
  }
  std::map<std::string, std::string> override_sources;
  for (const auto& o : overrides) {
    const std::string text = "--set " + o.path + "=" + o.value;
    std::vector<std::string> created;
    if (auto d = applyOverride(root, o, text, created)) {
      early.push_back(*d);
    } else {
      override_sources[o.path] = text;
      for (const auto& path : created) override_sources.emplace(path, text);
    }
  }
  // plugin_paths must be loaded before the plugin sections can be checked.
  Validator validator(host.registry(), source, base_dir, override_sources, loading);
  if (const ParamSpec* spec = schema.find("plugin_paths")) {
    ParamSpecs only;
    only.textList(spec->name, {}, spec->doc);
    YAML::Node subset(YAML::NodeType::Map);
    if (root["plugin_paths"]) subset["plugin_paths"] = root["plugin_paths"];
    ParamSet paths = validator.validateMap(subset, only, "", false);
    if (validator.diagnostics().empty() && loading == PluginLoading::kLoad) {
      const auto& list = paths.getTextList("plugin_paths");
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::filesystem::path p(list[i]);
        if (p.is_relative()) p = base_dir / p;
        const std::size_t before = host.errors().size();
        if (std::filesystem::is_directory(p)) {
          host.loadDirectory(p);
        } else {
          host.loadLibrary(p);
        }
        for (std::size_t e = before; e < host.errors().size(); ++e) {
          validator.report(root["plugin_paths"][i], "plugin_paths[" + std::to_string(i) + "]",
                           host.errors()[e].path, "cannot load plugin: " + host.errors()[e].reason);
        }
      }
    }
    early.insert(early.end(), validator.diagnostics().begin(), validator.diagnostics().end());
    validator.diagnostics().clear();
  }
  LoadedConfig config;
  config.file = file;
  config.root = validator.validateMap(root, schema, "", false);
  config.unchecked_plugins = validator.uncheckedPlugins();
  config.locations = validator.locations();
  // The whole-tree pass checks plugin_paths a second time.
  for (const Diagnostic& d : validator.diagnostics()) {
    if (d.path != "plugin_paths" && !d.path.starts_with("plugin_paths[")) early.push_back(d);
  }
  if (!early.empty()) throw ConfigError(std::move(early));
  return config;
}

}  // namespace

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : InputError(joinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

Override parseOverride(const std::string& arg) {
  const auto eq = arg.find('=');
  const std::string path = arg.substr(0, eq);
  const auto parts = splitPath(path);
  const bool empty_part =
      std::any_of(parts.begin(), parts.end(), [](const auto& p) { return p.empty(); });
  if (eq == std::string::npos || path.empty() || empty_part || path.back() == '.') {
    throw ConfigError({Diagnostic{"--set " + arg, 0, 0, path, "",
                                  "expected key.path=value, e.g. planner.lambda=0.5"}});
  }
  return Override{path, arg.substr(eq + 1)};
}

LoadedConfig loadConfig(const std::filesystem::path& file, const std::vector<Override>& overrides,
                        const ParamSpecs& schema, PluginHost& host, PluginLoading loading) {
  const std::string source = file.string();
  const YAML::Node root = parseYamlDocument(readYamlFile(file, "config"), source);
  const auto base_dir = std::filesystem::absolute(file).parent_path();
  return loadTree(root, file, source, base_dir, overrides, schema, host, loading);
}

LoadedConfig loadConfigText(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides, const ParamSpecs& schema,
                            PluginHost& host) {
  const YAML::Node root = parseYamlDocument(text, source_name);
  return loadTree(root, source_name, source_name, std::filesystem::current_path(), overrides,
                  schema, host, PluginLoading::kLoad);
}

std::string configLocation(const LoadedConfig& config, const std::string& path) {
  for (std::string key = path; !key.empty();) {
    if (const auto it = config.locations.find(key); it != config.locations.end()) return it->second;
    const auto dot = key.rfind('.');
    key = dot == std::string::npos ? "" : key.substr(0, dot);
  }
  return config.file.string();
}
}  // namespace surfscout
