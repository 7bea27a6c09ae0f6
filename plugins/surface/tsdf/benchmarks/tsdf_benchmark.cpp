// Cost of fusing one depth frame (640x480, and the depth camera's default
// 160x120) into the tsdf plugin's volume against Open3D's ScalableTSDFVolume
// (legacy pipeline) integrating the same frames at the same voxel size and
// truncation, and of extracting the surface points.
// Frames are rendered analytically from a closed room with a pillar, seen from
// eight poses, every pixel returning within range. Our volume is the plugin's
// own TsdfVolume (compiled from the plugin's source, so that the number of
// voxel updates is known); Open3D runs single-threaded. Prints the ratio
// ours / Open3D of the time per frame, wall clock and CPU (all threads; the
// one to trust on a busy machine).
//
// OpenMP reads OMP_* when libgomp loads, before main(): main() re-executes the
// benchmark with OMP_WAIT_POLICY=PASSIVE (idle OpenMP workers would otherwise
// spin and steal the core our second worker runs on) and OMP_NUM_THREADS=1.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tsdf_volume.hpp"

namespace surfscout::tsdf {
namespace {

// The ratio is reported for 640 x 480; 160 x 120 is the depth camera's default.
constexpr int kRatioWidth = 640;
constexpr int kFrames = 8;
constexpr double kMaxRange_m = 8.0;
constexpr double kVoxel_m = 0.03125;     // the plugin's default (Table I)
constexpr double kTruncation_m = 0.125;  // the plugin's default
const Aabb kRoom_W{Vec3(0, 0, 0), Vec3(10, 8, 4)};
const Aabb kPillar_W{Vec3(7.0, 1.5, 0), Vec3(7.6, 2.1, 4)};
const Aabb kRegion_W{kRoom_W.min - Vec3::Constant(0.5), kRoom_W.max + Vec3::Constant(0.5)};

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

std::vector<DepthImage> renderFrames(int width) {
  const int height = width * 3 / 4;
  Eigen::Matrix3d R_B_C;  // camera z forward, x right, y down on a body x forward, z up
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::vector<DepthImage> frames;
  for (int k = 0; k < kFrames; ++k) {
    DepthImage image;
    image.intrinsics = CameraIntrinsics{width,
                                        height,
                                        0.5 * width / std::tan(std::numbers::pi / 4),
                                        0.5 * height / std::tan(std::numbers::pi / 6),
                                        0.5 * (width - 1),
                                        0.5 * (height - 1)};
    image.min_range_m = 0.3;
    image.max_range_m = kMaxRange_m;
    const Pose4 q{Vec3(4.5 + 0.15 * k, 3.5 + 0.1 * k, 1.5 + 0.05 * k), k * std::numbers::pi / 4};
    image.T_W_C = q.transform();
    image.T_W_C.linear() = image.T_W_C.linear() * R_B_C;
    image.stamp_s = k;
    image.depth_m.resize(static_cast<std::size_t>(width * height));
    const Vec3 o_W = image.T_W_C.translation();
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        // ray_C has unit z, so the ray parameter is the depth.
        const Vec3 d_W = image.T_W_C.linear() * image.rayAtUnitDepth(u, v);
        const double depth =
            std::min(exitDistance(kRoom_W, o_W, d_W), entryDistance(kPillar_W, o_W, d_W));
        if (!(depth <= kMaxRange_m)) throw std::logic_error("benchmark scene exceeds the range");
        image.depth_m[static_cast<std::size_t>(v * width + u)] = static_cast<float>(depth);
      }
    }
    frames.push_back(std::move(image));
  }
  return frames;
}

/// The eight frames at `width` x 3/4 `width`, rendered once.
const std::vector<DepthImage>& frames(int width) {
  static std::map<int, std::vector<DepthImage>> rendered;
  auto it = rendered.find(width);
  if (it == rendered.end()) it = rendered.emplace(width, renderFrames(width)).first;
  return it->second;
}

struct Open3dFrame {
  open3d::geometry::RGBDImage image;
  open3d::camera::PinholeCameraIntrinsic intrinsic;
  Eigen::Matrix4d extrinsic;  // T_C_W
};

