#pragma once
// Observability (the paper's Section V): which part of the ground-truth
// surface any admissible sensor pose in the box could ever see, the
// denominator of observable coverage. docs/evaluation.md defines it.
// Deterministic, single-threaded, touches no shared state.

#include <numbers>

#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/eval/surface_samples.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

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

}  // namespace surfscout
