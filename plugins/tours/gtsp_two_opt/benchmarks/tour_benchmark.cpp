// tour_benchmark: solution quality and speed of every tour solver plugin in
// the build's plugin folder, printed as Markdown tables:
//   1. random instances of <= 12 nodes or clusters: gap to Held-Karp;
//   2. random 100-200 node instances: gap to a long iterated local search
//      (gtsp_two_opt with unbounded restarts for a fixed wall-clock budget:
//      2 s, or 10 s with SURFSCOUT_BENCH_FULL=1);
//   3. the GTSP-LIB instances in ../shared/gtsplib: gap to the optimum
//      reported in the literature (skipped when the folder is absent).
// The inspection tours SBE builds with these solvers are measured by the sbe
// plugin's inspection_tour_benchmark.
// Solvers run with their default parameters and a 10 s budget.
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/sdk/tsplib.hpp"

namespace {

using surfscout::Rng;
using surfscout::TourProblem;
using surfscout::TourResult;
using surfscout::TourSolver;
using surfscout::TourStatus;

constexpr double kSolverBudgetS = 10.0;
constexpr std::uint64_t kSeed = 2018;

struct Case {
  std::string label;
  TourProblem problem;
};

/// Uniform points in a 100 x 100 square, Euclidean costs; nodes assigned to
/// `clusters` random clusters (0: a TSP), variant chosen by `variant`.
Case randomCase(Rng& rng, int nodes, int clusters, int variant) {
  auto points = std::make_shared<std::vector<std::pair<double, double>>>();
  for (int i = 0; i < nodes; ++i) points->emplace_back(rng.uniform(0, 100), rng.uniform(0, 100));
  Case c;
  c.problem.num_nodes = nodes;
  c.problem.cost = [points](int i, int j) {
    return std::hypot((*points)[i].first - (*points)[j].first,
                      (*points)[i].second - (*points)[j].second);
  };
  std::vector<int> owner(nodes);
  for (int i = 0; i < nodes; ++i) owner[i] = i;
  if (clusters > 0) {
    c.problem.clusters.resize(clusters);
    for (int i = 0; i < nodes; ++i) {
      const int k = i < clusters ? i : static_cast<int>(rng.index(clusters));
      c.problem.clusters[k].push_back(i);
      owner[i] = k;
    }
  }
  static const char* kVariants[] = {"closed", "open", "open+start", "open+start+end",
                                    "closed+start"};
  const int v = variant % 5;
  c.problem.closed = v == 0 || v == 4;
  if (v >= 2) c.problem.start = 0;
  if (v == 3) {
    int end = nodes - 1;
    while (owner[end] == owner[0]) --end;
    c.problem.end = end;
  }
  c.label = std::string(kVariants[v]);
  return c;
}

struct Run {
  TourResult result;
  double ms = 0;
};

Run run(TourSolver& solver, const TourProblem& problem, double budget_s) {
  const auto start = std::chrono::steady_clock::now();
  Run r;
  r.result = solver.solve(problem, budget_s);
  r.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (r.result.status != TourStatus::kInvalid) {
    if (auto error = surfscout::checkTour(problem, r.result.order)) {
      std::cerr << "tour_benchmark: invalid tour from solver: " << *error << "\n";
      std::exit(1);
    }
  }
  return r;
}

std::unique_ptr<TourSolver> make(const surfscout::Registry& registry, const std::string& name,
                                 long long max_restarts = -1) {
  auto choice = surfscout::defaultChoice(registry, TourSolver::kInterfaceName, name);
  if (max_restarts >= 0) {
    auto params = std::make_shared<surfscout::ParamSet>(*choice.params);
    params->values.at("max_restarts") = max_restarts;
    choice.params = params;
  }
  auto solver = registry.create<TourSolver>(choice);
  solver->setup(Rng(kSeed));
  return solver;
}

double gapPercent(double cost, double reference) {
  return reference > 0 ? 100.0 * (cost - reference) / reference : 0.0;
}

struct Stats {
  int count = 0;
  int timeouts = 0;
  int optimal = 0;  // within 1e-9 of the reference
  double sum_gap = 0;
  double max_gap = -1e300;
  double sum_ms = 0;
  void add(const Run& r, double reference) {
    const double gap = gapPercent(r.result.cost, reference);
    ++count;
    timeouts += r.result.status == TourStatus::kTimeout;
    optimal += std::abs(r.result.cost - reference) <= 1e-9 * std::max(1.0, reference);
    sum_gap += gap;
    max_gap = std::max(max_gap, gap);
    sum_ms += r.ms;
  }
};

void printRow(const std::string& set, const std::string& solver, const Stats& s) {
  std::cout << "| " << set << " | " << solver << " | " << s.count << " | " << s.optimal << " | "
            << std::fixed << std::setprecision(3) << s.sum_gap / s.count << " | " << s.max_gap
            << " | " << std::setprecision(2) << s.sum_ms / s.count << " | " << s.timeouts << " |\n";
}

/// A row for a solver that returned kInvalid for the set's problems.
void printRejected(const std::string& set, const std::string& solver) {
  std::cout << "| " << set << " | " << solver << " | rejects this problem kind |||||\n";
}

std::string machine() {
  utsname u{};
  uname(&u);
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  std::ostringstream out;
  out << cpu << ", " << std::thread::hardware_concurrency() << " hardware threads, " << u.sysname
      << " " << u.release;
  return out.str();
}

/// The title, the machine and the settings, and the head of the main table.
void printHeader(double reference_s) {
  std::cout << "# tour_benchmark\n\nmachine: " << machine() << "\nseed " << kSeed
            << ", solvers with default parameters and a " << kSolverBudgetS
            << " s budget; gap = (cost - reference) / reference.\nreference of the 100-200 node "
               "rows: gtsp_two_opt with unbounded restarts for "
            << reference_s << " s" << (reference_s < 10 ? " (SURFSCOUT_BENCH_FULL=1: 10 s)" : "")
            << ".\n\n";
  std::cout << "| set | solver | instances | = ref | mean gap % | max gap % | ms/solve | "
               "timeouts |\n|---|---|---|---|---|---|---|---|\n";
}

/// Section 1: small random instances against Held-Karp.
void smallInstanceRows(const surfscout::Registry& registry,
                       const std::vector<std::string>& solvers) {
  Rng rng(kSeed);
  std::vector<Case> tsp;
  std::vector<Case> gtsp;
  for (int k = 0; k < 40; ++k) {
    tsp.push_back(randomCase(rng, 6 + static_cast<int>(rng.index(7)), 0, k));
    const int clusters = 5 + static_cast<int>(rng.index(8));
    gtsp.push_back(randomCase(rng, clusters * 3, clusters, k));
  }
  for (const auto& [set, cases] :
       {std::pair{"TSP 6-12 nodes vs Held-Karp", &tsp},
        std::pair{"GTSP 5-12 clusters (3 nodes avg) vs Held-Karp", &gtsp}}) {
    std::vector<double> exact;
    for (const Case& c : *cases) exact.push_back(surfscout::solveExactly(c.problem).cost);
    for (const auto& name : solvers) {
      auto solver = make(registry, name);
      Stats stats;
      bool rejected = false;
      for (std::size_t k = 0; k < cases->size(); ++k) {
        const Run r = run(*solver, (*cases)[k].problem, kSolverBudgetS);
        if (r.result.status == TourStatus::kInvalid) {
          rejected = true;
          break;
        }
        stats.add(r, exact[k]);
      }
      if (rejected) {
        printRejected(set, name);
      } else {
        printRow(set, name, stats);
      }
    }
  }
}

/// Section 2: medium random instances against a long iterated local search of
/// `reference_s` seconds.
void mediumInstanceRows(const surfscout::Registry& registry,
                        const std::vector<std::string>& solvers, double reference_s) {
  Rng rng(kSeed + 1);
  std::vector<Case> cases;
  for (int k = 0; k < 3; ++k) {
    cases.push_back(randomCase(rng, 100 + 50 * k, 0, k));
    cases.push_back(randomCase(rng, 100 + 50 * k, (100 + 50 * k) / 5, k));
  }
  // The 200-cluster GTSP: 600 nodes, 3 per cluster on average.
  const std::size_t large = cases.size();
  cases.push_back(randomCase(rng, 600, 200, 3));
  auto reference = make(registry, "gtsp_two_opt", 10'000'000);
  std::vector<double> reference_cost;
  for (const Case& c : cases) {
    reference_cost.push_back(run(*reference, c.problem, reference_s).result.cost);
  }
  for (const auto& name : solvers) {
    auto solver = make(registry, name);
    Stats tsp_stats;
    Stats gtsp_stats;
    Stats large_stats;
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const Run r = run(*solver, cases[k].problem, kSolverBudgetS);
      if (r.result.status == TourStatus::kInvalid) continue;
      Stats& bucket = k == large                          ? large_stats
                      : cases[k].problem.clusters.empty() ? tsp_stats
                                                          : gtsp_stats;
      bucket.add(r, reference_cost[k]);
    }
    std::ostringstream set;
    set << "TSP 100-200 nodes vs " << reference_s << " s ILS";
    printRow(set.str(), name, tsp_stats);
    set.str("");
    set << "GTSP 100-200 nodes / 20-40 clusters vs " << reference_s << " s ILS";
    if (gtsp_stats.count > 0) {
      printRow(set.str(), name, gtsp_stats);
    } else {
      printRejected(set.str(), name);
    }
    if (large_stats.count > 0) {
      set.str("");
      set << "GTSP 600 nodes / 200 clusters vs " << reference_s << " s ILS";
      printRow(set.str(), name, large_stats);
    }
  }
}

