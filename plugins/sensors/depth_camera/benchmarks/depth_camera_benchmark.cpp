// depth_camera_benchmark: rays per second of the depth_camera plugin's
// capture() at 640x480 against the same rays traced straight with
// rtcIntersect16 on an Embree scene built the same way from the same mesh.
// The ratio camera / raw prints last: it is what the plugin's own work (ray
// set-up from the pose, depth write-back, the image, the worker thread) leaves
// of Embree's speed. The plugin is loaded through the plugin host, as the run
// loop loads it.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/sensor.hpp"
#include "surfscout/sim/scene.hpp"

namespace {

using surfscout::CameraIntrinsics;
using surfscout::Scene;
using surfscout::Sensor;
using surfscout::Transform;
using surfscout::Vec3;

constexpr long long kWidth = 640;
constexpr long long kHeight = 480;
constexpr int kTileSize = 4;

Scene benchmarkScene() {
  surfscout::ParamSet params;
  params.owner = "scene";
  const surfscout::ParamSpecs specs = surfscout::sceneParamSpecs();
  for (const auto& spec : specs.specs()) {
    if (spec.default_value) params.values[spec.name] = *spec.default_value;
  }
  params.values["mesh"] = std::string("builtin:cathedral");
  return surfscout::buildScene(params);
}

/// Camera looking from p_W at target_W, image rows parallel to the ground.
Transform lookAt(const Vec3& p_W, const Vec3& target_W) {
  const Vec3 z_W = (target_W - p_W).normalized();
  const Vec3 x_W = z_W.cross(Vec3::UnitZ()).normalized();
  Transform T_W_C = Transform::Identity();
  T_W_C.linear().col(0) = x_W;
  T_W_C.linear().col(1) = z_W.cross(x_W);
  T_W_C.linear().col(2) = z_W;
  T_W_C.translation() = p_W;
  return T_W_C;
}

struct Bench {
  surfscout::PluginHost host;
  Scene scene;
  // 4 m outside the middle of each side of the structure's bounds, at a third
  // and two thirds of its height, looking horizontally at it.
  std::vector<Transform> views_W_C;
};

Bench& bench() {
  static Bench* const instance = [] {
    auto* b = new Bench;
    if (!b->host.loadLibrary(SURFSCOUT_DEPTH_CAMERA_LIBRARY)) {
      throw std::runtime_error(b->host.errors().back().path + ": " +
                               b->host.errors().back().reason);
    }
    b->scene = benchmarkScene();
    const surfscout::Aabb bounds = b->scene.mesh_W.bounds();
    for (const double height : {1.0 / 3.0, 2.0 / 3.0}) {
      const Vec3 centre(bounds.center().x(), bounds.center().y(),
                        bounds.min.z() + height * bounds.size().z());
      const Vec3 half = 0.5 * bounds.size() + Vec3(4.0, 4.0, 0.0);
      for (const Vec3& offset : {Vec3(half.x(), 0, 0), Vec3(-half.x(), 0, 0), Vec3(0, half.y(), 0),
                                 Vec3(0, -half.y(), 0)}) {
        b->views_W_C.push_back(lookAt(centre + offset, centre));
      }
    }
    return b;
  }();
  return *instance;
}

std::unique_ptr<Sensor> makeCamera(long long width, long long height) {
  const surfscout::Registry& registry = bench().host.registry();
  surfscout::PluginChoice choice =
      surfscout::defaultChoice(registry, Sensor::kInterfaceName, "depth_camera");
  surfscout::ParamSet params = *choice.params;
  params.values["width_px"] = width;
  params.values["height_px"] = height;
  choice.params = std::make_shared<const surfscout::ParamSet>(std::move(params));
  auto camera = registry.create<Sensor>(choice);
  camera->setup(bench().scene.mesh_W, surfscout::Rng(1));
  return camera;
}

void cameraCapture(benchmark::State& state) {
  auto camera = makeCamera(state.range(0), state.range(1));
  // Outside the timed loop: the share of rays that hit, to read the rate by.
  std::size_t returns = 0, rays = 0;
  for (const Transform& T_W_C : bench().views_W_C) {
    const auto image = camera->capture(T_W_C, 0.0);
    rays += image.depth_m.size();
    returns += static_cast<std::size_t>(
        std::count_if(image.depth_m.begin(), image.depth_m.end(),
                      [](float z) { return z != surfscout::DepthImage::kNoReturn; }));
  }
  std::size_t view = 0;
  for (auto _ : state) {
    const auto image = camera->capture(bench().views_W_C[view++ % bench().views_W_C.size()], 0.0);
    benchmark::DoNotOptimize(image.depth_m.data());
  }
  state.counters["return_fraction"] = static_cast<double>(returns) / static_cast<double>(rays);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * state.range(0) * state.range(1)),
                         benchmark::Counter::kIsRate);
}

