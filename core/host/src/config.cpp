#include "surfscout/host/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <sstream>

#include "config_validator.hpp"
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
        std::error_code not_a_folder;  // a bad name is then loadLibrary's error to report
        if (std::filesystem::is_directory(p, not_a_folder)) {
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
