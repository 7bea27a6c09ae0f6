// analysis_benchmark: latency of one analyze() call of the poisson surface
// analyzer on the local volume SBE analyses (16 x 16 x 16 m, SPEC IV.C) of the
// powerplant scene at scale 0.5 (Scenario 2). The input stands in for a TSDF's
// zero crossings: the scene's triangles sampled at the TSDF resolution
// (0.03125 m, area-weighted, uniform in each triangle), normals turned towards
// reachable free space (the mesh's own orientation is not consistent),
// confidence uniform in [0, 1], all from a fixed seed. The cube
// is the one, among centres on a 4 m grid at z = 8 m, holding the most
// surface. Prints the input, downsampled, tentative and P_surf sizes.
//
// Usage: analysis_benchmark [--mesh=PATH] [google benchmark flags]
// (default mesh: ../shared/scenes/powerplant/powerplant.dae beside the source tree).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sim/scene.hpp"

namespace {

using surfscout::Aabb;
using surfscout::SurfaceAnalysis;
using surfscout::SurfaceAnalyzer;
using surfscout::SurfacePoint;
using surfscout::Vec3;

constexpr double kModelVoxel_m = 0.03125;
constexpr double kCubeSize_m = 16.0;

surfscout::Scene powerplant(const std::filesystem::path& mesh) {
  surfscout::ParamSet params;
  params.owner = "scene";
  const surfscout::ParamSpecs specs = surfscout::sceneParamSpecs();
  for (const auto& spec : specs.specs()) {
    if (spec.default_value) params.values[spec.name] = *spec.default_value;
  }
  // The box and start of configs/powerplant_*.yaml.
  params.values["mesh"] = mesh.string();
  params.values["scale"] = 0.5;
  params.values["box_min_m"] = std::vector<double>{-26.5, -14.4, 0};
  params.values["box_max_m"] = std::vector<double>{23.5, 17.6, 12};
  params.values["start"] = std::vector<double>{-24.5, -12.4, 2.0, 0.0};
  return surfscout::buildScene(params);
}

Aabb cubeAround(const Vec3& centre_W) {
  return Aabb{centre_W - Vec3::Constant(kCubeSize_m / 2),
              centre_W + Vec3::Constant(kCubeSize_m / 2)};
}

/// The 16 m cube (centres on a 4 m grid over the box at z = 8 m) whose
/// triangles, counted by centroid, have the largest area.
Aabb busiestCube(const surfscout::Scene& scene) {
  Aabb best;
  double best_area = -1;
  for (double x = scene.box_W.min.x(); x <= scene.box_W.max.x(); x += 4) {
    for (double y = scene.box_W.min.y(); y <= scene.box_W.max.y(); y += 4) {
      const Aabb cube = cubeAround(Vec3(x, y, 8));
      double area = 0;
      for (const Eigen::Vector3i& t : scene.mesh_W.triangles) {
        const Vec3 a = scene.mesh_W.vertices[t[0]].cast<double>();
        const Vec3 b = scene.mesh_W.vertices[t[1]].cast<double>();
        const Vec3 c = scene.mesh_W.vertices[t[2]].cast<double>();
        if (cube.contains((a + b + c) / 3)) area += 0.5 * (b - a).cross(c - a).norm();
      }
      if (area > best_area) {
        best_area = area;
        best = cube;
      }
    }
  }
  return best;
}

/// What a TSDF holds of the mesh inside cube_W: area-weighted samples, each
/// normal turned towards the free space reachable from the cube's top corner
/// (the side a camera could have seen it from); surfaces with no reachable
/// free space on either side (inside the structure) are never observed.
std::vector<SurfacePoint> samplePoints(const surfscout::Scene& scene, const Aabb& cube_W) {
  constexpr double kFreeResolution_m = 0.1;
  constexpr double kProbe_m = 0.15;  // beyond the voxels the surface itself marks
  const Aabb grid_W{cube_W.min - Vec3::Constant(1), cube_W.max + Vec3::Constant(1)};
  const surfscout::FreeSpaceGroundTruth free = surfscout::computeFreeSpace(
      scene.mesh_W, grid_W, grid_W.max - Vec3::Constant(kFreeResolution_m), kFreeResolution_m);
  surfscout::Rng rng(7);
  std::vector<SurfacePoint> points;
  for (const Eigen::Vector3i& t : scene.mesh_W.triangles) {
    const Vec3 a = scene.mesh_W.vertices[t[0]].cast<double>();
    const Vec3 b = scene.mesh_W.vertices[t[1]].cast<double>();
    const Vec3 c = scene.mesh_W.vertices[t[2]].cast<double>();
    const Vec3 normal = (b - a).cross(c - a).normalized();
    const double expected = 0.5 * (b - a).cross(c - a).norm() / (kModelVoxel_m * kModelVoxel_m);
    // Stochastic rounding keeps small triangles' share of the points right.
    const auto count = static_cast<long long>(expected + rng.uniform());
    for (long long k = 0; k < count; ++k) {
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Vec3 p_W = a + u * (b - a) + v * (c - a);
      const double confidence = rng.uniform();
      if (!cube_W.contains(p_W)) continue;
      if (free.isFree(p_W + kProbe_m * normal)) {
        points.push_back({p_W, normal, confidence});
      } else if (free.isFree(p_W - kProbe_m * normal)) {
        points.push_back({p_W, -normal, confidence});
      }
    }
  }
  return points;
}

struct Bench {
  surfscout::PluginHost host;
  Aabb cube_W;
  std::vector<SurfacePoint> points_W;
};

std::unique_ptr<Bench> g_bench;

void analyze(benchmark::State& state) {
  const surfscout::Registry& registry = g_bench->host.registry();
  auto analyzer = registry.create<SurfaceAnalyzer>(
      surfscout::defaultChoice(registry, SurfaceAnalyzer::kInterfaceName, "poisson"));
  analyzer->setup();
  SurfaceAnalysis analysis;
  for (auto _ : state) {
    analysis = analyzer->analyze(g_bench->points_W, g_bench->cube_W, kModelVoxel_m);
    benchmark::DoNotOptimize(analysis.tentative.data());
  }
  if (analysis.status != SurfaceAnalysis::Status::kOk) {
    state.SkipWithError(("analyze failed: " + analysis.message).c_str());
    return;
  }
  state.counters["input_points"] = static_cast<double>(g_bench->points_W.size());
  state.counters["downsampled"] = static_cast<double>(analysis.reconstruction_points);
  state.counters["tentative"] = static_cast<double>(analysis.tentative.size());
  state.counters["p_surf"] = static_cast<double>(analysis.low_confidence.size());
}

}  // namespace

