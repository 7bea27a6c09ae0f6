#pragma once
// Surface-coverage evaluation (the paper's Section V): the ground-truth surface sampled
// densely inside the box, which of it any sensor pose in the box could ever
// see, and how much of it (and with what confidence) a reconstruction covers.
// docs/evaluation.md defines every metric. All functions are deterministic,
// single-threaded and touch no shared state.

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// A piece of one triangle, about patch_size_m square, whose points are
/// consecutive in SurfaceGroundTruth::points_W. Visibility is decided once
/// per patch, at its centre.
struct SurfacePatch {
  Eigen::Vector3f center_W;  // area-weighted centroid of the patch's points
  Eigen::Vector3f normal_W;  // unit normal of the triangle, in its winding's direction
  std::size_t first_point = 0;
  std::uint32_t point_count = 0;
};

/// The mesh surface inside the box, as area-weighted samples. Each triangle is
/// clipped to the box and cut by a square lattice of spacing_m in its own
/// plane; every non-empty piece (lattice cell ∩ clipped triangle) gives one
/// point at the piece's centroid, weighted by the piece's area. So weights sum
/// to the exact clipped area, every surface point lies within spacing_m·√2 of
/// a sample of its own cell, and interior samples are spacing_m apart.
struct SurfaceGroundTruth {
  std::vector<Eigen::Vector3f> points_W;
  std::vector<float> weights_m2;  // area each point stands for (spacing² inside a triangle)
  /// One flag per point, filled by computeObservability (empty before it):
  /// 1 when some admissible sensor pose can see the point's patch.
  std::vector<std::uint8_t> observable;
  std::vector<SurfacePatch> patches;
  Aabb box_W;
  double spacing_m = 0;
  double patch_size_m = 0;
  double area_m2 = 0;  // sum of weights_m2: the mesh area inside the box
  /// Area share of observable points, NaN before computeObservability.
  double observable_share = 0;
};

/// Default side of a visibility patch: a 0.1 m square, 100 points at 0.01 m.
inline constexpr double kDefaultPatchSize_m = 0.1;

/// Samples the part of `mesh_W` inside the closed box `box_W` (see
/// SurfaceGroundTruth). Patches are squares of the largest multiple of
/// spacing_m not above patch_size_m (at least one cell). About area /
/// spacing² points plus one per lattice cell a triangle edge crosses, 17 bytes
/// each; time O(points + triangles). Throws std::invalid_argument when
/// spacing_m or patch_size_m is not positive and finite or the box is empty.
SurfaceGroundTruth sampleSurface(const TriangleMesh& mesh_W, const Aabb& box_W, double spacing_m,
                                 double patch_size_m = kDefaultPatchSize_m);

/// Area of the part of `mesh_W` inside the closed box `box_W` (m²): what
/// sampleSurface's weights sum to, without sampling. O(triangles).
double areaInBox(const TriangleMesh& mesh_W, const Aabb& box_W);

/// Elevations (rad from the horizontal, up positive) of the directions from a
/// surface point towards a sensor that can see it: [min_rad, max_rad].
struct ViewElevations {
  double min_rad = 0;
  double max_rad = 0;
};

/// The bundled Firefly's: its camera has no tilt and a 60° vertical field of
/// view, and the robot never pitches, so it sees no direction steeper than 30°.
inline constexpr ViewElevations kLevelCameraElevations{-std::numbers::pi / 6.0,
                                                       std::numbers::pi / 6.0};

/// The elevations a level robot's camera covers along the centre column of its
/// image (the robot can yaw to bring any point there): the optical axis's
/// elevation (from T_B_C, a tilt included) plus or minus half the vertical
/// field of view, clamped to the vertical. Exact for image rows that are
/// level and a tilt up to half the vertical field of view (the bundled,
/// RotorS and nbvplanner mounts); beyond that the image's corners look
/// shallower than its centre column and the range is slightly narrow. A roll
/// about the optical axis is ignored. Throws std::invalid_argument when the
/// vertical field of view is not in (0, pi).
ViewElevations viewElevations(const SensorModel& sensor);

/// Marks every patch (and its points) observable when a sensor could see its
/// centre from somewhere: along one of 80 fixed directions d (16 azimuths ×
/// 5 elevations evenly spaced over `elevations`) that leave either side of the
/// face at most 80° from that side's normal, a point c + t·d with t in
/// [min_range_m, max_range_m] lies inside the box in a *clear* voxel of
/// `free_space` (reachable free, and so are its 26 neighbours inside the
/// grid: the robot has room there), and the mesh blocks no part of the
/// segment from c to that point. Both sides are tried because real meshes
/// are not consistently oriented. Sets `observable` and `observable_share`.
/// Cost O(patches × 80 × max_range / voxel) grid look-ups plus at most one
/// BVH query per direction. Throws std::invalid_argument when the ranges are
/// not 0 <= min < max, the elevations are not -pi/2 <= min < max <= pi/2,
/// or `free_space` is empty.
void computeObservability(SurfaceGroundTruth& ground_truth, const TriangleMesh& mesh_W,
                          const FreeSpaceGroundTruth& free_space, double max_range_m,
                          double min_range_m, ViewElevations elevations = kLevelCameraElevations);

/// Confidence histogram bins: [0, 0.1), [0.1, 0.2), ..., [0.9, 1.0].
inline constexpr std::size_t kConfidenceBins = 10;

struct CoverageResult {
  double surface_coverage = 0;     // observed area / ground-truth area, in [0, 1]
  double observable_coverage = 0;  // observed observable area / observable area; NaN if unknown
  double observable_share = 0;     // observable area / ground-truth area; NaN if unknown
  std::size_t gt_points = 0;
  std::size_t observed_points = 0;
  /// Mean confidence of the reconstructed points inside the box that carry
  /// one (a finite confidence); NaN when none does.
  double avg_confidence = 0;
  std::array<std::size_t, kConfidenceBins> confidence_histogram{};
  std::size_t reconstructed_points = 0;  // finite reconstructed points inside the box
};

/// A ground-truth point is observed when a reconstructed point lies within
/// threshold_m of it (closed ball). Only reconstructed points inside the box
/// count for reconstructed_points, avg_confidence and the histogram; for
/// matching, points up to threshold_m outside it count too, so that a surface
/// on the box's boundary (the ground) is matched from both sides. Non-finite
/// points are ignored. Exact (a hash grid of 2·threshold cubes),
/// O(ground-truth points + reconstructed points). Confidences in [0, 1] fall
/// in bin floor(10·c + 1e-6), capped at 9, so a float-rounded 0.7 lands in
/// [0.7, 0.8). Throws std::invalid_argument when threshold_m is not positive
/// and finite, a finite confidence of a point in the box lies outside [0, 1],
/// `weights_m2` is not one weight per point, or `observable` is neither empty
/// nor one flag per point.
CoverageResult evaluateCoverage(const SurfaceGroundTruth& ground_truth,
                                const std::vector<SurfacePoint>& reconstruction_W,
                                double threshold_m = 0.05);

}  // namespace surfscout
