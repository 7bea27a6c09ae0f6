// Cost of fusing one 640x480 depth frame into the tsdf plugin's volume against
// Open3D's ScalableTSDFVolume (legacy pipeline) integrating the same frames at
// the same voxel size and truncation, and of extracting the surface points.
// Frames are rendered analytically from a closed room with a pillar, seen from
// eight poses, every pixel returning within range. Our volume is the plugin's
// own TsdfVolume (compiled from the plugin's source, so that the number of
// voxel updates is known); Open3D runs single-threaded. Prints the ratio
// ours / Open3D of the time per frame.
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

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kFrames = 8;
constexpr double kMaxRange_m = 8.0;
constexpr double kVoxel_m = 0.03125;     // the plugin's default (Table I)
constexpr double kTruncation_m = 0.125;  // the plugin's default
const Aabb kRoom_W{Vec3(0, 0, 0), Vec3(10, 8, 4)};
const Aabb kPillar_W{Vec3(7.0, 1.5, 0), Vec3(7.6, 2.1, 4)};
const Aabb kRegion_W{kRoom_W.min - Vec3::Constant(0.5), kRoom_W.max + Vec3::Constant(0.5)};

std::map<std::string, double> g_ms_per_frame;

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

struct Open3dFrame {
  open3d::geometry::RGBDImage image;
  open3d::camera::PinholeCameraIntrinsic intrinsic;
  Eigen::Matrix4d extrinsic;  // T_C_W
};

std::vector<Open3dFrame> toOpen3d() {
  std::vector<Open3dFrame> result;
  for (const DepthImage& frame : frames()) {
    Open3dFrame o3d;
    open3d::geometry::Image& depth = o3d.image.depth_;
    depth.Prepare(kWidth, kHeight, 1, 4);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const float z = frame.at(u, v);
        *depth.PointerAt<float>(u, v) = std::isfinite(z) ? z : 0.0f;  // 0: no depth in Open3D
      }
    }
    const CameraIntrinsics& k = frame.intrinsics;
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
  config.max_integration_range_m = kMaxRange_m;
  config.threads = threads;
  return config;
}

void recordPerFrame(benchmark::State& state, const std::string& label,
                    std::chrono::steady_clock::duration elapsed) {
  const double ms = 1e3 * std::chrono::duration<double>(elapsed).count() /
                    static_cast<double>(state.iterations());
  g_ms_per_frame[label] = ms;
  state.counters["ms_per_frame"] = ms;
}

void oursIntegrate(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  TsdfVolume volume(ourConfig(threads), kRegion_W);
  frames();  // render outside the timed loop
  std::size_t next = 0;
  double updates = 0, tested = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const IntegrationStats stats = volume.integrate(frames()[next++ % frames().size()]);
    updates += static_cast<double>(stats.voxels_updated);
    tested += static_cast<double>(stats.blocks_touched * kBlockVoxels);
  }
  recordPerFrame(state, "ours_" + std::to_string(threads),
                 std::chrono::steady_clock::now() - start);
  state.counters["voxel_updates_per_s"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
  state.counters["voxels_tested_per_s"] = benchmark::Counter(tested, benchmark::Counter::kIsRate);
  state.counters["blocks"] = static_cast<double>(volume.blockCount());
}

void open3dIntegrate(benchmark::State& state) {
  open3d::pipelines::integration::ScalableTSDFVolume volume(
      kVoxel_m, kTruncation_m, open3d::pipelines::integration::TSDFVolumeColorType::NoColor);
  const std::vector<Open3dFrame> o3d_frames = toOpen3d();
  std::size_t next = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const Open3dFrame& f = o3d_frames[next++ % o3d_frames.size()];
    volume.Integrate(f.image, f.intrinsic, f.extrinsic);
  }
  recordPerFrame(state, "open3d", std::chrono::steady_clock::now() - start);
  state.counters["volume_units"] = static_cast<double>(volume.volume_units_.size());
}

/// All eight frames fused, then the whole room's surface extracted per iteration.
void oursExtract(benchmark::State& state) {
  TsdfVolume volume(ourConfig(static_cast<int>(state.range(0))), kRegion_W);
  for (const DepthImage& frame : frames()) volume.integrate(frame);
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
  for (const Open3dFrame& f : toOpen3d()) volume.Integrate(f.image, f.intrinsic, f.extrinsic);
  std::size_t points = 0;
  for (auto _ : state) {
    const auto cloud = volume.ExtractPointCloud();
    points = cloud->points_.size();
  }
  state.counters["points"] = static_cast<double>(points);
}

BENCHMARK(oursIntegrate)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(open3dIntegrate)->Unit(benchmark::kMillisecond);
BENCHMARK(oursExtract)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(open3dExtract)->Unit(benchmark::kMillisecond);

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
  using surfscout::tsdf::g_ms_per_frame;
  std::printf(
      "threads: ours 1 or 2 std::threads; Open3D OMP_NUM_THREADS=%s, OMP_WAIT_POLICY=%s; "
      "%u hardware threads\n",
      std::getenv("OMP_NUM_THREADS"), std::getenv("OMP_WAIT_POLICY"),
      std::thread::hardware_concurrency());
  if (g_ms_per_frame.count("open3d")) {
    for (const char* ours : {"ours_1", "ours_2"}) {
      if (!g_ms_per_frame.count(ours)) continue;
      std::printf("%s / open3d (1 thread) time per 640x480 frame: %.3f (%.2f ms vs %.2f ms)\n",
                  ours, g_ms_per_frame[ours] / g_ms_per_frame["open3d"], g_ms_per_frame[ours],
                  g_ms_per_frame["open3d"]);
    }
  }
  return 0;
}
