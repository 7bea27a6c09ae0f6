#pragma once
// `surfscout validate` and `surfscout run`: one experiment config, checked
// or flown. Both read the config the same way (its --set overrides, the
// default plugin paths, which must load cleanly).

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace surfscout {

struct ValidateOptions {
  std::string config;
  std::vector<std::string> sets;
};

struct RunCommandOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<long long> seed;
  std::string out_dir = "results/run";
  bool no_progress = false;
};

CLI::App* addValidateSubcommand(CLI::App& app, ValidateOptions& options);
CLI::App* addRunSubcommand(CLI::App& app, RunCommandOptions& options);

/// Validates the whole tree, constructs every plugin it chooses and checks
/// the scene and robot; prints one OK line. Throws what those throw.
int runValidateCommand(const ValidateOptions& options);

/// Runs the exploration and writes its results folder. Returns 0, or 1 when
/// the collision audit counted a colliding step (the results are written);
/// throws on bad input and plugin failures (nothing is written).
int runRunCommand(const RunCommandOptions& options);

}  // namespace surfscout
