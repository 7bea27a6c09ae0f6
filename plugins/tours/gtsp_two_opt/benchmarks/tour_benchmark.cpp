// tour_benchmark: solution quality and speed of every tour solver plugin in
// the build's plugin folder, printed as Markdown tables:
//   1. random instances of <= 12 nodes or clusters: gap to Held-Karp;
//   2. random 100-200 node instances: gap to a long iterated local search
//      (gtsp_two_opt with unbounded restarts for a fixed wall-clock budget:
//      2 s, or 10 s with SURFSCOUT_BENCH_FULL=1);
//   3. the GTSP-LIB instances in ../shared/gtsplib: gap to the optimum
//      reported in the literature (skipped when the folder is absent);
//   4. inspection instances (planSurfaceTour on a mapped building with the
//      fcl checker and the Firefly): gtsp_two_opt's tour against the one
//      nlopt_refined refines within the views' cover regions.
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

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "lazy_tour.hpp"
#include "path_cost.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/sdk/tsplib.hpp"
#include "surfscout/sim/robot.hpp"
#include "surfscout/testing/grid_map_double.hpp"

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

/// A building in a mapped 20 x 20 x 10 m box and the sample sets of clusters
/// on its walls and roof, as planSurfaceTour gets them from the planners.
struct InspectionCase {
  std::unique_ptr<surfscout::conformance::GridMap> map;
  std::unique_ptr<surfscout::CollisionChecker> checker;  // borrows *map
  surfscout::Pose4 q_curr;
  surfscout::Pose4 q_goal;
  surfscout::CoverConstraints constraints;
  std::vector<std::vector<surfscout::Pose4>> sets;
};

/// The Firefly's depth camera (the depth_camera defaults, Table I's mount).
surfscout::SensorModel fireflyCamera() {
  surfscout::SensorModel sensor;
  sensor.fov_horizontal_rad = 90 * std::numbers::pi / 180;
  sensor.fov_vertical_rad = 60 * std::numbers::pi / 180;
  sensor.min_range_m = 0.3;
  sensor.max_range_m = 8.0;
  Eigen::Matrix3d R_B_C;
  R_B_C.col(0) = -surfscout::Vec3::UnitY();  // image right
  R_B_C.col(1) = -surfscout::Vec3::UnitZ();  // image down
  R_B_C.col(2) = surfscout::Vec3::UnitX();   // optical axis
  sensor.T_B_C.linear() = R_B_C;
  sensor.T_B_C.translation() = surfscout::Vec3(0.15, 0, -0.05);
  return sensor;
}