int main(int argc, char** argv) {
  // libgomp reads these when it is loaded, which is when the plugin is
  // (nothing linked into this program uses OpenMP): idle OpenMP workers must
  // not spin, and Open3D runs on one thread like the analyzer's own work.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  std::filesystem::path mesh =
      std::filesystem::path(SURFSCOUT_SHARED_DIR) / "scenes/powerplant/powerplant.dae";
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (arg.starts_with("--mesh=")) {
      mesh = arg.substr(7);
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  if (!std::filesystem::exists(mesh)) {
    std::printf("analysis_benchmark: skipped, %s is absent (pass --mesh=PATH)\n",
                mesh.string().c_str());
    return 0;
  }

  g_bench = std::make_unique<Bench>();
  if (!g_bench->host.loadLibrary(SURFSCOUT_POISSON_ANALYZER_LIBRARY)) {
    std::fprintf(stderr, "%s: %s\n", g_bench->host.errors().back().path.c_str(),
                 g_bench->host.errors().back().reason.c_str());
    return 1;
  }
  const surfscout::Scene scene = powerplant(mesh);
  g_bench->cube_W = busiestCube(scene);
  g_bench->points_W = samplePoints(scene, g_bench->cube_W);
  const Vec3 centre = g_bench->cube_W.center();
  std::printf("powerplant (scale 0.5): 16 m cube centred at (%.1f, %.1f, %.1f), %zu points\n",
              centre.x(), centre.y(), centre.z(), g_bench->points_W.size());

  benchmark::RegisterBenchmark("poisson_analyze", analyze)
      ->Iterations(1)
      ->Repetitions(5)
      ->ReportAggregatesOnly(true)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
