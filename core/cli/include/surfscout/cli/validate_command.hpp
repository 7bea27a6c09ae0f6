#pragma once
// `surfscout validate`: one experiment config checked without running it.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace surfscout {

struct ValidateOptions {
  std::string config;
  std::vector<std::string> sets;
  bool no_plugins = false;  // --no-plugins: load no library (PluginLoading::kNone)
};

CLI::App* addValidateSubcommand(CLI::App& app, ValidateOptions& options);

/// Loads the default plugin paths (which must load cleanly), validates the
/// whole tree with its --set overrides, constructs every plugin it chooses
/// and checks the scene and robot; prints one OK line. With --no-plugins no
/// library is loaded (not even the default paths): the scene, robot and run
/// sections are checked in full and the plugin sections named as unchecked.
/// Throws what those throw.
int runValidateCommand(const ValidateOptions& options);

}  // namespace surfscout
