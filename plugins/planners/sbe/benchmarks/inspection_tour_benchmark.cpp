// inspection_tour_benchmark: the inspection tours SBE plans (planSurfaceTour
// on a mapped building with the fcl checker and the Firefly), printed as a
// Markdown table: gtsp_two_opt's tour against the one nlopt_refined refines
// within the views' cover regions, and the time per planSurfaceTour call.
// The solvers and the checker are loaded from the build's plugin folder with
// their default parameters and a 10 s budget. Not a test: run by hand.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "lazy_tour.hpp"
#include "path_cost.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sim/robot.hpp"
#include "surfscout/testing/grid_map_double.hpp"
#include "surfscout/testing/sensor_model_double.hpp"

namespace {

using surfscout::Rng;
using surfscout::TourSolver;
using surfscout::TourStatus;

constexpr double kSolverBudgetS = 10.0;
constexpr std::uint64_t kSeed = 2018;

std::unique_ptr<TourSolver> make(const surfscout::Registry& registry, const std::string& name) {
  auto solver = registry.create<TourSolver>(
      surfscout::defaultChoice(registry, TourSolver::kInterfaceName, name));
  solver->setup(Rng(kSeed));
  return solver;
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

  // The Firefly's depth camera (the depth_camera defaults, Table I's mount).
  c.constraints.sensor = surfscout::conformance::forwardDepthCamera(Vec3(0.15, 0, -0.05));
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

/// Each instance planned with gtsp_two_opt (plain) and with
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
  inspectionTable(host.registry());
  return 0;
}
