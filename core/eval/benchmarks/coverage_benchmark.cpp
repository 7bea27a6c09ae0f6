// coverage_benchmark: the cost of evaluateCoverage, single-threaded, median
// of three calls each.
//  1. 1 M reconstructed points against 1 M ground-truth points (a 10 x 10 m
//     plate, both sampled at 0.01 m, the reconstruction's lattice offset by
//     half a spacing): the target is one second.
//  2. The powerplant scene of configs/powerplant_rh_nbv.yaml (when
//     ../shared/scenes is there): its whole ground truth at
//     run.ground_truth_spacing_m's default, which a run's final figures use,
//     against the subset (subsampleSurface, run.coverage_curve_max_points'
//     default) its coverage curve uses, on one reconstruction (the truth
//     sampled at 0.03 m where x < 0): the ratio of their times and the
//     difference of their estimates.
//
// Usage: coverage_benchmark [CONFIG]   (default: configs/powerplant_rh_nbv.yaml)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "surfscout/eval/evaluation.hpp"
#include "surfscout/eval/surface_samples.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/experiment_schema.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

constexpr double kTruthSpacing_m = 0.01;
constexpr double kReconstructionSpacing_m = 0.03;
constexpr double kThreshold_m = 0.05;
constexpr std::size_t kCurvePoints = 2'000'000;

/// Median wall time of three calls, seconds.
double medianSeconds(const std::function<void()>& call) {
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    const auto start = std::chrono::steady_clock::now();
    call();
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[1];
}

std::vector<SurfacePoint> asPoints(const SurfaceGroundTruth& samples,
                                   const std::function<bool(const Vec3&)>& keep) {
  std::vector<SurfacePoint> points;
  for (const Eigen::Vector3f& p : samples.points_W) {
    if (keep(p.cast<double>())) points.push_back({p.cast<double>(), Vec3::UnitZ(), 1.0});
  }
  return points;
}

void millionAgainstMillion() {
  const auto plate = [](double offset_m) {
    TriangleMesh mesh;
    for (const Vec3& v : {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0), Vec3(0, 10, 0)})
      mesh.vertices.push_back((v + Vec3(offset_m, offset_m, 0)).cast<float>());
    mesh.triangles = {{0, 1, 2}, {2, 3, 0}};
    return mesh;
  };
  const Aabb box{Vec3(-1, -1, -1), Vec3(11, 11, 1)};
  const SurfaceGroundTruth truth = sampleSurface(plate(0), box, kTruthSpacing_m);
  const std::vector<SurfacePoint> reconstruction =
      asPoints(sampleSurface(plate(kTruthSpacing_m / 2), box, kTruthSpacing_m),
               [](const Vec3&) { return true; });
  CoverageResult result;
  const double seconds =
      medianSeconds([&] { result = evaluateCoverage(truth, reconstruction, kThreshold_m); });
  std::printf(
      "1M x 1M: %zu reconstructed against %zu ground-truth points: %.3f s (target <= 1 s), "
      "coverage %.4f\n",
      reconstruction.size(), truth.points_W.size(), seconds, result.surface_coverage);
}

int powerplant(const std::filesystem::path& config_file) {
  PluginHost host;
  host.loadDirectory(SURFSCOUT_PLUGIN_DIR);
  const LoadedConfig config = loadConfig(config_file, {}, experimentSchema(), host);
  const Scene scene = buildScene(config.root.getSection("scene"));
  const SurfaceGroundTruth truth = sampleSurface(scene.mesh_W, scene.box_W, kTruthSpacing_m);
  const SurfaceGroundTruth subset = subsampleSurface(truth, kCurvePoints);
  const std::vector<SurfacePoint> reconstruction =
      asPoints(sampleSurface(scene.mesh_W, scene.box_W, kReconstructionSpacing_m),
               [](const Vec3& p_W) { return p_W.x() < 0; });
  CoverageResult full, estimate;
  const double full_s =
      medianSeconds([&] { full = evaluateCoverage(truth, reconstruction, kThreshold_m); });
  const double subset_s =
      medianSeconds([&] { estimate = evaluateCoverage(subset, reconstruction, kThreshold_m); });
  std::printf("%s: %zu reconstructed points; ground truth %zu points (all) and %zu (curve)\n",
              scene.name.c_str(), reconstruction.size(), truth.points_W.size(),
              subset.points_W.size());
  std::printf(
      "curve sample / final evaluation: time %.3f (%.3f vs %.3f s); coverage %.5f vs %.5f "
      "(difference %+.5f)\n",
      subset_s / full_s, subset_s, full_s, estimate.surface_coverage, full.surface_coverage,
      estimate.surface_coverage - full.surface_coverage);
  return 0;
}

}  // namespace
}  // namespace surfscout

int main(int argc, char** argv) {
  surfscout::millionAgainstMillion();
  const std::filesystem::path config =
      argc > 1 ? std::filesystem::path(argv[1])
               : std::filesystem::path(SURFSCOUT_SOURCE_DIR) / "configs/powerplant_rh_nbv.yaml";
  if (!std::filesystem::exists(std::filesystem::path(SURFSCOUT_SHARED_DIR) / "scenes")) {
    std::printf("powerplant: skipped (no %s/scenes)\n", SURFSCOUT_SHARED_DIR);
    return 0;
  }
  try {
    return surfscout::powerplant(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coverage_benchmark: %s\n", e.what());
    return 2;
  }
}
