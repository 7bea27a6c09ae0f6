// Cost of one 640x480 depth frame: the octomap plugin's integrate() (default
// parameters, discretised insertion) against plain OctoMap insertPointCloud of
// the same frames, one ray per pixel, and, for reference, OctoMap's own
// discretised insertPointCloud. Frames are rendered analytically from a closed
// room with a pillar, seen from eight poses; every pixel returns within range,
// so all three insert exactly the same rays. Prints the plugin/plain ratio.

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"

namespace surfscout {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kFrames = 8;
constexpr double kMaxRange_m = 8.0;
constexpr double kResolution_m = 0.3;  // the plugin's default
const Aabb kRoom_W{Vec3(0, 0, 0), Vec3(10, 8, 4)};
const Aabb kPillar_W{Vec3(7.0, 1.5, 0), Vec3(7.6, 2.1, 4)};

std::map<std::string, double> g_seconds_per_frame;

/// Parameter t of the first intersection of o + t d (t > 0) with the box's
/// surface seen from outside, or infinity.
double entryDistance(const Aabb& box, const Vec3& o, const Vec3& d) {
  double t_near = 0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double t1 = (box.min[a] - o[a]) / d[a];
    const double t2 = (box.max[a] - o[a]) / d[a];
    t_near = std::max(t_near, std::min(t1, t2));
    t_far = std::min(t_far, std::max(t1, t2));
  }
  return t_near <= t_far ? t_near : std::numeric_limits<double>::infinity();
}

/// Parameter t where o + t d leaves the box from inside.
double exitDistance(const Aabb& box, const Vec3& o, const Vec3& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (box.max[a] - o[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (box.min[a] - o[a]) / d[a]);
  }
  return t;
}

std::vector<DepthImage> renderFrames() {
  Eigen::Matrix3d R_B_C;  // camera z forward, x right, y down on a body x forward, z up
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::vector<DepthImage> frames;
  for (int k = 0; k < kFrames; ++k) {
    DepthImage image;
    image.intrinsics = CameraIntrinsics{kWidth,
                                        kHeight,
                                        0.5 * kWidth / std::tan(std::numbers::pi / 4),
                                        0.5 * kHeight / std::tan(std::numbers::pi / 6),
                                        0.5 * (kWidth - 1),
                                        0.5 * (kHeight - 1)};
    image.min_range_m = 0.3;
    image.max_range_m = kMaxRange_m;
    const Pose4 q{Vec3(4.5 + 0.15 * k, 3.5 + 0.1 * k, 1.5 + 0.05 * k), k * std::numbers::pi / 4};
    image.T_W_C = q.transform();
    image.T_W_C.linear() = image.T_W_C.linear() * R_B_C;
    image.stamp_s = k;
    image.depth_m.resize(static_cast<std::size_t>(kWidth * kHeight));
    const Vec3 o_W = image.T_W_C.translation();
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        // ray_C has unit z, so the ray parameter is the depth.
        const Vec3 d_W = image.T_W_C.linear() * image.rayAtUnitDepth(u, v);
        const double depth =
            std::min(exitDistance(kRoom_W, o_W, d_W), entryDistance(kPillar_W, o_W, d_W));
        // No-return pixels would need a different treatment by plain OctoMap.
        if (!(depth <= kMaxRange_m)) throw std::logic_error("benchmark scene exceeds the range");
        image.depth_m[static_cast<std::size_t>(v * kWidth + u)] = static_cast<float>(depth);
      }
    }
    frames.push_back(std::move(image));
  }
  return frames;
}

const std::vector<DepthImage>& frames() {
  static const std::vector<DepthImage> rendered = renderFrames();
  return rendered;
}

octomap::Pointcloud backProject(const DepthImage& image) {
  octomap::Pointcloud cloud;
  cloud.reserve(image.depth_m.size());
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Vec3 p_W = image.T_W_C * (image.rayAtUnitDepth(u, v) * double{image.at(u, v)});
      cloud.push_back(static_cast<float>(p_W.x()), static_cast<float>(p_W.y()),
                      static_cast<float>(p_W.z()));
    }
  }
  return cloud;
}

/// Times one pass over all frames, one frame per iteration, into a fresh map.
template <class InsertFrame>
void timeFrames(benchmark::State& state, const std::string& label, InsertFrame insert) {
  std::size_t next = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) insert(frames()[next++ % frames().size()]);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  const double per_frame_s = elapsed.count() / static_cast<double>(state.iterations());
  g_seconds_per_frame[label] = per_frame_s;
  state.counters["ms_per_frame"] = 1e3 * per_frame_s;
}

void pluginIntegrate(benchmark::State& state) {
  PluginHost host;
  if (!host.loadLibrary(SURFSCOUT_OCTOMAP_PLUGIN)) {
    state.SkipWithError(("cannot load " + std::string(SURFSCOUT_OCTOMAP_PLUGIN) + ": " +
                         host.errors().front().reason)
                            .c_str());
    return;
  }
  auto map = host.registry().create<VolumetricMap>(
      defaultChoice(host.registry(), VolumetricMap::kInterfaceName, "octomap"));
  map->setup(Aabb{kRoom_W.min - Vec3::Constant(0.5), kRoom_W.max + Vec3::Constant(0.5)});
  frames();  // render outside the timed loop
  timeFrames(state, "plugin", [&](const DepthImage& image) { map->integrate(image); });
}

void plainInsert(benchmark::State& state, const std::string& label, bool discretize) {
  octomap::OcTree tree(kResolution_m);
  tree.setProbHit(0.7);
  tree.setProbMiss(0.4);
  tree.setClampingThresMin(0.12);
  tree.setClampingThresMax(0.97);
  frames();
  timeFrames(state, label, [&](const DepthImage& image) {
    const Vec3 o_W = image.T_W_C.translation();
    tree.insertPointCloud(backProject(image),
                          octomap::point3d(static_cast<float>(o_W.x()), static_cast<float>(o_W.y()),
                                           static_cast<float>(o_W.z())),
                          -1.0, false, discretize);
  });
}

void plainInsertPointCloud(benchmark::State& state) { plainInsert(state, "plain", false); }
void plainInsertPointCloudDiscretized(benchmark::State& state) {
  plainInsert(state, "plain_discretized", true);
}

BENCHMARK(pluginIntegrate)->Iterations(kFrames)->Unit(benchmark::kMillisecond);
BENCHMARK(plainInsertPointCloud)->Iterations(kFrames)->Unit(benchmark::kMillisecond);
BENCHMARK(plainInsertPointCloudDiscretized)->Iterations(kFrames)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace surfscout

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& t = surfscout::g_seconds_per_frame;
  if (t.count("plugin") && t.count("plain")) {
    std::printf(
        "ms per 640x480 frame: plugin integrate() %.1f, plain insertPointCloud %.1f; "
        "ratio plugin/plain = %.4f\n",
        1e3 * t.at("plugin"), 1e3 * t.at("plain"), t.at("plugin") / t.at("plain"));
  }
  if (t.count("plugin") && t.count("plain_discretized")) {
    std::printf("ratio plugin/plain discretised insertPointCloud = %.3f\n",
                t.at("plugin") / t.at("plain_discretized"));
  }
  return 0;
}
