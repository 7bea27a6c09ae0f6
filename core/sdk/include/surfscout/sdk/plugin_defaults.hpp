#pragma once
// The defaults a plugin declares, resolved: what a config holding only
// `type: NAME` means for a plugin, nested plugins included. The config
// validator fills absent keys the same way, and tests and conformance suites
// build plugins from these defaults without writing YAML.

#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/registry.hpp"

namespace surfscout {

/// The parameters of plugin `name` of `interface` with every default filled in,
/// nested plugins included (what a config with just `type: name` resolves to).
/// Throws RegistryError when the plugin is unknown, or when the declared
/// defaults nest without end (A's default nested plugin is B, B's is A).
PluginChoice defaultChoice(const Registry& registry, const std::string& interface,
                           const std::string& name);

/// "sampler 'b' -> sampler 'a' -> sampler 'b'" when expanding `key` (a default
/// plugin, "sampler 'b'") would repeat one of `chain`, the default plugins
/// being expanded, outermost first; nullopt otherwise.
std::optional<std::string> defaultCycle(const std::vector<std::string>& chain,
                                        const std::string& key);

}  // namespace surfscout