std::vector<Open3dFrame> toOpen3d(int width) {
  std::vector<Open3dFrame> result;
  for (const DepthImage& frame : frames(width)) {
    Open3dFrame o3d;
    open3d::geometry::Image& depth = o3d.image.depth_;
    const CameraIntrinsics& k = frame.intrinsics;
    depth.Prepare(k.width, k.height, 1, 4);
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const float z = frame.at(u, v);
        *depth.PointerAt<float>(u, v) = std::isfinite(z) ? z : 0.0f;  // 0: no depth in Open3D
      }
    }
    o3d.intrinsic.SetIntrinsics(k.width, k.height, k.fx, k.fy, k.cx, k.cy);
    o3d.extrinsic = frame.T_W_C.inverse().matrix();
    result.push_back(std::move(o3d));
  }
  return result;
}

TsdfConfig ourConfig(int threads) {
  TsdfConfig config;
  config.voxel_size_m = kVoxel_m;
  config.truncation_m = kTruncation_m;
  // Open3D's band is symmetric; the plugin's default band behind the surface is
  // half as deep, which only makes it faster.
  config.truncation_behind_m = kTruncation_m;
  config.max_integration_range_m = kMaxRange_m;
  config.threads = threads;
  return config;
}

/// Wall and process CPU time (all threads) since construction.
class Stopwatch {
 public:
  double wallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
  }
  double cpuSeconds() const { return static_cast<double>(std::clock() - cpu_) / CLOCKS_PER_SEC; }

 private:
  std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
  std::clock_t cpu_ = std::clock();
};

struct PerFrame {
  double wall_ms = 0;
  double cpu_ms = 0;  // all threads: the work done, whatever else runs on the machine
};

std::map<std::string, PerFrame> g_per_frame;

void recordPerFrame(benchmark::State& state, const std::string& label, const Stopwatch& watch) {
  const auto fused = static_cast<double>(state.iterations());
  const PerFrame per_frame{1e3 * watch.wallSeconds() / fused, 1e3 * watch.cpuSeconds() / fused};
  g_per_frame[label] = per_frame;
  state.counters["ms_per_frame"] = per_frame.wall_ms;
  state.counters["cpu_ms_per_frame"] = per_frame.cpu_ms;
}

void oursIntegrate(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int width = static_cast<int>(state.range(1));
  TsdfVolume volume(ourConfig(threads), kRegion_W);
  const std::vector<DepthImage>& images = frames(width);  // rendered outside the timed loop
  // Steady state: every frame fused once before timing, so that first-time
  // block allocation does not depend on the iteration count.
  for (const DepthImage& image : images) volume.integrate(image);
  std::size_t next = 0;
  double updates = 0, tested = 0;
  const Stopwatch watch;
  for (auto _ : state) {
    const IntegrationStats stats = volume.integrate(images[next++ % images.size()]);
    updates += static_cast<double>(stats.voxels_updated);
    tested += static_cast<double>(stats.blocks_touched * kBlockVoxels);
  }
  recordPerFrame(state, "ours_" + std::to_string(threads) + "_" + std::to_string(width), watch);
  const auto fused = static_cast<double>(state.iterations());
  state.counters["voxel_updates_per_frame"] = updates / fused;
  state.counters["voxels_tested_per_frame"] = tested / fused;
  // Per CPU second: a rate that a busy machine does not distort.
  state.counters["voxel_updates_per_cpu_s"] = updates / watch.cpuSeconds();
  state.counters["blocks"] = static_cast<double>(volume.blockCount());
}

void open3dIntegrate(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  open3d::pipelines::integration::ScalableTSDFVolume volume(
      kVoxel_m, kTruncation_m, open3d::pipelines::integration::TSDFVolumeColorType::NoColor);
  const std::vector<Open3dFrame> o3d_frames = toOpen3d(width);
  for (const Open3dFrame& f : o3d_frames) volume.Integrate(f.image, f.intrinsic, f.extrinsic);
  std::size_t next = 0;
  const Stopwatch watch;
  for (auto _ : state) {
    const Open3dFrame& f = o3d_frames[next++ % o3d_frames.size()];
    volume.Integrate(f.image, f.intrinsic, f.extrinsic);
  }
  recordPerFrame(state, "open3d_" + std::to_string(width), watch);
  state.counters["volume_units"] = static_cast<double>(volume.volume_units_.size());
}

