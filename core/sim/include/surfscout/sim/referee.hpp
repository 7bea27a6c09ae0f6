#pragma once
// The referee of one run: what the planners never see. The true free space
// (for the explored fraction, the stop rule), the true surface samples with
// their observability (for coverage), and the collision audit of every
// flown step against the mesh. Built from the scene before the planner, so
// that a start the run cannot begin from is reported before anything flies.
//
// Thread safety: const queries only read; one caller builds it.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "surfscout/eval/evaluation.hpp"
#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/sdk/robot_model.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sim/collision_audit.hpp"
#include "surfscout/sim/mission_log.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {

struct RefereeOptions {
  double map_resolution_m = 0.2;             // the free space is voxelised at the map's resolution
  double min_passage_m = 0.9;                // run.ground_truth_min_passage_m
  double start_free_radius_m = 0.8;          // run.start_free_radius_m
  double surface_spacing_m = 0.01;           // run.ground_truth_spacing_m
  double coverage_threshold_m = 0.05;        // run.coverage_threshold_m
  std::size_t curve_max_points = 2'000'000;  // run.coverage_curve_max_points
};

/// Refuses (MemoryBudgetError, naming the keys that drive the size) a scene
/// and options whose ground truth would exceed the memory budget: what
/// `surfscout validate` checks and the Referee checks before it allocates.
void requireGroundTruthWithinBudget(const Scene& scene, const RefereeOptions& options);

class Referee {
 public:
  /// Computes the ground truth and the audit's hierarchy (CPU time under
  /// "ground_truth" in `cpu_s`), logging what it found. Throws SceneError or
  /// GroundTruthError when the start is inside the structure, the structure
  /// lies within the start's free radius, or the robot touches it at the start.
  Referee(const Scene& scene, const RobotModel& robot, const SensorModel& sensor,
          const RefereeOptions& options, std::map<std::string, double>& cpu_s, MissionLog& log);

  /// The cube around the start known free before sensing: the robot is there,
  /// and the camera never sees it (min range, vertical field of view).
  const Aabb& startFreeCube() const { return start_cube_W_; }

  /// Whether the flown step from -> to touches the mesh (sampled at half a map cell).
  bool stepCollides(const Pose4& from, const Pose4& to) const;

  /// The share of the true free space that `is_known_free` calls free (1 when
  /// there is none).
  double exploredFraction(const std::function<bool(const Vec3&)>& is_known_free) const;

  /// Coverage over every ground-truth point: the run's figures.
  CoverageResult coverage(const std::vector<SurfacePoint>& reconstruction_W) const;
  /// Coverage over at most curve_max_points of them (subsampleSurface): the
  /// coverage curve's points before the last, whose cost a run pays every
  /// run.coverage_curve_interval_s (37.7 M points on powerplant: seconds each).
  CoverageResult curveCoverage(const std::vector<SurfacePoint>& reconstruction_W) const;

  const FreeSpaceGroundTruth& freeSpace() const { return free_space_; }
  const SurfaceGroundTruth& surface() const { return surface_; }

 private:
  void checkStartFree(const Scene& scene) const;
  const SurfaceGroundTruth& curveSurface() const {
    return curve_surface_.points_W.empty() ? surface_ : curve_surface_;
  }

  RefereeOptions options_;
  FreeSpaceGroundTruth free_space_;
  SurfaceGroundTruth surface_;
  SurfaceGroundTruth curve_surface_;  // empty when surface_ is small enough
  std::unique_ptr<CollisionAudit> audit_;
  Aabb start_cube_W_;
};

}  // namespace surfscout
