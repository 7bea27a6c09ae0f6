#include "surfscout/cli/plugins_command.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/registry.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {
namespace {

using nlohmann::json;

json valueToJson(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, PluginChoice>) {
          return json{{"type", v.type}};
        } else if constexpr (std::is_same_v<T, Section>) {
          return json::object();
        } else {
          return json(v);
        }
      },
      value);
}

json specsToJson(const ParamSpecs& specs) {
  json out = json::array();
  for (const ParamSpec& spec : specs.specs()) {
    json p{{"name", spec.name},
           {"type", toString(spec.type)},
           {"unit", spec.unit},
           {"doc", spec.doc},
           {"rule", spec.rule()}};
    p["required"] = !spec.default_value.has_value();
    if (spec.default_value) p["default"] = valueToJson(*spec.default_value);
    if (spec.min) p["min"] = *spec.min;
    if (spec.max) p["max"] = *spec.max;
    if (!spec.allowed.empty()) p["allowed"] = spec.allowed;
    if (spec.list_size) p["size"] = spec.list_size;
    if (spec.type == ParamType::kPlugin) p["interface"] = spec.plugin_interface;
    if (spec.section) p["keys"] = specsToJson(*spec.section);
    out.push_back(std::move(p));
  }
  return out;
}

void printSpecsText(const ParamSpecs& specs, const std::string& indent) {
  for (const ParamSpec& spec : specs.specs()) {
    std::cout << indent << spec.name << " (" << toString(spec.type);
    if (!spec.unit.empty()) std::cout << ", " << spec.unit;
    std::cout << ")";
    if (spec.default_value && spec.type != ParamType::kSection) {
      std::cout << " = " << valueToJson(*spec.default_value).dump();
    } else if (!spec.default_value) {
      std::cout << " [required]";
    }
    std::cout << ": " << spec.doc << " [" << spec.rule() << "]\n";
    if (spec.section) printSpecsText(*spec.section, indent + "  ");
  }
}

void reportLoadErrors(const PluginHost& host) {
  for (const auto& e : host.errors()) {
    std::cerr << "error: plugin path " << e.path << ": " << e.reason << "\n";
  }
}

}  // namespace

int runPluginsCommand(const PluginsOptions& options) {
  const bool as_json = options.as_json;
  PluginHost host;
  cli::loadDefaultPathsOffStdout(host);
  reportLoadErrors(host);
  if (as_json) {
    json out;
    out["version"] = versionString();
    out["core_sections"] = specsToJson(experimentSchema());
    json interfaces = json::object();
    for (const auto& interface : knownInterfaces()) {
      json plugins = json::array();
      for (const auto* info : host.registry().list(interface)) {
        plugins.push_back(json{{"name", info->name},
                               {"doc", info->doc},
                               {"library", info->library},
                               {"parameters", specsToJson(info->params)}});
      }
      interfaces[interface] = std::move(plugins);
    }
    out["interfaces"] = std::move(interfaces);
    out["load_errors"] = json::array();
    for (const auto& e : host.errors()) {
      out["load_errors"].push_back(json{{"path", e.path}, {"reason", e.reason}});
    }
    std::cout << out.dump(2) << "\n";
    return host.errors().empty() ? 0 : kExitBadInput;
  }
  for (const auto& interface : knownInterfaces()) {
    std::cout << interface << ":\n";
    const auto plugins = host.registry().list(interface);
    if (plugins.empty()) std::cout << "  (none)\n";
    for (const auto* info : plugins) {
      std::cout << "  " << info->name << " - " << info->doc << "\n";
      printSpecsText(info->params, "      ");
    }
  }
  // The listing shows what did load; a library that did not is still an error.
  return host.errors().empty() ? 0 : kExitBadInput;
}

CLI::App* addPluginsSubcommand(CLI::App& app, PluginsOptions& options) {
  auto* plugins = app.add_subcommand("plugins", "List every registered plugin and its parameters");
  plugins->add_flag("--json", options.as_json, "Machine-readable output");
  return plugins;
}

}  // namespace surfscout
