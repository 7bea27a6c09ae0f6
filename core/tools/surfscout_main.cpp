// The surfscout command line: plugins, validate, run, sweep, report.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "cli_support.hpp"
#include "eval_command.hpp"
#include "report_command.hpp"
#include "surfscout/config.hpp"
#include "surfscout/experiment.hpp"
#include "surfscout/plugin_host.hpp"
#include "surfscout/registry.hpp"
#include "surfscout/robot.hpp"
#include "surfscout/scene.hpp"
#include "sweep_command.hpp"
#include "tour_command.hpp"

namespace {

using surfscout::cli::kExitBadInput;
using surfscout::cli::kExitRunFailed;

using nlohmann::json;
using surfscout::ParamSpec;
using surfscout::ParamSpecs;
using surfscout::ParamType;

json valueToJson(const surfscout::ParamValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, surfscout::PluginChoice>) {
          return json{{"type", v.type}};
        } else if constexpr (std::is_same_v<T, surfscout::Section>) {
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
           {"type", surfscout::toString(spec.type)},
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
    std::cout << indent << spec.name << " (" << surfscout::toString(spec.type);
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

void reportLoadErrors(const surfscout::PluginHost& host) {
  for (const auto& e : host.errors()) {
    std::cerr << "error: plugin path " << e.path << ": " << e.reason << "\n";
  }
}

int cmdPlugins(bool as_json) {
  surfscout::PluginHost host;
  surfscout::cli::loadDefaultPathsOffStdout(host);
  reportLoadErrors(host);
  if (as_json) {
    json out;
    out["version"] = surfscout::versionString();
    out["core_sections"] = specsToJson(surfscout::experimentSchema());
    json interfaces = json::object();
    for (const auto& interface : surfscout::knownInterfaces()) {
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
  for (const auto& interface : surfscout::knownInterfaces()) {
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

std::vector<surfscout::Override> parseOverrides(const std::vector<std::string>& sets,
                                                std::optional<long long> seed) {
  std::vector<surfscout::Override> overrides;
  for (const auto& s : sets) overrides.push_back(surfscout::parseOverride(s));
  if (seed) overrides.push_back({"seed", std::to_string(*seed)});
  return overrides;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"surfscout: surface-based exploration planners in a headless simulator"};
  app.set_version_flag("--version", surfscout::versionString());
  app.require_subcommand(1);

  auto* plugins = app.add_subcommand("plugins", "List every registered plugin and its parameters");
  bool as_json = false;
  plugins->add_flag("--json", as_json, "Machine-readable output");

  auto* validate = app.add_subcommand("validate", "Check a config without running it");
  std::string validate_file;
  std::vector<std::string> validate_sets;
  validate->add_option("config", validate_file, "Experiment config (YAML)")->required();
  validate->add_option("--set", validate_sets, "Override a key: a.b.c=VALUE (repeatable)");

  auto* run = app.add_subcommand("run", "Run one exploration and write its results folder");
  std::string run_file, out_dir = "results/run";
  std::vector<std::string> run_sets;
  std::optional<long long> seed;
  bool no_progress = false;
  run->add_option("config", run_file, "Experiment config (YAML)")->required();
  run->add_option("--seed", seed, "Random seed (overrides the config's seed)")
      ->check(surfscout::cli::integerIn(0, surfscout::kMaxSeed));
  run->add_option("--out", out_dir, "Results folder")->capture_default_str();
  run->add_option("--set", run_sets, "Override a key: a.b.c=VALUE (repeatable)");
  run->add_flag("--no-progress", no_progress, "Plain log lines even on a terminal");

  auto* tour = app.add_subcommand("tour", "Solve a TSPLIB / GTSP-LIB instance, print JSON");
  std::string tour_solver = "gtsp_two_opt", tour_file;
  std::uint64_t tour_seed = 1;
  double tour_budget_s = 10.0;
  tour->add_option("--solver", tour_solver, "Tour solver plugin")->capture_default_str();
  tour->add_option("file", tour_file, "Instance file (.tsp, .gtsp)")->required();
  tour->add_option("--seed", tour_seed, "Random seed")
      ->capture_default_str()
      ->check(surfscout::cli::integerIn(0, std::numeric_limits<std::uint64_t>::max()));
  tour->add_option("--budget-s", tour_budget_s, "Wall-clock budget")
      ->capture_default_str()
      ->check(surfscout::cli::positiveFinite());

  surfscout::EvalOptions eval_options;
  auto* eval = surfscout::addEvalSubcommand(app, eval_options);

  surfscout::ReportOptions report_options;
  auto* report = surfscout::addReportSubcommand(app, report_options);

  surfscout::SweepOptions sweep_options;
  auto* sweep = surfscout::addSweepSubcommand(app, sweep_options);

  // CLI11 answers a mistyped command with "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
      found = found || command->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + command->get_name();
    }
    if (!found) {
      std::cerr << "unknown command '" << argv[1] << "'; commands: " << known << "\n";
      return kExitBadInput;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every real usage
    // error is bad input like any other: exit 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (plugins->parsed()) return cmdPlugins(as_json);
    if (tour->parsed()) {
      return surfscout::runTourCommand(tour_solver, tour_file, tour_seed, tour_budget_s);
    }
    if (eval->parsed()) return surfscout::runEvalCommand(eval_options);
    if (report->parsed()) return surfscout::runReportCommand(report_options);
    if (sweep->parsed()) return surfscout::runSweepCommand(sweep_options);
    surfscout::PluginHost host;
    host.loadDefaultPaths();
    surfscout::cli::requireCleanLoad(host);
    const auto schema = surfscout::experimentSchema();
    if (validate->parsed()) {
      const auto config =
          surfscout::loadConfig(validate_file, parseOverrides(validate_sets, {}), schema, host);
      surfscout::checkRunInputs(config, host);
      const auto& root = config.root;
      std::cout << validate_file << ": OK (planner " << root.getPlugin("planner").type << ", map "
                << root.getPlugin("map").type << ", sensor " << root.getPlugin("sensor").type
                << ", scene " << root.getSection("scene").getString("mesh") << ", seed "
                << root.getInt("seed") << ")\n";
      return 0;
    }
    if (run->parsed()) {
      const auto config =
          surfscout::loadConfig(run_file, parseOverrides(run_sets, seed), schema, host);
      surfscout::RunOptions options;
      options.out_dir = out_dir;
      options.progress_bar = !no_progress && isatty(fileno(stderr));
      options.config_text = readFile(run_file);
      const auto outcome = surfscout::runExperiment(config, host, options);
      std::cout << "results: " << std::filesystem::absolute(out_dir).string() << "\n";
      return outcome.collisions == 0 ? 0 : 1;
    }
  } catch (const surfscout::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::SceneError& e) {
    std::cerr << "scene error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::RobotError& e) {
    std::cerr << "robot error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::RegistryError& e) {
    std::cerr << "plugin error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::ParamAccessError& e) {
    std::cerr << "plugin failure: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const surfscout::ParamError& e) {
    std::cerr << "config error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::ResultsFolderError& e) {
    std::cerr << "--out: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const surfscout::PluginFailure& e) {
    std::cerr << "plugin failure: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (...) {
    // A plugin may throw anything; std::terminate would lose the message.
    std::cerr << "error: an exception that is not a std::exception (thrown by a plugin?)\n";
    return kExitRunFailed;
  }
  return 0;
}
