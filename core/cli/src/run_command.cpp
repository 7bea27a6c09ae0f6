#include "surfscout/cli/run_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/files.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {

CLI::App* addRunSubcommand(CLI::App& app, RunCommandOptions& options) {
  auto* run = app.add_subcommand("run", "Run one exploration and write its results folder");
  run->add_option("config", options.config, "Experiment config (YAML)")->required();
  run->add_option("--seed", options.seed, "Random seed (overrides the config's seed)")
      ->check(cli::integerIn(0, kMaxSeed));
  run->add_option("--out", options.out_dir, "Results folder")->capture_default_str();
  run->add_option("--set", options.sets, "Override a key: a.b.c=VALUE (repeatable)");
  run->add_flag("--no-progress", options.no_progress, "Plain log lines even on a terminal");
  return run;
}

int runRunCommand(const RunCommandOptions& options) {
  PluginHost host;
  const auto config = cli::loadExperimentConfig(host, options.config, options.sets, options.seed);
  RunOptions run;
  run.out_dir = options.out_dir;
  run.progress_bar = !options.no_progress && ::isatty(::fileno(stderr));
  run.config_text = readFileLimited(options.config, kMaxTextInputBytes, "config file");
  const auto outcome = runExperiment(config, host, run);
  std::cout << "results: " << std::filesystem::absolute(options.out_dir).string() << "\n";
  return outcome.collisions == 0 ? 0 : kExitCollisions;
}

}  // namespace surfscout
