#pragma once
// `surfscout validate`: one experiment config checked without running it.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace surfscout {

struct ValidateOptions {
  std::string config;
  std::vector<std::string> sets;
};

CLI::App* addValidateSubcommand(CLI::App& app, ValidateOptions& options);

/// Loads the default plugin paths (which must load cleanly), validates the
/// whole tree with its --set overrides, constructs every plugin it chooses
/// and checks the scene and robot; prints one OK line. Throws what those throw.
int runValidateCommand(const ValidateOptions& options);

}  // namespace surfscout
