#include "surfscout/sim/referee.hpp"

#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sdk/timing.hpp"

namespace surfscout {

void requireGroundTruthWithinBudget(const Scene& scene, const RefereeOptions& options) {
  double area_m2 = 0;
  for (const Eigen::Vector3i& t : scene.mesh_W.triangles) {
    const Vec3 a = scene.mesh_W.vertices[t[0]].cast<double>();
    area_m2 += 0.5 * (scene.mesh_W.vertices[t[1]].cast<double>() - a)
                         .cross(scene.mesh_W.vertices[t[2]].cast<double>() - a)
                         .norm();
  }
  const Vec3 cells = freeSpaceGridCells(scene.box_W, options.map_resolution_m);
  requireWithinMemoryBudget(
      groundTruthBytes(scene.box_W, options.map_resolution_m, area_m2, options.surface_spacing_m),
      "the ground truth",
      fmt::format(
          "{:.3g} voxels of {} m in the box, from the map's resolution (map.resolution_m) and "
          "scene.box_min_m/box_max_m, and {:.3g} surface samples {} m apart "
          "(run.ground_truth_spacing_m) over {:.0f} m^2 of mesh",
          cells.prod(), options.map_resolution_m,
          area_m2 / (options.surface_spacing_m * options.surface_spacing_m),
          options.surface_spacing_m, area_m2),
      "coarsen the map's resolution or run.ground_truth_spacing_m, shrink the box, or set a "
      "larger budget");
}

Referee::Referee(const Scene& scene, const RobotModel& robot, const SensorModel& sensor,
                 const RefereeOptions& options, std::map<std::string, double>& cpu_s,
                 MissionLog& log)
    : options_(options) {
  requireGroundTruthWithinBudget(scene, options);
  const Vec3& start = scene.start.p_W;
  {
    ScopedCpuTimer timer(cpu_s, "ground_truth");
    free_space_ = computeFreeSpace(scene.mesh_W, scene.box_W, start, options.map_resolution_m,
                                   options.min_passage_m);
  }
  if (!reachesBoxSidesOrTop(free_space_)) {
    throw SceneError(fmt::format(
        "scene.start = [{}, {}, {}]: inside the structure: the free space reachable from it "
        "({:.1f} m^3) touches neither the sides nor the top of the box",
        start.x(), start.y(), start.z(), free_space_.free_volume_m3));
  }
  log.info(
      "ground truth: {:.1f} m^3 free and reachable, {:.1f} m^3 structure, {:.1f} m^3 "
      "enclosed and {:.1f} m^3 behind passages too narrow for the robot (excluded)",
      free_space_.free_volume_m3, free_space_.structure_volume_m3, free_space_.enclosed_volume_m3,
      free_space_.inaccessible_volume_m3);
  const double radius_m = options.start_free_radius_m;
  start_cube_W_ = Aabb{start - Vec3::Constant(radius_m), start + Vec3::Constant(radius_m)};
  checkStartFree(scene);
  {
    ScopedCpuTimer timer(cpu_s, "ground_truth");
    surface_ = sampleSurface(scene.mesh_W, scene.box_W, options.surface_spacing_m);
    computeObservability(surface_, scene.mesh_W, free_space_, sensor.max_range_m,
                         sensor.min_range_m, viewElevations(sensor));
  }
  log.info("ground truth surface: {:.1f} m^2 in the box, {} points, {:.1f} % observable",
           surface_.area_m2, surface_.points_W.size(), 100 * surface_.observable_share);
  if (surface_.points_W.size() > options.curve_max_points) {
    ScopedCpuTimer timer(cpu_s, "ground_truth");
    curve_surface_ = subsampleSurface(surface_, options.curve_max_points);
    log.info(
        "coverage curve: {} of the points (run.coverage_curve_max_points); the final "
        "figures use all",
        curve_surface_.points_W.size());
  }
  audit_ = std::make_unique<CollisionAudit>(scene.mesh_W, robot.collision);
  if (audit_->collides(scene.start)) {
    throw SceneError("scene.start: the robot at the start pose intersects the structure");
  }
}

// The map declares the start cube free; the ground truth must agree.
void Referee::checkStartFree(const Scene& scene) const {
  // Map cells whose centre is in the cube reach half a cell beyond it.
  const double half = 0.5 * options_.map_resolution_m;
  const Aabb reach =
      Aabb{start_cube_W_.min - Vec3::Constant(half), start_cube_W_.max + Vec3::Constant(half)}
          .intersection(scene.box_W);
  for (double x = reach.min.x(); x <= reach.max.x(); x += half) {
    for (double y = reach.min.y(); y <= reach.max.y(); y += half) {
      for (double z = reach.min.z(); z <= reach.max.z(); z += half) {
        if (!free_space_.isFree(Vec3(x, y, z))) {
          throw SceneError("scene.start: the structure lies within run.start_free_radius_m = " +
                           std::to_string(options_.start_free_radius_m) +
                           " m of the start; move the start or lower the radius");
        }
      }
    }
  }
}

bool Referee::stepCollides(const Pose4& from, const Pose4& to) const {
  return audit_->segmentCollides(from, to, 0.5 * options_.map_resolution_m);
}

double Referee::exploredFraction(const std::function<bool(const Vec3&)>& is_known_free) const {
  const std::size_t mapped = countMappedFree(free_space_, is_known_free);
  return free_space_.free_count
             ? static_cast<double>(mapped) / static_cast<double>(free_space_.free_count)
             : 1.0;
}

CoverageResult Referee::coverage(const std::vector<SurfacePoint>& reconstruction_W) const {
  return evaluateCoverage(surface_, reconstruction_W, options_.coverage_threshold_m);
}

CoverageResult Referee::curveCoverage(const std::vector<SurfacePoint>& reconstruction_W) const {
  return evaluateCoverage(curveSurface(), reconstruction_W, options_.coverage_threshold_m);
}

}  // namespace surfscout