/// A random building (4-8 m wide, 4-8 m deep, 4-8 m tall) in the box, 10-20
/// clusters uniformly on its four walls and roof (normals outwards), q_curr and
/// q_goal in opposite corners, and an fcl checker for the robot on that map.
InspectionCase inspectionCase(Rng& rng, const surfscout::Registry& registry,
                              const surfscout::RobotModel& robot) {
  using surfscout::Aabb;
  using surfscout::Vec3;
  const Aabb box{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  InspectionCase c;
  c.map = std::make_unique<surfscout::conformance::GridMap>(0.3);
  c.map->setup(box);
  c.map->fill(box, surfscout::CellState::kFree);
  const double width = rng.uniform(4, 8);
  const double depth = rng.uniform(4, 8);
  const double height = rng.uniform(4, 8);
  const Vec3 lo(10 - width / 2, 10 - depth / 2, 0);
  const Vec3 hi(10 + width / 2, 10 + depth / 2, height);
  c.map->fill(Aabb{lo, hi}, surfscout::CellState::kOccupied);
  c.checker = registry.create<surfscout::CollisionChecker>(
      surfscout::defaultChoice(registry, surfscout::CollisionChecker::kInterfaceName, "fcl"));
  c.checker->setup(robot, *c.map);

  c.constraints.sensor = fireflyCamera();
  c.constraints.r_search_W = Aabb{Vec3::Constant(0.5), box.max - Vec3::Constant(0.5)};
  const int clusters = 10 + static_cast<int>(rng.index(11));
  for (int k = 0; k < clusters; ++k) {
    const int face = static_cast<int>(rng.index(5));  // -x, +x, -y, +y, roof
    const double u = rng.uniform(0, 1);
    const double v = rng.uniform(0, 1);
    surfscout::SurfaceCluster cluster;
    if (face < 2) {
      cluster.p_W = Vec3(face == 0 ? lo.x() : hi.x(), lo.y() + u * depth, v * height);
      cluster.normal_W = Vec3(face == 0 ? -1 : 1, 0, 0);
    } else if (face < 4) {
      cluster.p_W = Vec3(lo.x() + u * width, face == 2 ? lo.y() : hi.y(), v * height);
      cluster.normal_W = Vec3(0, face == 2 ? -1 : 1, 0);
    } else {
      cluster.p_W = Vec3(lo.x() + u * width, lo.y() + v * depth, height);
      cluster.normal_W = Vec3::UnitZ();
    }
    c.constraints.clusters.push_back(cluster);
  }
  c.q_curr = surfscout::Pose4{Vec3(1.5, 1.5, 2), 0.0};
  c.q_goal = surfscout::Pose4{Vec3(18.5, 18.5, 2), 0.0};
  for (const auto& cluster : c.constraints.clusters) {
    c.sets.push_back(surfscout::sampleCoverRegion(cluster, c.constraints.options, *c.map,
                                                  *c.checker, c.constraints.sensor, c.q_curr,
                                                  c.q_goal, c.constraints.r_search_W, rng));
  }
  return c;
}

/// Section 4: each instance planned with gtsp_two_opt (plain) and with
/// nlopt_refined (cover constraints attached); lengths of the flyable tours.
void inspectionTable(const surfscout::Registry& registry) {
  if (!registry.find(TourSolver::kInterfaceName, "nlopt_refined") ||
      !registry.find(surfscout::CollisionChecker::kInterfaceName, "fcl")) {
    std::cout << "\nInspection instances skipped: they need the nlopt_refined and fcl plugins.\n";
    return;
  }
  const auto robot = surfscout::loadRobotUrdf(surfscout::PluginHost::dataDir() / "robots" /
                                              "firefly" / "firefly.urdf");
  constexpr int kInstances = 8;
  std::cout << "\n## Inspection tours (planSurfaceTour)\n\n"
            << kInstances
            << " random buildings in a 20 x 20 x 10 m box mapped at 0.3 m, 10-20 clusters on "
               "walls and roof, 10 dual samples each, q_curr and q_goal in opposite corners; "
               "fcl checker with the Firefly; lengths of the flyable tours; ms per "
               "planSurfaceTour call (lazy A* costs included).\n\n"
            << "| instance | clusters | views | gtsp_two_opt m | nlopt_refined m | shorter % | "
               "gtsp_two_opt ms | nlopt_refined ms |\n|---|---|---|---|---|---|---|---|\n";
  Rng rng(kSeed + 4);
  double sum_gain = 0;
  double min_gain = 1e300;
  double max_gain = -1e300;
  double sum_ms[2] = {0, 0};
  for (int k = 0; k < kInstances; ++k) {
    const InspectionCase c = inspectionCase(rng, registry, robot);
    surfscout::InspectionTour tours[2];
    double ms[2];
    for (int s = 0; s < 2; ++s) {
      auto solver = make(registry, s == 0 ? "gtsp_two_opt" : "nlopt_refined");
      surfscout::PathCost path_cost(*c.map, *c.checker);
      const auto start = std::chrono::steady_clock::now();
      tours[s] = s == 0 ? surfscout::planSurfaceTour(c.q_curr, c.q_goal, c.sets, *solver, path_cost,
                                                     kSolverBudgetS)
                        : surfscout::planSurfaceTour(c.q_curr, c.q_goal, c.sets, c.constraints,
                                                     *solver, path_cost, kSolverBudgetS);
      ms[s] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
      if (tours[s].status == TourStatus::kInvalid) {
        std::cerr << "tour_benchmark: inspection instance " << k << ": " << tours[s].message
                  << "\n";
        std::exit(1);
      }
      sum_ms[s] += ms[s];
    }
    const double gain = 100.0 * (tours[0].cost_m - tours[1].cost_m) / tours[0].cost_m;
    sum_gain += gain;
    min_gain = std::min(min_gain, gain);
    max_gain = std::max(max_gain, gain);
    std::cout << "| " << k << " | " << c.constraints.clusters.size() << " | "
              << tours[0].views.size() << " | " << std::fixed << std::setprecision(2)
              << tours[0].cost_m << " | " << tours[1].cost_m << " | " << std::setprecision(1)
              << gain << " | " << std::setprecision(0) << ms[0] << " | " << ms[1] << " |\n";
  }
  std::cout << "| mean | | | | | " << std::setprecision(1) << sum_gain / kInstances << " (min "
            << min_gain << ", max " << max_gain << ") | " << std::setprecision(0)
            << sum_ms[0] / kInstances << " | " << sum_ms[1] / kInstances << " |\n";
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
  inspectionTable(registry);
  return 0;
}
