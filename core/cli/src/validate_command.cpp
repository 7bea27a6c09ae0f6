#include "surfscout/cli/validate_command.hpp"

#include <iostream>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {

CLI::App* addValidateSubcommand(CLI::App& app, ValidateOptions& options) {
  auto* validate = app.add_subcommand("validate", "Check a config without running it");
  validate->add_option("config", options.config, "Experiment config (YAML)")->required();
  validate->add_option("--set", options.sets, "Override a key: a.b.c=VALUE (repeatable)");
  return validate;
}

int runValidateCommand(const ValidateOptions& options) {
  PluginHost host;
  const auto config = cli::loadExperimentConfig(host, options.config, options.sets, {});
  checkRunInputs(config, host);
  const auto& root = config.root;
  std::cout << options.config << ": OK (planner " << root.getPlugin("planner").type << ", map "
            << root.getPlugin("map").type << ", sensor " << root.getPlugin("sensor").type
            << ", scene " << root.getSection("scene").getString("mesh") << ", seed "
            << root.getInt("seed") << ")\n";
  return 0;
}

}  // namespace surfscout