/// Section 3: the GTSP-LIB instances against their reported optima, five
/// seeds each (a note instead when the library is absent).
void gtspLibRows(const surfscout::Registry& registry, const std::vector<std::string>& solvers) {
  const std::filesystem::path library = std::filesystem::path(SURFSCOUT_SHARED_DIR) / "gtsplib";
  const bool has_library = std::filesystem::exists(library);
  for (const char* file : {"39rat195.gtsp", "107si535.gtsp"}) {
    if (!has_library) break;
    const auto instance = surfscout::readTsplib(library / file);
    for (const auto& name : solvers) {
      Stats stats;
      for (std::uint64_t seed = 0; seed < 5; ++seed) {
        auto choice = surfscout::defaultChoice(registry, TourSolver::kInterfaceName, name);
        auto solver = registry.create<TourSolver>(choice);
        solver->setup(Rng(kSeed + seed));
        const Run r = run(*solver, instance.problem, kSolverBudgetS);
        if (r.result.status == TourStatus::kInvalid) break;
        stats.add(r, *instance.reported_optimum);
      }
      const std::string set = instance.name + " (optimum " +
                              std::to_string(static_cast<long long>(*instance.reported_optimum)) +
                              ", 5 seeds)";
      if (stats.count > 0) {
        printRow(set, name, stats);
      } else {
        printRejected(set, name);
      }
    }
  }
  if (!has_library) std::cout << "\nGTSP-LIB skipped: " << library << " is absent.\n";
}

}  // namespace

int main() {
  surfscout::PluginHost host;
  host.loadDirectory(surfscout::PluginHost::defaultPluginDir());
  const auto& registry = host.registry();
  const auto solvers = registry.names(TourSolver::kInterfaceName);
  if (solvers.empty()) {
    std::cerr << "tour_benchmark: no tour solver in " << surfscout::PluginHost::defaultPluginDir()
              << "\n";
    return 1;
  }
  const char* full = std::getenv("SURFSCOUT_BENCH_FULL");
  const double reference_s = full && std::string(full) == "1" ? 10.0 : 2.0;

  printHeader(reference_s);
  smallInstanceRows(registry, solvers);
  mediumInstanceRows(registry, solvers, reference_s);
  gtspLibRows(registry, solvers);
  return 0;
}