/// The camera's rays for each view, traced in the same 4x4 packets with nothing else around them.
class RawEmbree {
 public:
  RawEmbree(const Scene& scene, const CameraIntrinsics& K, double max_range_m,
            const std::vector<Transform>& views)
      : device_(rtcNewDevice(nullptr)),
        scene_(rtcNewScene(device_)),
        K_(K),
        max_range_(static_cast<float>(max_range_m)) {
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), scene.mesh_W.vertices.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), scene.mesh_W.triangles.size()));
    for (std::size_t i = 0; i < scene.mesh_W.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = scene.mesh_W.vertices[i][k];
    }
    for (std::size_t i = 0; i < scene.mesh_W.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = scene.mesh_W.triangles[i][k];
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) {
      throw std::runtime_error("raw Embree scene failed to build");
    }

    tile_cols_ = (K.width + kTileSize - 1) / kTileSize;
    tile_rows_ = (K.height + kTileSize - 1) / kTileSize;
    for (const Transform& T_W_C : views) {
      views_.push_back({T_W_C.linear().cast<float>(), T_W_C.translation().cast<float>()});
    }
  }
  ~RawEmbree() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  RawEmbree(const RawEmbree&) = delete;
  RawEmbree& operator=(const RawEmbree&) = delete;

  /// Traces view `index` on `threads` threads, splitting the tile rows like the camera.
  void trace(std::size_t index, int threads) const {
    const View& view = views_[index % views_.size()];
    if (threads == 1) {
      traceTileRows(view, 0, tile_rows_);
      return;
    }
    std::jthread worker([&] { traceTileRows(view, tile_rows_ / 2, tile_rows_); });
    traceTileRows(view, 0, tile_rows_ / 2);
  }

 private:
  struct View {
    Eigen::Matrix3f R_W_C;
    Eigen::Vector3f p_W;
  };

  // Directions come from the pixel coordinates on the fly, with no per-pixel
  // tables, so little but Embree touches memory; like the camera, only the
  // fields Embree writes are reset per packet.
  void traceTileRows(const View& view, int row_begin, int row_end) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit16 packet;
    for (int lane = 0; lane < 16; ++lane) {
      packet.ray.org_x[lane] = view.p_W.x();
      packet.ray.org_y[lane] = view.p_W.y();
      packet.ray.org_z[lane] = view.p_W.z();
      packet.ray.tnear[lane] = 0.0f;
      packet.ray.time[lane] = 0.0f;
      packet.ray.mask[lane] = 0xFFFFFFFFu;
      packet.ray.id[lane] = static_cast<unsigned>(lane);
      packet.ray.flags[lane] = 0;
      packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    }
    const auto inv_fx = static_cast<float>(1.0 / K_.fx);
    const auto inv_fy = static_cast<float>(1.0 / K_.fy);
    const auto cx = static_cast<float>(K_.cx);
    const auto cy = static_cast<float>(K_.cy);
    alignas(64) int valid[16];
    for (int tile_v = row_begin; tile_v < row_end; ++tile_v) {
      for (int tile_u = 0; tile_u < tile_cols_; ++tile_u) {
        for (int lane = 0; lane < 16; ++lane) {
          const int u = tile_u * kTileSize + lane % kTileSize;
          const int v = tile_v * kTileSize + lane / kTileSize;
          valid[lane] = (u < K_.width && v < K_.height) ? -1 : 0;
          const Eigen::Vector3f dir_W =
              view.R_W_C * Eigen::Vector3f((static_cast<float>(u) - cx) * inv_fx,
                                           (static_cast<float>(v) - cy) * inv_fy, 1.0f);
          packet.ray.dir_x[lane] = dir_W.x();
          packet.ray.dir_y[lane] = dir_W.y();
          packet.ray.dir_z[lane] = dir_W.z();
          packet.ray.tfar[lane] = max_range_;
          packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene_, &context, &packet);
        benchmark::DoNotOptimize(packet.ray.tfar[0]);
      }
    }
  }

  RTCDevice device_;
  RTCScene scene_;
  CameraIntrinsics K_;
  float max_range_;
  int tile_cols_ = 0;
  int tile_rows_ = 0;
  std::vector<View> views_;
};

void rawEmbree(benchmark::State& state) {
  const auto camera = makeCamera(kWidth, kHeight);
  const CameraIntrinsics K = camera->intrinsics();
  const RawEmbree raw(bench().scene, K, camera->model().max_range_m, bench().views_W_C);
  const int threads = static_cast<int>(state.range(0));
  std::size_t view = 0;
  for (auto _ : state) raw.trace(view++, threads);
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * K.width * K.height), benchmark::Counter::kIsRate);
}

/// Console output plus each run's rays/s, for the ratio printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      // With --benchmark_repetitions the mean, reported after the repetitions, wins.
      const bool usable = run.run_type == Run::RT_Iteration || run.aggregate_name == "mean";
      if (usable && run.counters.count("rays_per_s") != 0) {
        rays_per_s_[run.run_name.str()] = run.counters.at("rays_per_s").value;
      }
    }
  }
  double raysPerSecond(const std::string& name) const {
    const auto it = rays_per_s_.find(name);
    return it == rays_per_s_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> rays_per_s_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("camera_capture", cameraCapture)
      ->Args({kWidth, kHeight})
      ->Args({160, 120})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("raw_embree16", rawEmbree)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::cout << "scene: " << bench().scene.name << ", " << bench().scene.mesh_W.triangles.size()
            << " triangles\n";
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double camera = reporter.raysPerSecond("camera_capture/640/480/real_time");
  const double raw = reporter.raysPerSecond("raw_embree16/threads:2/real_time");
  if (camera > 0 && raw > 0) {
    std::printf("camera / raw rays per second at 640x480 (both on 2 threads): %.3f\n",
                camera / raw);
  }
  benchmark::Shutdown();
  return 0;
}
