// analyzer_comparison_benchmark: surface_frontier against poisson on what a
// run reconstructed. From a run folder it reads surface.ply (the TSDF's points
// at the end of the run) and trajectory.csv, takes POSES poses evenly spaced in
// time, and analyses the 16 m cube around each (SBE's local_region_m, clipped
// to the points' bounds) with both analyzers at their defaults, one thread.
// Prints per pose and as medians: the CPU time of each call, their ratio, the
// sizes of P_surf, and how far the two P_surf agree: the share of each one's
// points within theta_clustdist (1 m) of a point of the other.
//
// The surface is the run's last, not the one the robot had at each pose: the
// poses only choose realistic regions (near the structure, partly seen).
//
// Usage: analyzer_comparison_benchmark RUN_DIR [POSES]   (default 10 poses)

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/ply.hpp"

namespace surfscout {
namespace {

constexpr double kModelVoxel_m = 0.03125;
constexpr double kRegion_m = 16.0;
constexpr double kClusterDistance_m = 1.0;

std::vector<Vec3> readPositions(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::string line;
  std::getline(in, line);  // header
  std::vector<Vec3> positions;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string t, x, y, z;
    if (!std::getline(row, t, ',') || !std::getline(row, x, ',') || !std::getline(row, y, ',') ||
        !std::getline(row, z, ','))
      throw std::runtime_error(file.string() + ": a row without t_s,x_m,y_m,z_m: " + line);
    positions.emplace_back(std::stod(x), std::stod(y), std::stod(z));
  }
  return positions;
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

int compare(const std::filesystem::path& run, int poses) {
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
  const std::vector<SurfacePoint> surface = readSurfacePly(run / "surface.ply");
  const std::vector<Vec3> trajectory = readPositions(run / "trajectory.csv");
  Aabb bounds{Vec3::Constant(1e18), Vec3::Constant(-1e18)};
  for (const SurfacePoint& p : surface) {
    bounds.min = bounds.min.cwiseMin(p.p_W);
    bounds.max = bounds.max.cwiseMax(p.p_W);
  }
  std::printf("%s: %zu surface points, %zu poses; %d regions of %.0f m\n", run.c_str(),
              surface.size(), trajectory.size(), poses, kRegion_m);
  std::vector<double> poisson_s, frontier_s, ratios, frontier_near, poisson_near;
  for (int k = 0; k < poses; ++k) {
    const Vec3& q = trajectory[(trajectory.size() - 1) * (k + 1) / (poses + 1)];
    const Aabb region_W =
        Aabb{q - Vec3::Constant(kRegion_m / 2), q + Vec3::Constant(kRegion_m / 2)}.intersection(
            bounds.grown(1.0));
    std::vector<SurfacePoint> input;
    for (const SurfacePoint& p : surface)
      if (region_W.contains(p.p_W)) input.push_back(p);
    double start = cpuSeconds();
    const SurfaceAnalysis a = poisson->analyze(input, region_W, kModelVoxel_m);
    poisson_s.push_back(cpuSeconds() - start);
    start = cpuSeconds();
    const SurfaceAnalysis b = frontier->analyze(input, region_W, kModelVoxel_m);
    frontier_s.push_back(cpuSeconds() - start);
    ratios.push_back(poisson_s.back() / std::max(frontier_s.back(), 1e-6));
    frontier_near.push_back(shareNear(b.low_confidence, a.low_confidence));
    poisson_near.push_back(shareNear(a.low_confidence, b.low_confidence));
    std::printf(
        "pose %d at (%.1f, %.1f, %.1f): %zu points; CPU poisson %.3f s, surface_frontier %.3f s "
        "(%.1fx); P_surf %zu vs %zu; near the other's: %.2f of poisson's, %.2f of "
        "surface_frontier's\n",
        k, q.x(), q.y(), q.z(), input.size(), poisson_s.back(), frontier_s.back(), ratios.back(),
        a.low_confidence.size(), b.low_confidence.size(), poisson_near.back(),
        frontier_near.back());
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
    std::fprintf(stderr, "usage: analyzer_comparison_benchmark RUN_DIR [POSES]\n");
    return 2;
  }
  try {
    return surfscout::compare(argv[1], argc > 2 ? std::stoi(argv[2]) : 10);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "analyzer_comparison_benchmark: %s\n", e.what());
    return 2;
  }
}
