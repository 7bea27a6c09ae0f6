#include "surfscout/sdk/plugin_defaults.hpp"

#include <algorithm>
#include <memory>

namespace surfscout {
namespace {

using DefaultChain = std::vector<std::string>;

PluginChoice defaultChoiceOf(const Registry& registry, const std::string& interface,
                             const std::string& name, DefaultChain& chain);

ParamSet defaultsOf(const Registry& registry, const ParamSpecs& specs, const std::string& owner,
                    DefaultChain& chain);

ParamValue defaultValueOf(const Registry& registry, const ParamSpec& spec, const std::string& owner,
                          DefaultChain& chain) {
  if (spec.type == ParamType::kPlugin) {
    return defaultChoiceOf(registry, spec.plugin_interface,
                           std::get<PluginChoice>(*spec.default_value).type, chain);
  }
  if (spec.type == ParamType::kSection) {
    return Section{std::make_shared<const ParamSet>(
        defaultsOf(registry, *spec.section, joinParamPath(owner, spec.name), chain))};
  }
  if (!spec.default_value) {
    throw RegistryError(joinParamPath(owner, spec.name) + " has no default value");
  }
  return *spec.default_value;
}

ParamSet defaultsOf(const Registry& registry, const ParamSpecs& specs, const std::string& owner,
                    DefaultChain& chain) {
  ParamSet out;
  out.owner = owner;
  for (const auto& spec : specs.specs()) {
    out.values[spec.name] = defaultValueOf(registry, spec, owner, chain);
  }
  return out;
}

PluginChoice defaultChoiceOf(const Registry& registry, const std::string& interface,
                             const std::string& name, DefaultChain& chain) {
  const PluginInfo* info = registry.find(interface, name);
  if (!info) {
    std::string known;
    for (const auto& n : registry.names(interface)) known += (known.empty() ? "" : ", ") + n;
    throw RegistryError("unknown " + interface + " plugin '" + name +
                        "'; known: " + (known.empty() ? "(none loaded)" : known));
  }
  const std::string key = interface + " '" + name + "'";
  if (const auto cycle = defaultCycle(chain, key)) {
    throw RegistryError("the plugins' declared defaults nest without end (" + *cycle + ")");
  }
  chain.push_back(key);
  PluginChoice choice{name, std::make_shared<const ParamSet>(
                                defaultsOf(registry, info->params, interface + ":" + name, chain))};
  chain.pop_back();
  return choice;
}

}  // namespace

std::optional<std::string> defaultCycle(const std::vector<std::string>& chain,
                                        const std::string& key) {
  if (std::find(chain.begin(), chain.end(), key) == chain.end()) return std::nullopt;
  std::string text;
  for (const auto& k : chain) text += k + " -> ";
  return text + key;
}

PluginChoice defaultChoice(const Registry& registry, const std::string& interface,
                           const std::string& name) {
  DefaultChain chain;
  return defaultChoiceOf(registry, interface, name, chain);
}

}  // namespace surfscout