/// All eight frames fused, then the whole room's surface extracted per iteration.
void oursExtract(benchmark::State& state) {
  TsdfVolume volume(ourConfig(static_cast<int>(state.range(0))), kRegion_W);
  for (const DepthImage& frame : frames(kRatioWidth)) volume.integrate(frame);
  std::size_t points = 0;
  for (auto _ : state) {
    const std::vector<SurfacePoint> extracted = volume.extract(kRegion_W);
    points = extracted.size();
    benchmark::DoNotOptimize(extracted.data());
  }
  state.counters["points"] = static_cast<double>(points);
}

void open3dExtract(benchmark::State& state) {
  open3d::pipelines::integration::ScalableTSDFVolume volume(
      kVoxel_m, kTruncation_m, open3d::pipelines::integration::TSDFVolumeColorType::NoColor);
  for (const Open3dFrame& f : toOpen3d(kRatioWidth))
    volume.Integrate(f.image, f.intrinsic, f.extrinsic);
  std::size_t points = 0;
  for (auto _ : state) {
    const auto cloud = volume.ExtractPointCloud();
    points = cloud->points_.size();
  }
  state.counters["points"] = static_cast<double>(points);
}

BENCHMARK(oursIntegrate)
    ->ArgNames({"threads", "width"})
    ->ArgsProduct({{1, 2}, {160, kRatioWidth}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(open3dIntegrate)
    ->ArgName("width")
    ->Arg(160)
    ->Arg(kRatioWidth)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(oursExtract)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(open3dExtract)->UseRealTime()->Unit(benchmark::kMillisecond);

/// Re-executes this program with the OpenMP settings in the environment (see
/// the top of the file). Returns only when they are already set.
void ensureOpenMpEnvironment(char** argv) {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* threads = std::getenv("OMP_NUM_THREADS");
  if (policy && std::strcmp(policy, "PASSIVE") == 0 && threads && std::strcmp(threads, "1") == 0) {
    return;
  }
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  execv("/proc/self/exe", argv);
  std::perror("tsdf_benchmark: cannot re-execute with OMP_WAIT_POLICY=PASSIVE");
  std::exit(2);
}

}  // namespace
}  // namespace surfscout::tsdf

int main(int argc, char** argv) {
  surfscout::tsdf::ensureOpenMpEnvironment(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  using surfscout::tsdf::g_per_frame;
  std::printf(
      "threads: ours 1 or 2 std::threads; Open3D OMP_NUM_THREADS=%s, OMP_WAIT_POLICY=%s; "
      "%u hardware threads\n",
      std::getenv("OMP_NUM_THREADS"), std::getenv("OMP_WAIT_POLICY"),
      std::thread::hardware_concurrency());
  for (const int width : {160, surfscout::tsdf::kRatioWidth}) {
    const std::string size = std::to_string(width) + "x" + std::to_string(width * 3 / 4);
    const auto open3d = g_per_frame.find("open3d_" + std::to_string(width));
    if (open3d == g_per_frame.end()) continue;
    for (const int threads : {1, 2}) {
      const auto ours =
          g_per_frame.find("ours_" + std::to_string(threads) + "_" + std::to_string(width));
      if (ours == g_per_frame.end()) continue;
      std::printf(
          "%s frame, ours (%d thread%s) / Open3D (1 thread): wall %.3f (%.2f vs %.2f ms), "
          "cpu %.3f (%.2f vs %.2f ms)\n",
          size.c_str(), threads, threads == 1 ? "" : "s",
          ours->second.wall_ms / open3d->second.wall_ms, ours->second.wall_ms,
          open3d->second.wall_ms, ours->second.cpu_ms / open3d->second.cpu_ms, ours->second.cpu_ms,
          open3d->second.cpu_ms);
    }
  }
  return 0;
}
