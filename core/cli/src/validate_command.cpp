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
  validate->add_flag("--no-plugins", options.no_plugins,
                     "Load no plugin library (a config's plugin_paths runs code): check the "
                     "scene, robot and run sections, not the plugins' own");
  return validate;
}

namespace {

/// Without plugins: what the referee reads (scene, robot, run) is checked in
/// full; each plugin section only for its `type`.
int validateWithoutPlugins(const ValidateOptions& options) {
  PluginHost host;
  const auto config =
      cli::loadExperimentConfig(host, options.config, options.sets, {}, PluginLoading::kNone);
  checkRefereeInputs(config);
  std::cout << options.config << ": OK without loading plugins (scene "
            << config.root.getSection("scene").getString("mesh") << ", seed "
            << config.root.getInt("seed") << "); not checked, as they need their plugins:";
  const char* separator = " ";
  for (const auto& plugin : config.unchecked_plugins) {
    std::cout << separator << plugin;
    separator = ", ";
  }
  std::cout << "\n";
  return 0;
}

}  // namespace

int runValidateCommand(const ValidateOptions& options) {
  if (options.no_plugins) return validateWithoutPlugins(options);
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
