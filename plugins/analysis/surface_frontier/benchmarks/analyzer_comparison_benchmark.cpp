// analyzer_comparison_benchmark: surface_frontier against poisson on the
// surfaces a run had as it went. From a run folder it replays the run: the
// scene, sensor, surface model and robot of its config.resolved.yaml, one
// frame rendered and integrated per row of trajectory.csv (the poses the run
// captured from, rounded to 1 mm and 1e-4 rad; where a segment was aborted
// the run captured twice, so weights may differ by one in places, and with
// depth noise every later frame's noise differs). At SNAPSHOTS rows evenly spaced in
// time it extracts the 16 m cube around the robot (SBE's local_region_m,
// clipped to the box) and analyses it with both analyzers at their defaults,
// one thread. Prints per snapshot and as medians: the CPU time of each call,
// their ratio, the sizes of P_surf, and how far the two P_surf agree: the
// share of each one's points within theta_clustdist (1 m) of a point of the
// other.
//
// Usage: analyzer_comparison_benchmark RUN_DIR [SNAPSHOTS]   (default 10)

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/sensor.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sim/experiment_schema.hpp"
#include "surfscout/sim/robot.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

constexpr double kRegion_m = 16.0;
constexpr double kClusterDistance_m = 1.0;

std::vector<Pose4> readPoses(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::string line;
  std::getline(in, line);  // header
  std::vector<Pose4> poses;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string t, x, y, z, yaw;
    if (!std::getline(row, t, ',') || !std::getline(row, x, ',') || !std::getline(row, y, ',') ||
        !std::getline(row, z, ',') || !std::getline(row, yaw, ','))
      throw std::runtime_error(file.string() + ": a row without t_s,x_m,y_m,z_m,yaw_rad: " + line);
    Pose4 q;
    q.p_W = Vec3(std::stod(x), std::stod(y), std::stod(z));
    q.yaw_rad = std::stod(yaw);
    poses.push_back(q);
  }
  return poses;
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// Share of `from` within kClusterDistance_m of a point of `to` (1 when `from` is empty).
double shareNear(const std::vector<SurfacePoint>& from, const std::vector<SurfacePoint>& to) {
  if (from.empty()) return 1.0;
  std::size_t near = 0;
  for (const SurfacePoint& p : from) {
    near += std::any_of(to.begin(), to.end(), [&](const SurfacePoint& q) {
      return (q.p_W - p.p_W).squaredNorm() <= kClusterDistance_m * kClusterDistance_m;
    });
  }
  return static_cast<double>(near) / static_cast<double>(from.size());
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

/// The run's scene, robot, sensor and surface model, set up as the run set
/// them up (the sensor's stream derived from the run's seed).
struct Replay {
  Scene scene;
  RobotModel robot;
  std::unique_ptr<Sensor> sensor;
  std::unique_ptr<SurfaceModel> surface;
};

Replay replayOf(const LoadedConfig& config, const Registry& registry) {
  Replay replay;
  replay.scene = buildScene(config.root.getSection("scene"));
  replay.robot = loadRobot(config.root.getSection("robot"));
  replay.sensor = registry.create<Sensor>(config.root.getPlugin("sensor"));
  replay.sensor->setup(
      replay.scene.mesh_W,
      Rng(static_cast<std::uint64_t>(config.root.getInt("seed"))).derive("sensor"));
  replay.surface = registry.create<SurfaceModel>(config.root.getPlugin("surface"));
  replay.surface->setup(replay.scene.box_W);
  return replay;
}

/// What the two analyzers make of one snapshot.
struct Comparison {
  double poisson_s = 0;
  double frontier_s = 0;
  double poisson_near = 0;         // share of poisson's P_surf near surface_frontier's
  double frontier_near = 0;        // and the other way
  std::size_t poisson_points = 0;  // |P_surf|
  std::size_t frontier_points = 0;
};

Comparison compareAt(const std::vector<SurfacePoint>& input, const Aabb& region_W,
                     double model_voxel_m, SurfaceAnalyzer& poisson, SurfaceAnalyzer& frontier) {
  Comparison c;
  double start = cpuSeconds();
  const SurfaceAnalysis a = poisson.analyze(input, region_W, model_voxel_m);
  c.poisson_s = cpuSeconds() - start;
  start = cpuSeconds();
  const SurfaceAnalysis b = frontier.analyze(input, region_W, model_voxel_m);
  c.frontier_s = cpuSeconds() - start;
  c.poisson_near = shareNear(a.low_confidence, b.low_confidence);
  c.frontier_near = shareNear(b.low_confidence, a.low_confidence);
  c.poisson_points = a.low_confidence.size();
  c.frontier_points = b.low_confidence.size();
  return c;
}

int compare(const std::filesystem::path& run, int snapshots) {
  PluginHost host;
  host.loadDirectory(SURFSCOUT_PLUGIN_DIR);
  const auto make = [&](const char* name) {
    auto analyzer = host.registry().create<SurfaceAnalyzer>(
        defaultChoice(host.registry(), SurfaceAnalyzer::kInterfaceName, name));
    analyzer->setup();
    return analyzer;
  };
  auto poisson = make("poisson");
  auto frontier = make("surface_frontier");
  const LoadedConfig config =
      loadConfig(run / "config.resolved.yaml", {}, experimentSchema(), host);
  Replay replay = replayOf(config, host.registry());
  const std::vector<Pose4> trajectory = readPoses(run / "trajectory.csv");
  if (trajectory.empty())
    throw std::runtime_error((run / "trajectory.csv").string() + ": no poses");
  std::printf("%s: %zu frames replayed, %d snapshots, regions of %.0f m\n", run.c_str(),
              trajectory.size(), snapshots, kRegion_m);
  std::vector<double> poisson_s, frontier_s, ratios, frontier_near, poisson_near;
  std::size_t next = 0;
  for (int k = 0; k < snapshots; ++k) {
    const std::size_t at = (trajectory.size() - 1) * (k + 1) / (snapshots + 1);
    for (; next <= at; ++next) {
      const Transform T_W_C = trajectory[next].transform() * replay.robot.T_B_C;
      replay.surface->integrate(replay.sensor->capture(T_W_C, static_cast<double>(next)));
    }
    const Vec3& q = trajectory[at].p_W;
    const Aabb region_W =
        Aabb{q - Vec3::Constant(kRegion_m / 2), q + Vec3::Constant(kRegion_m / 2)}.intersection(
            replay.scene.box_W);
    const std::vector<SurfacePoint> input = replay.surface->extract(region_W);
    const Comparison c =
        compareAt(input, region_W, replay.surface->resolution(), *poisson, *frontier);
    poisson_s.push_back(c.poisson_s);
    frontier_s.push_back(c.frontier_s);
    ratios.push_back(c.poisson_s / std::max(c.frontier_s, 1e-6));
    poisson_near.push_back(c.poisson_near);
    frontier_near.push_back(c.frontier_near);
    std::printf(
        "snapshot %d, frame %zu at (%.1f, %.1f, %.1f): %zu points; CPU poisson %.3f s, "
        "surface_frontier %.3f s (%.1fx); P_surf %zu vs %zu; near the other's: %.2f of poisson's, "
        "%.2f of surface_frontier's\n",
        k, at, q.x(), q.y(), q.z(), input.size(), c.poisson_s, c.frontier_s, ratios.back(),
        c.poisson_points, c.frontier_points, c.poisson_near, c.frontier_near);
  }
  std::printf(
      "median CPU per call: poisson %.3f s, surface_frontier %.3f s, poisson / surface_frontier "
      "%.1f (median of the per-call ratios %.1f); P_surf near the other's: %.2f of poisson's, "
      "%.2f of surface_frontier's\n",
      median(poisson_s), median(frontier_s), median(poisson_s) / std::max(median(frontier_s), 1e-6),
      median(ratios), median(poisson_near), median(frontier_near));
  return 0;
}

}  // namespace
}  // namespace surfscout

int main(int argc, char** argv) {
  // libgomp (Open3D, in the poisson plugin) reads these when it is loaded:
  // idle workers must not spin, and Poisson runs on one thread.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  if (argc < 2) {
    std::fprintf(stderr, "usage: analyzer_comparison_benchmark RUN_DIR [SNAPSHOTS]\n");
    return 2;
  }
  try {
    return surfscout::compare(argv[1], argc > 2 ? std::stoi(argv[2]) : 10);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "analyzer_comparison_benchmark: %s\n", e.what());
    return 2;
  }
}
