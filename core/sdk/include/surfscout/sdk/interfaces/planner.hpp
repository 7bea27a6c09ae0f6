#pragma once
// Planner: decides where the robot flies next.
//
// Lifecycle: construct(params) -> setup(context) -> plan()*.
// Ownership: everything in PlannerContext is borrowed and outlives the planner
// (the run loop owns it). The planner never sees the ground truth: only the
// map it builds, the sensor model and the robot.
// Contract: plan() returns waypoints q_1..q_n to fly through in order from the
// current configuration; consecutive waypoints (and q_curr -> q_1) must be
// straight segments free in the map with unknown space blocked. kDone means the
// planner has nothing left to do; the message says why. Outcomes are statuses,
// not exceptions; exceptions are reserved for misuse (LifecycleError).
// Thread safety: one call at a time.

#include <map>
#include <string>
#include <vector>

#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/robot_model.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

class Registry;
class VolumetricMap;
class CollisionChecker;
class SurfaceModel;

struct PlannerContext {
  const Registry* registry = nullptr;  // builds the nested plugins the planner's params choose
  const VolumetricMap* map = nullptr;
  const CollisionChecker* checker = nullptr;
  const SurfaceModel* surface = nullptr;  // may be null when no surface model is configured
  SensorModel sensor;
  RobotModel robot;
  Aabb box_W;
  Rng rng{0};
};

enum class PlanStatus { kPath, kDone, kFailed };
const char* toString(PlanStatus status);

/// Geometry a planner wants drawn beside its results (`surfscout report`
/// draws boxes named "sectors" as the sector grid). Named groups, in W; the
/// run writes them to planner_overlays.json, so that tools learn what a
/// planner did from its results, never from its parameter names.
struct PlannerOverlays {
  std::map<std::string, std::vector<Aabb>> boxes_W;
  std::map<std::string, std::vector<Vec3>> points_W;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kFailed;
  std::vector<Pose4> waypoints;
  std::string message;
  /// What the waypoints are for, in snake_case (e.g. "goal_flight",
  /// "surface_tour", "frontier_views", "relocation"). metrics.json ("modes")
  /// attributes the metres, seconds and new surface of their flight to it, so
  /// that a run shows where its minutes went; empty counts as "unlabelled".
  std::string mode;
};

class Planner {
 public:
  static constexpr const char* kInterfaceName = "planner";
  virtual ~Planner() = default;

  virtual void setup(const PlannerContext& context) = 0;
  virtual PlanResult plan(const Pose4& q_curr) = 0;
  /// CPU seconds spent so far per module (e.g. "sampling", "gain"), for metrics.
  virtual std::map<std::string, double> moduleCpuTimes() const = 0;
  /// Planner-specific figures for metrics.json ("planner_statistics"), units in
  /// the names, e.g. {"replans": 41, "replan_latency_p95_s": 0.8}.
  virtual std::map<std::string, double> statistics() const = 0;

  /// What to draw beside the results, read once after the run; none by default.
  virtual PlannerOverlays overlays() const { return {}; }
};

}  // namespace surfscout
