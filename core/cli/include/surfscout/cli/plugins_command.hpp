#pragma once
// `surfscout plugins`: every registered plugin and its declared parameters,
// as text or JSON (the source of docs/configuration.md).

#include <CLI/CLI.hpp>

namespace surfscout {

struct PluginsOptions {
  bool as_json = false;
};

CLI::App* addPluginsSubcommand(CLI::App& app, PluginsOptions& options);

/// Prints what loaded; returns 0, or 2 when a library on the plugin paths did
/// not load (the listing still shows the others).
int runPluginsCommand(const PluginsOptions& options);

}  // namespace surfscout
