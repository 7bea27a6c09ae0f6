// Cost of the `fcl` collision checker through the plugin interface, on a
// GridMap (0.3 m cells, 30 x 30 x 12 m) holding pillars and patches of unknown
// space, with the bundled Firefly's shape (cylinder r 0.35 m, 0.2 m, margin 0.1 m).
// The time column is microseconds per isFree and per 1 m isSegmentFree;
// free_fraction is the share of queries that came out free (blocked ones stop
// early).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sim/robot.hpp"
#include "surfscout/testing/grid_map_double.hpp"

namespace surfscout {
namespace {

const Aabb kBox{Vec3(0, 0, 0), Vec3(30, 30, 12)};

struct World {
  PluginHost host;
  conformance::GridMap map{0.3};
  RobotModel robot;
  std::unique_ptr<CollisionChecker> checker;
  std::vector<Pose4> poses;
  std::vector<std::pair<Pose4, Pose4>> segments;

  World() {
    if (!host.loadLibrary(SURFSCOUT_FCL_COLLISION_PLUGIN)) {
      throw std::runtime_error("cannot load " + std::string(SURFSCOUT_FCL_COLLISION_PLUGIN) + ": " +
                               host.errors().front().reason);
    }
    map.setup(kBox);
    map.fill(kBox, CellState::kFree);
    Rng rng(3);
    for (int i = 0; i < 40; ++i) {  // pillars 0.6 .. 2.4 m wide, 2 .. 12 m tall
      const Vec3 base(rng.uniform(0, 30), rng.uniform(0, 30), 0);
      const Vec3 size(rng.uniform(0.6, 2.4), rng.uniform(0.6, 2.4), rng.uniform(2, 12));
      map.fill(Aabb{base, base + size}, CellState::kOccupied);
    }
    for (int i = 0; i < 40; ++i) {  // unknown patches up to 3 m
      const Vec3 base(rng.uniform(0, 30), rng.uniform(0, 30), rng.uniform(0, 12));
      map.fill(Aabb{base, base + Vec3::Constant(rng.uniform(0.3, 3))}, CellState::kUnknown);
    }
    robot = loadRobotUrdf(PluginHost::dataDir() / "robots" / "firefly" / "firefly.urdf");
    checker = host.registry().create<CollisionChecker>(
        defaultChoice(host.registry(), CollisionChecker::kInterfaceName, "fcl"));
    checker->setup(robot, map);
    for (int i = 0; i < 4096; ++i) {
      const Pose4 a{Vec3(rng.uniform(1, 29), rng.uniform(1, 29), rng.uniform(1, 11)),
                    rng.uniform(-std::numbers::pi, std::numbers::pi)};
      const double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
      const double climb = rng.uniform(-0.5, 0.5);
      const Vec3 direction(std::cos(heading) * std::cos(climb), std::sin(heading) * std::cos(climb),
                           std::sin(climb));
      const Pose4 b{a.p_W + direction, a.yaw_rad + rng.uniform(-0.5, 0.5)};
      poses.push_back(a);
      segments.emplace_back(a, b);
    }
  }
};

World& world() {
  static World instance;
  return instance;
}

void BM_IsFree(benchmark::State& state) {
  World& w = world();
  const auto unknown = static_cast<UnknownPolicy>(state.range(0));
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const bool answer = w.checker->isFree(w.poses[i++ % w.poses.size()], unknown);
    free += answer;
    benchmark::DoNotOptimize(answer);
  }
  state.counters["free_fraction"] = static_cast<double>(free) / state.iterations();
  state.SetLabel(unknown == UnknownPolicy::kBlocked ? "unknown blocked" : "unknown free");
}

void BM_IsSegmentFree1m(benchmark::State& state) {
  World& w = world();
  const auto unknown = static_cast<UnknownPolicy>(state.range(0));
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const auto& [a, b] = w.segments[i++ % w.segments.size()];
    const bool answer = w.checker->isSegmentFree(a, b, unknown);
    free += answer;
    benchmark::DoNotOptimize(answer);
  }
  state.counters["free_fraction"] = static_cast<double>(free) / state.iterations();
  state.SetLabel(unknown == UnknownPolicy::kBlocked ? "unknown blocked" : "unknown free");
}

BENCHMARK(BM_IsFree)
    ->Arg(static_cast<int>(UnknownPolicy::kBlocked))
    ->Arg(static_cast<int>(UnknownPolicy::kFree))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsSegmentFree1m)
    ->Arg(static_cast<int>(UnknownPolicy::kBlocked))
    ->Arg(static_cast<int>(UnknownPolicy::kFree))
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surfscout

BENCHMARK_MAIN();
