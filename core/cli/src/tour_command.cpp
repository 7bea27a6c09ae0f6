#include "surfscout/cli/tour_command.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <limits>
#include <memory>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/host/plugin_failure.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/sdk/tsplib.hpp"

namespace surfscout {

CLI::App* addTourSubcommand(CLI::App& app, TourOptions& options) {
  auto* tour = app.add_subcommand("tour", "Solve a TSPLIB / GTSP-LIB instance, print JSON");
  tour->add_option("--solver", options.solver, "Tour solver plugin")->capture_default_str();
  tour->add_option("file", options.file, "Instance file (.tsp, .gtsp)")->required();
  tour->add_option("--seed", options.seed, "Random seed")
      ->capture_default_str()
      ->check(cli::integerIn(0, std::numeric_limits<std::uint64_t>::max()));
  tour->add_option("--budget-s", options.budget_s, "Wall-clock budget")
      ->capture_default_str()
      ->check(cli::positiveFinite());
  return tour;
}

int runTourCommand(const TourOptions& options) {
  const std::string& solver = options.solver;
  const std::string& file = options.file;
  try {
    PluginHost host;
    surfscout::cli::loadDefaultPathsOffStdout(host);
    surfscout::cli::requireCleanLoad(host);
    const TsplibInstance instance = readTsplib(file);
    const auto named = [&](const char* call) {
      return [&solver, call] { return "tour_solver '" + solver + "': " + call; };
    };
    const PluginChoice choice = defaultChoice(host.registry(), TourSolver::kInterfaceName, solver);
    std::unique_ptr<TourSolver> tour_solver;
    callPlugin(named("construction and setup()"), [&] {
      tour_solver = host.registry().create<TourSolver>(choice);
      tour_solver->setup(Rng(options.seed));
    });
    const auto start = std::chrono::steady_clock::now();
    const TourResult result = callPlugin(
        named("solve()"), [&] { return tour_solver->solve(instance.problem, options.budget_s); });
    const double time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (result.status == TourStatus::kInvalid) {
      std::cerr << "surfscout tour: " << solver << " rejects " << file << ": " << result.message
                << "\n";
      return kExitBadInput;
    }
    nlohmann::ordered_json out;  // keys in the documented order
    out["instance"] = instance.name;
    out["solver"] = solver;
    out["status"] = toString(result.status);
    out["cost"] = result.cost;
    out["reported_optimum"] = nullptr;
    out["gap_percent"] = nullptr;
    if (instance.reported_optimum && *instance.reported_optimum > 0) {
      out["reported_optimum"] = *instance.reported_optimum;
      out["gap_percent"] =
          100.0 * (result.cost - *instance.reported_optimum) / *instance.reported_optimum;
    }
    out["time_s"] = time_s;
    nlohmann::ordered_json tour = nlohmann::ordered_json::array();
    for (int node : result.order) tour.push_back(node + 1);
    out["tour"] = std::move(tour);
    out["message"] = result.message;
    std::cout << out.dump() << "\n";
    return 0;
  } catch (...) {
    return reportCommandError("surfscout tour", std::current_exception(), std::cerr);
  }
}

}  // namespace surfscout
