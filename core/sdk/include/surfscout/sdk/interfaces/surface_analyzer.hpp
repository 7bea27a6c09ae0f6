#pragma once
// SurfaceAnalyzer: from the TSDF's zero-crossing points of a local volume, a
// tentative closed surface (which also fills holes never observed) sampled as
// oriented points, each with the confidence Conf(p) of Eq. 2 of Song & Jo 2018:
// the mean confidence of the TSDF surface points near p, 0 where there are none.
// The points whose Conf is below the threshold are P_surf, the surfaces a
// planner should (re)inspect.
//
// Lifecycle: construct(params) -> setup() -> analyze()*.
// Frames: W, metres. Ownership: inputs borrowed for the call only.
// Thread safety: one analyze() at a time per instance.

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct SurfaceAnalysis {
  enum class Status { kOk, kTooFewPoints, kFailed };
  Status status = Status::kFailed;
  std::string message;
  /// How many points the reconstruction ran on (after cropping and any
  /// downsampling): the cost driver, for logs and benchmarks.
  std::size_t reconstruction_points = 0;
  /// Oriented samples of the tentative surface inside the region; confidence = Conf(p).
  std::vector<SurfacePoint> tentative;
  /// The tentative samples with Conf(p) below the analyzer's threshold (P_surf).
  std::vector<SurfacePoint> low_confidence;
};

/// The checks every analyze() starts with: the result to return at once when
/// `model_voxel_m` is not positive and finite (kFailed) or fewer than
/// `min_points` of `surface_W` lie inside `region_W` (kTooFewPoints), each with
/// its message; nullopt when the analysis can go on.
inline std::optional<SurfaceAnalysis> rejectAnalysisInputs(
    const std::vector<SurfacePoint>& surface_W, const Aabb& region_W, double model_voxel_m,
    std::size_t min_points) {
  SurfaceAnalysis result;
  if (!(model_voxel_m > 0) || !std::isfinite(model_voxel_m)) {
    result.message =
        "model_voxel_m = " + std::to_string(model_voxel_m) + ": must be positive and finite";
    return result;
  }
  std::size_t inside = 0;
  for (const SurfacePoint& point : surface_W) inside += region_W.contains(point.p_W) ? 1 : 0;
  if (inside >= min_points) return std::nullopt;
  result.status = SurfaceAnalysis::Status::kTooFewPoints;
  result.message = std::to_string(inside) +
                   " surface points inside the region, min_points = " + std::to_string(min_points);
  return result;
}

class SurfaceAnalyzer {
 public:
  static constexpr const char* kInterfaceName = "surface_analyzer";
  virtual ~SurfaceAnalyzer() = default;

  virtual void setup() = 0;
  /// `surface_W` are the surface model's points (e.g. SurfaceModel::extract of
  /// the local box), `region_W` the volume analysed, `model_voxel_m` the surface
  /// model's resolution (the downsampling grid derives from it).
  virtual SurfaceAnalysis analyze(const std::vector<SurfacePoint>& surface_W, const Aabb& region_W,
                                  double model_voxel_m) = 0;
};

}  // namespace surfscout
