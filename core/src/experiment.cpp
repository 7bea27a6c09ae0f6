#include "surfscout/experiment.hpp"

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "surfscout/collision_audit.hpp"
#include "surfscout/evaluation.hpp"
#include "surfscout/git_revision.hpp"
#include "surfscout/ground_truth.hpp"
#include "surfscout/interfaces/collision_checker.hpp"
#include "surfscout/interfaces/planner.hpp"
#include "surfscout/interfaces/sampler.hpp"
#include "surfscout/interfaces/sensor.hpp"
#include "surfscout/interfaces/surface_analyzer.hpp"
#include "surfscout/interfaces/surface_model.hpp"
#include "surfscout/interfaces/tour_solver.hpp"
#include "surfscout/interfaces/volumetric_map.hpp"
#include "surfscout/plugin_host.hpp"
#include "surfscout/ply.hpp"
#include "surfscout/robot.hpp"
#include "surfscout/scene.hpp"
#include "surfscout/timing.hpp"

namespace surfscout {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

/// Runs one call into a plugin; an exception that is not bad input becomes a
/// PluginFailure naming the call, `name()` ("planner 'sbe': plan()"), since a
/// bare what() does not say which of seven plugins failed. The name is built
/// only then: some of these calls run on every motion step.
template <class Name, class F>
decltype(auto) callPlugin(Name&& name, F&& f) {
  try {
    return f();
  } catch (const ConfigError&) {
    throw;
  } catch (const ParamError&) {
    throw;
  } catch (const SceneError&) {
    throw;
  } catch (const RobotError&) {
    throw;
  } catch (const RegistryError&) {
    throw;
  } catch (const PluginFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginFailure(name() + " threw: " + e.what());
  } catch (...) {
    throw PluginFailure(name() + " threw an exception that is not a std::exception");
  }
}

ParamSpecs runParamSpecs() {
  ParamSpecs specs;
  specs.real("max_time_s", 7200, 1, 1e7, "s", "Simulated-time limit of the run")
      .real("stop_explored_fraction", 0.9, 0.01, 1.0, "",
            "Stop once this fraction of the true free space is mapped free")
      .real("explored_check_interval_s", 20, 0.1, 1e5, "s",
            "Simulated time between two measurements of the explored fraction")
      .boolean("initial_spin", true,
               "Turn a full circle in place before planning, so the first plan sees around")
      .integer("max_consecutive_plan_failures", 10, 1, 1000, "",
               "Give up after this many plans in a row that yield no executable motion")
      .boolean("save_octomap", true, "Write the final map as octomap.bt")
      .real("coverage_threshold_m", 0.05, 0.001, 10.0, "m",
            "A ground-truth surface point is observed within this distance of a reconstructed one")
      .real("ground_truth_min_passage_m", 0.9, 0.0, 100.0, "m",
            "True free space counts only what lies near where a robot needing passages this "
            "wide can fly (default: the Firefly's 0.7 m plus 0.1 m margins); space behind "
            "narrower gaps is reported as inaccessible. 0 = every voxel the flood fill reaches")
      .real("ground_truth_spacing_m", 0.01, 0.002, 1.0, "m",
            "Spacing of the ground-truth surface samples (well below coverage_threshold_m)")
      .real("coverage_curve_interval_s", 300, 1, 1e6, "s",
            "Simulated time between two points of the coverage curve")
      .boolean("analyze_at_end", true,
               "Run the surface analyzer over the box at the end and write low_confidence.ply")
      .real(
          "start_free_radius_m", 0.8, 0.0, 10.0, "m",
          "Half-size of the cube around the start known free before sensing (the robot is there)");
  return specs;
}

std::string formatDuration(double s) {
  std::ostringstream out;
  const long total = static_cast<long>(std::lround(s));
  out << total / 3600 << ":" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << ":"
      << std::setw(2) << std::setfill('0') << total % 60;
  return out.str();
}

/// The simulated flight: kinematics, sensing, mapping, collision audit, metrics.
class Mission {
  /// callPlugin for the plugin of config slot `key` ("planner 'sbe': plan()").
  template <class F>
  decltype(auto) guard(const char* key, const char* call, F&& f) const {
    return callPlugin(
        [&] { return std::string(key) + " '" + config_.root.getPlugin(key).type + "': " + call; },
        std::forward<F>(f));
  }

 public:
  Mission(const LoadedConfig& config, const PluginHost& host, const RunOptions& options)
      : config_(config), registry_(host.registry()), options_(options) {
    log_sink_ = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_);
    auto console = std::make_shared<spdlog::sinks::stderr_sink_mt>();
    logger_ =
        std::make_shared<spdlog::logger>("surfscout", spdlog::sinks_init_list{log_sink_, console});
    logger_->set_pattern("[%H:%M:%S.%e] %v");
  }

  RunOutcome run() {
    const auto wall_start = Clock::now();
    setUp();
    const ParamSet& run = config_.root.getSection("run");
    const double max_time_s = run.getDouble("max_time_s");
    const double stop_fraction = run.getDouble("stop_explored_fraction");
    const double check_interval_s = run.getDouble("explored_check_interval_s");
    const long long max_failures = run.getInt("max_consecutive_plan_failures");

    capture();
    if (run.getBool("initial_spin")) spin();
    const double curve_interval_s = run.getDouble("coverage_curve_interval_s");
    double next_check_s = 0;
    double next_curve_s = curve_interval_s;
    long long failures = 0;
    while (true) {
      if (time_s_ >= next_curve_s) {
        addCoveragePoint();
        next_curve_s = time_s_ + curve_interval_s;
      }
      if (time_s_ >= next_check_s) {
        measureExplored();
        next_check_s = time_s_ + check_interval_s;
        logProgress(stop_fraction, max_time_s);
      }
      if (explored_fraction_ >= stop_fraction) {
        terminate("explored_fraction",
                  "mapped " + percent(explored_fraction_) + " of the true free space");
        break;
      }
      if (time_s_ >= max_time_s) {
        terminate("time_limit", "simulated time limit reached");
        break;
      }
      if (!poseFree(q_)) escape();
      PlanResult plan;
      {
        ScopedCpuTimer timer(cpu_s_, "planning");
        plan = guard("planner", "plan()", [&] { return planner_->plan(q_); });
      }
      ++plan_calls_;
      // Every decision goes to log.txt (not the terminal): what a planner
      // author reads first when a run goes wrong.
      logFileOnly(fmt::format("plan {} at t {:.1f} s from ({:.2f} {:.2f} {:.2f}): {}: {}",
                              plan_calls_, time_s_, q_.p_W.x(), q_.p_W.y(), q_.p_W.z(),
                              toString(plan.status), plan.message));
      if (plan.status == PlanStatus::kDone) {
        measureExplored();
        terminate("planner_done", plan.message);
        break;
      }
      const bool moved = plan.status == PlanStatus::kPath && execute(plan.waypoints, max_time_s);
      if (moved) {
        failures = 0;
        continue;
      }
      if (++failures >= max_failures) {
        measureExplored();
        terminate("planner_failed", "no executable motion in " + std::to_string(failures) +
                                        " plans in a row; last: " + plan.message);
        break;
      }
      logger_->info("plan {} gave no executable motion ({}): {}", plan_calls_,
                    toString(plan.status), plan.message);
      spin();  // look around: new measurements give the planner new options
    }
    if (options_.progress_bar) std::fputs("\n", stderr);
    addCoveragePoint();  // the final figures, also the curve's last point
    wall_time_s_ = std::chrono::duration<double>(Clock::now() - wall_start).count();
    logger_->info("finished: {} ({}); simulated {:.1f} s in {:.1f} s wall: ratio {:.2f}",
                  terminated_by_, termination_message_, time_s_, wall_time_s_,
                  wall_time_s_ > 0 ? time_s_ / wall_time_s_ : 0.0);
    writeResults();
    return RunOutcome{terminated_by_, explored_fraction_, collisions_};
  }

 private:
  void setUp() {
    const ParamSet& root = config_.root;
    seed_ = static_cast<std::uint64_t>(root.getInt("seed"));
    Rng rng(seed_);
    {
      ScopedCpuTimer timer(cpu_s_, "scene");
      scene_ = buildScene(root.getSection("scene"));
    }
    logger_->info(
        "scene {}: {} triangles ({} degenerate, {} duplicate removed), box [{} {} {}] - "
        "[{} {} {}]",
        scene_.name, scene_.mesh_W.triangles.size(), scene_.cleanup.degenerate_removed,
        scene_.cleanup.duplicate_removed, scene_.box_W.min.x(), scene_.box_W.min.y(),
        scene_.box_W.min.z(), scene_.box_W.max.x(), scene_.box_W.max.y(), scene_.box_W.max.z());
    robot_ = loadRobot(root.getSection("robot"));
    guard("map", "construction and setup()", [&] {
      map_ = registry_.create<VolumetricMap>(root.getPlugin("map"));
      map_->setup(scene_.box_W);
    });
    guard("sensor", "construction and setup()", [&] {
      sensor_ = registry_.create<Sensor>(root.getPlugin("sensor"));
      sensor_->setup(scene_, rng.derive("sensor"));
      sensor_model_ = sensor_->model();
      frame_period_s_ = 1.0 / sensor_->rateHz();
    });
    // The sensor plugin knows its optics; where it sits on the robot is the URDF's.
    sensor_model_.T_B_C = robot_.T_B_C;
    guard("surface", "construction and setup()", [&] {
      surface_ = registry_.create<SurfaceModel>(root.getPlugin("surface"));
      surface_->setup(scene_.box_W);
    });
    guard("collision", "construction and setup()", [&] {
      checker_ = registry_.create<CollisionChecker>(root.getPlugin("collision"));
      checker_->setup(robot_, *map_);
    });
    {
      ScopedCpuTimer timer(cpu_s_, "ground_truth");
      free_gt_ = computeFreeSpace(scene_.mesh_W, scene_.box_W, scene_.start.p_W, map_->resolution(),
                                  root.getSection("run").getDouble("ground_truth_min_passage_m"));
    }
    if (!reachesBoxSidesOrTop(free_gt_)) {
      throw SceneError(fmt::format(
          "scene.start = [{}, {}, {}]: inside the structure: the free space reachable from it "
          "({:.1f} m^3) touches neither the sides nor the top of the box",
          scene_.start.p_W.x(), scene_.start.p_W.y(), scene_.start.p_W.z(),
          free_gt_.free_volume_m3));
    }
    logger_->info(
        "ground truth: {:.1f} m^3 free and reachable, {:.1f} m^3 structure, {:.1f} m^3 "
        "enclosed and {:.1f} m^3 behind passages too narrow for the robot (excluded)",
        free_gt_.free_volume_m3, free_gt_.structure_volume_m3, free_gt_.enclosed_volume_m3,
        free_gt_.inaccessible_volume_m3);
    markStartFree(root.getSection("run").getDouble("start_free_radius_m"));
    {
      ScopedCpuTimer timer(cpu_s_, "ground_truth");
      surface_gt_ = sampleSurface(scene_.mesh_W, scene_.box_W,
                                  root.getSection("run").getDouble("ground_truth_spacing_m"));
      computeObservability(surface_gt_, scene_.mesh_W, free_gt_, sensor_model_.max_range_m,
                           sensor_model_.min_range_m, viewElevations(sensor_model_));
    }
    logger_->info("ground truth surface: {:.1f} m^2 in the box, {} points, {:.1f} % observable",
                  surface_gt_.area_m2, surface_gt_.points_W.size(),
                  100 * surface_gt_.observable_share);
    audit_ = std::make_unique<CollisionAudit>(scene_.mesh_W, robot_.collision);
    if (audit_->collides(scene_.start)) {
      throw SceneError("scene.start: the robot at the start pose intersects the structure");
    }
    PlannerContext context;
    context.registry = &registry_;
    context.map = map_.get();
    context.checker = checker_.get();
    context.surface = surface_.get();
    context.sensor = sensor_model_;
    context.robot = robot_;
    context.box_W = scene_.box_W;
    context.rng = rng.derive("planner");
    guard("planner", "construction and setup()", [&] {
      planner_ = registry_.create<Planner>(root.getPlugin("planner"));
      planner_->setup(context);
    });
    q_ = scene_.start;
    record();
  }

  /// The robot occupies its start, so the space around it is free; the camera
  /// never sees it (min range, vertical field of view). Declared free in the
  /// map after checking the ground truth agrees.
  void markStartFree(double radius_m) {
    const Aabb cube{scene_.start.p_W - Vec3::Constant(radius_m),
                    scene_.start.p_W + Vec3::Constant(radius_m)};
    // Map cells whose centre is in the cube reach half a cell beyond it.
    const double half = 0.5 * map_->resolution();
    const Aabb reach =
        Aabb{cube.min - Vec3::Constant(half), cube.max + Vec3::Constant(half)}.intersection(
            scene_.box_W);
    for (double x = reach.min.x(); x <= reach.max.x(); x += half) {
      for (double y = reach.min.y(); y <= reach.max.y(); y += half) {
        for (double z = reach.min.z(); z <= reach.max.z(); z += half) {
          if (!free_gt_.isFree(Vec3(x, y, z))) {
            throw SceneError("scene.start: the structure lies within run.start_free_radius_m = " +
                             std::to_string(radius_m) +
                             " m of the start; move the start or lower the radius");
          }
        }
      }
    }
    guard("map", "markFree()", [&] { map_->markFree(cube); });
  }

  void capture() {
    const Transform T_W_C = q_.transform() * robot_.T_B_C;
    DepthImage frame;
    {
      ScopedCpuTimer timer(cpu_s_, "sensor");
      frame = guard("sensor", "capture()", [&] { return sensor_->capture(T_W_C, time_s_); });
    }
    {
      ScopedCpuTimer timer(cpu_s_, "mapping");
      guard("map", "integrate()", [&] { map_->integrate(frame); });
    }
    {
      ScopedCpuTimer timer(cpu_s_, "surface_model");
      guard("surface", "integrate()", [&] { surface_->integrate(frame); });
    }
    ++frames_;
    since_frame_s_ = 0;
  }

  void record() {
    std::ostringstream row;
    row << std::fixed << std::setprecision(3) << time_s_ << "," << q_.p_W.x() << "," << q_.p_W.y()
        << "," << q_.p_W.z() << "," << std::setprecision(4) << q_.yaw_rad << "\n";
    trajectory_ += row.str();
    recorded_.push_back(q_);
  }

  /// Flies the 4D straight segment q_ -> target at the velocity limits, sensing
  /// at the camera rate; stops early when the rest of it is no longer free.
  /// Returns whether the robot moved at all.
  bool moveTo(const Pose4& target, double max_time_s) {
    if (durationTo(target) <= 1e-9) return false;
    if (!segmentFree(q_, target)) {
      ++rejected_segments_;
      return false;
    }
    fly(target, max_time_s, /*recheck=*/true);
    return true;
  }

  /// An escape: flown without the map check, which the caller did itself.
  void forceMove(const Pose4& target) {
    fly(target, std::numeric_limits<double>::infinity(), /*recheck=*/false);
  }

  /// Time to fly q_ -> target at the velocity and yaw-rate limits.
  double durationTo(const Pose4& target) const {
    return std::max((target.p_W - q_.p_W).norm() / robot_.max_speed_mps,
                    std::abs(wrapAngle(target.yaw_rad - q_.yaw_rad)) / robot_.max_yaw_rate_radps);
  }

  void fly(const Pose4& target, double max_time_s, bool recheck) {
    const Pose4 start = q_;
    const Vec3 delta = target.p_W - start.p_W;
    const double dyaw = wrapAngle(target.yaw_rad - start.yaw_rad);
    const double duration = durationTo(target);
    auto at = [&](double s) {
      Pose4 q;
      q.p_W = start.p_W + s * delta;
      q.yaw_rad = wrapAngle(start.yaw_rad + s * dyaw);
      return q;
    };
    double elapsed = 0;
    while (elapsed < duration - 1e-9) {
      const double step = std::min(frame_period_s_ - since_frame_s_, duration - elapsed);
      const Pose4 from = q_;
      elapsed += step;
      since_frame_s_ += step;
      q_ = at(elapsed / duration);
      time_s_ += step;
      path_length_m_ += (q_.p_W - from.p_W).norm();
      if (audit_->segmentCollides(from, q_, 0.5 * map_->resolution())) ++collisions_;
      if (since_frame_s_ >= frame_period_s_ - 1e-9) {
        capture();
        record();
        if (recheck && elapsed < duration - 1e-9 && !segmentFree(q_, target)) {
          ++aborted_segments_;
          capture();
          return;
        }
      }
      if (time_s_ >= max_time_s) return;
    }
    capture();  // the camera fires at every stop
    record();
  }

  /// Recorded poses an escape may fly back through (one per camera frame).
  static constexpr std::size_t kMaxRetraceSteps = 60;

  bool poseFree(const Pose4& q) {
    ScopedCpuTimer timer(cpu_s_, "collision_checks");
    return guard("collision", "isFree()",
                 [&] { return checker_->isFree(q, UnknownPolicy::kBlocked); });
  }

  /// A newly seen obstacle can end up inside the safety margin around the
  /// robot, so the map calls its pose blocked although the audit finds no
  /// contact; no plan can start from there. Step straight out to the nearest
  /// free pose (26 directions, up to 1.2 m), checking the segment from just
  /// past the start, the only part that may touch the margin.
  void escape() {
    static constexpr double kStepsM[] = {0.3, 0.6, 0.9, 1.2};
    for (double distance : kStepsM) {
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const Vec3 dir = Vec3(dx, dy, dz).normalized();
            Pose4 target = q_;
            target.p_W += distance * dir;
            Pose4 first = q_;
            first.p_W += 0.1 * dir;
            if (!poseFree(target) || !segmentFree(first, target)) continue;
            ++escapes_;
            logger_->info("escape: pose blocked in the map, stepping {:.1f} m out", distance);
            forceMove(target);
            return;
          }
        }
      }
    }
    // Boxed in (e.g. low under a pipe rack): fly back along the recorded
    // trajectory, which the robot has flown without contact, until the map
    // calls the pose free again.
    const std::size_t newest = recorded_.size();
    for (std::size_t k = newest; k-- > 0 && newest - k <= kMaxRetraceSteps;) {
      forceMove(recorded_[k]);
      if (poseFree(q_)) {
        ++escapes_;
        logger_->info("escape: pose blocked in the map, retraced {} recorded poses", newest - k);
        return;
      }
    }
    logger_->warn("escape failed: no free pose within 1.2 m or {} recorded poses back",
                  kMaxRetraceSteps);
  }

  bool segmentFree(const Pose4& a, const Pose4& b) {
    ScopedCpuTimer timer(cpu_s_, "collision_checks");
    return guard("collision", "isSegmentFree()",
                 [&] { return checker_->isSegmentFree(a, b, UnknownPolicy::kBlocked); });
  }

  bool execute(const std::vector<Pose4>& waypoints, double max_time_s) {
    bool moved = false;
    for (const Pose4& wp : waypoints) {
      if (!moveTo(wp, max_time_s)) break;
      moved = true;
      const bool reached =
          (q_.p_W - wp.p_W).norm() < 1e-6 && std::abs(wrapAngle(q_.yaw_rad - wp.yaw_rad)) < 1e-6;
      if (!reached || time_s_ >= max_time_s) break;
    }
    return moved;
  }

  void spin() {
    for (int i = 1; i <= 4; ++i) {
      Pose4 target = q_;
      target.yaw_rad = wrapAngle(q_.yaw_rad + 0.5 * std::numbers::pi);
      moveTo(target, std::numeric_limits<double>::infinity());
    }
  }

  void addCoveragePoint() {
    ScopedCpuTimer timer(cpu_s_, "metrics");
    reconstruction_ =
        guard("surface", "extract()", [&] { return surface_->extract(scene_.box_W); });
    coverage_ = evaluateCoverage(surface_gt_, reconstruction_,
                                 config_.root.getSection("run").getDouble("coverage_threshold_m"));
    coverage_curve_.push_back(json{{"t_s", time_s_},
                                   {"surface_coverage", coverage_.surface_coverage},
                                   {"observable_coverage", coverage_.observable_coverage},
                                   {"avg_confidence", coverage_.avg_confidence},
                                   {"explored_free_fraction", explored_fraction_}});
  }

  void measureExplored() {
    ScopedCpuTimer timer(cpu_s_, "metrics");
    const std::size_t mapped = guard("map", "state()", [&] {
      return countMappedFree(
          free_gt_, [this](const Vec3& p_W) { return map_->state(p_W) == CellState::kFree; });
    });
    explored_fraction_ =
        free_gt_.free_count ? static_cast<double>(mapped) / static_cast<double>(free_gt_.free_count)
                            : 1.0;
  }

  static std::string percent(double fraction) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << 100.0 * fraction << " %";
    return out.str();
  }

  void logFileOnly(const std::string& text) {
    log_sink_->log(spdlog::details::log_msg("surfscout", spdlog::level::info, text));
  }

  void logProgress(double stop_fraction, double max_time_s) {
    const double wall = std::chrono::duration<double>(Clock::now() - progress_start_).count();
    // ETA from the pace of exploration so far, capped by the time limit.
    double eta_sim = max_time_s - time_s_;
    if (explored_fraction_ > 0 && time_s_ > 0) {
      eta_sim =
          std::min(eta_sim, time_s_ * (stop_fraction - explored_fraction_) / explored_fraction_);
    }
    const double eta_wall = time_s_ > 0 ? eta_sim * wall / time_s_ : 0;
    if (options_.progress_bar) {
      const int width = 30;
      const int filled =
          static_cast<int>(width * std::min(1.0, explored_fraction_ / stop_fraction));
      std::fprintf(stderr, "\r[%s%s] sim %s  explored %5.1f %%  path %6.1f m  ETA %s ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   formatDuration(time_s_).c_str(), 100 * explored_fraction_, path_length_m_,
                   formatDuration(std::max(0.0, eta_wall)).c_str());
      std::fflush(stderr);
      logFileOnly(fmt::format("sim {:.1f} s, explored {:.1f} %, path {:.1f} m", time_s_,
                              100 * explored_fraction_, path_length_m_));
    } else {
      logger_->info("sim {} explored {:.1f} % path {:.1f} m collisions {} ETA {} (wall)",
                    formatDuration(time_s_), 100 * explored_fraction_, path_length_m_, collisions_,
                    formatDuration(std::max(0.0, eta_wall)));
    }
  }

  void terminate(std::string by, std::string message) {
    terminated_by_ = std::move(by);
    termination_message_ = std::move(message);
  }

  /// P_surf over the whole box, for inspection (planners run their own, local analyses).
  void writeLowConfidence(const std::filesystem::path& dir) {
    SurfaceAnalysis analysis;
    {
      ScopedCpuTimer timer(cpu_s_, "analysis");
      analysis = guard("analysis", "construction, setup() and analyze()", [&] {
        auto analyzer = registry_.create<SurfaceAnalyzer>(config_.root.getPlugin("analysis"));
        analyzer->setup();
        return analyzer->analyze(reconstruction_, scene_.box_W, surface_->resolution());
      });
    }
    if (analysis.status != SurfaceAnalysis::Status::kOk) {
      logger_->info("surface analysis at the end: {}", analysis.message);
    }
    writeSurfacePly(dir / "low_confidence.ply", analysis.low_confidence);
    logger_->info("low-confidence surface: {} of {} tentative samples",
                  analysis.low_confidence.size(), analysis.tentative.size());
  }

  void writeResults() {
    namespace fs = std::filesystem;
    const fs::path dir = options_.out_dir;
    std::error_code error;
    fs::create_directories(dir, error);
    if (error) {
      throw ResultsFolderError("results folder '" + dir.string() +
                               "': cannot be created: " + error.message());
    }
    // Until the new metrics.json lands, the folder must not pass for a
    // complete result, old or new.
    fs::remove(dir / "metrics.json");
    json metrics;
    metrics["completion_time_s"] = time_s_;
    metrics["path_length_m"] = path_length_m_;
    metrics["explored_free_fraction"] = explored_fraction_;
    metrics["collisions"] = collisions_;
    metrics["rejected_segments"] = rejected_segments_;
    metrics["aborted_segments"] = aborted_segments_;
    metrics["escapes"] = escapes_;
    metrics["terminated_by"] = terminated_by_;
    metrics["termination_message"] = termination_message_;
    metrics["wall_time_s"] = wall_time_s_;
    metrics["sim_to_wall_ratio"] = wall_time_s_ > 0 ? time_s_ / wall_time_s_ : 0.0;
    metrics["frames"] = frames_;
    metrics["planner_calls"] = plan_calls_;
    json cpu = cpu_s_;
    for (const auto& [module, seconds] :
         guard("planner", "moduleCpuTimes()", [&] { return planner_->moduleCpuTimes(); }))
      cpu["planner." + module] = seconds;
    metrics["cpu_time_s"] = cpu;
    metrics["planner_statistics"] =
        guard("planner", "statistics()", [&] { return planner_->statistics(); });
    metrics["seed"] = seed_;
    metrics["git_revision"] = gitRevision();
    metrics["version"] = versionString();
    metrics["scene"] =
        json{{"name", scene_.name},
             {"triangles", scene_.mesh_W.triangles.size()},
             {"degenerate_removed", scene_.cleanup.degenerate_removed},
             {"duplicate_removed", scene_.cleanup.duplicate_removed},
             {"box_min_m", {scene_.box_W.min.x(), scene_.box_W.min.y(), scene_.box_W.min.z()}},
             {"box_max_m", {scene_.box_W.max.x(), scene_.box_W.max.y(), scene_.box_W.max.z()}},
             {"true_free_volume_m3", free_gt_.free_volume_m3},
             {"structure_volume_m3", free_gt_.structure_volume_m3},
             {"enclosed_volume_m3", free_gt_.enclosed_volume_m3},
             {"inaccessible_volume_m3", free_gt_.inaccessible_volume_m3}};
    metrics["planner"] = config_.root.getPlugin("planner").type;
    metrics["surface_coverage"] = coverage_.surface_coverage;
    metrics["observable_coverage"] = coverage_.observable_coverage;
    metrics["observable_share"] = coverage_.observable_share;
    metrics["avg_confidence"] = coverage_.avg_confidence;
    metrics["confidence_histogram"] = coverage_.confidence_histogram;
    metrics["reconstructed_points"] = coverage_.reconstructed_points;
    metrics["ground_truth_points"] = coverage_.gt_points;
    metrics["ground_truth_area_m2"] = surface_gt_.area_m2;
    metrics["coverage_curve"] = coverage_curve_;
    writeFileAtomically(dir / "trajectory.csv", "t_s,x_m,y_m,z_m,yaw_rad\n" + trajectory_);
    writeFileAtomically(dir / "config.resolved.yaml",
                        "# resolved config: every key, defaults filled in\n"
                        "# seed: " +
                            std::to_string(seed_) + "\n# git_revision: " + gitRevision() + "\n" +
                            toYaml(config_.root));
    if (!options_.config_text.empty())
      writeFileAtomically(dir / "config.yaml", options_.config_text);
    if (config_.root.getSection("run").getBool("save_octomap")) {
      const fs::path tmp = dir / ".octomap.bt.tmp";
      guard("map", "save()", [&] { map_->save(tmp); });
      fs::rename(tmp, dir / "octomap.bt");
    } else {
      fs::remove(dir / "octomap.bt");
    }
    writeSurfacePly(dir / "surface.ply", reconstruction_);
    // The whole structure, uncropped, in W: what `surfscout report` draws (docs/reports.md).
    writeMeshPly(dir / "scene_mesh.ply", scene_.mesh_W,
                 std::vector<Rgb>(scene_.mesh_W.vertices.size(), Rgb{170, 170, 170}));
    if (config_.root.getSection("run").getBool("analyze_at_end")) {
      writeLowConfidence(dir);
    } else {
      fs::remove(dir / "low_confidence.ply");
    }
    if (options_.config_text.empty()) fs::remove(dir / "config.yaml");
    logger_->info("results written to {}", fs::absolute(dir).string());
    logger_->flush();
    writeFileAtomically(dir / "log.txt", log_text_.str());
    writeFileAtomically(dir / "metrics.json", metrics.dump(2) + "\n");
  }

  const LoadedConfig& config_;
  const Registry& registry_;
  const RunOptions& options_;
  std::ostringstream log_text_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> log_sink_;
  std::shared_ptr<spdlog::logger> logger_;
  Clock::time_point progress_start_ = Clock::now();

  std::uint64_t seed_ = 0;
  Scene scene_;
  RobotModel robot_;
  FreeSpaceGroundTruth free_gt_;
  std::unique_ptr<CollisionAudit> audit_;
  std::unique_ptr<VolumetricMap> map_;
  std::unique_ptr<Sensor> sensor_;
  SensorModel sensor_model_;  // the plugin's model, mounted where the URDF puts the camera
  std::unique_ptr<CollisionChecker> checker_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<SurfaceModel> surface_;
  SurfaceGroundTruth surface_gt_;
  std::vector<SurfacePoint> reconstruction_;
  CoverageResult coverage_;
  json coverage_curve_ = json::array();

  Pose4 q_;
  double time_s_ = 0;
  double since_frame_s_ = 0;
  double frame_period_s_ = 1;
  double path_length_m_ = 0;
  double explored_fraction_ = 0;
  double wall_time_s_ = 0;
  std::size_t collisions_ = 0;
  std::size_t rejected_segments_ = 0;
  std::size_t aborted_segments_ = 0;
  std::size_t escapes_ = 0;
  std::size_t frames_ = 0;
  std::size_t plan_calls_ = 0;
  std::map<std::string, double> cpu_s_;
  std::string trajectory_;
  std::vector<Pose4> recorded_;  // the trajectory's poses, for escapes
  std::string terminated_by_;
  std::string termination_message_;
};

}  // namespace

ParamSpecs experimentSchema() {
  ParamSpecs specs;
  specs
      .integer("seed", 1, 0, static_cast<double>(kMaxSeed), "",
               "Seed of every random stream of the run")
      .textList("plugin_paths", {},
                "Extra plugin libraries or folders to load (relative to the config file)")
      .section("scene", sceneParamSpecs(), "The structure, the box V and the start")
      .section("robot", robotParamSpecs(), "Robot description and kinematic limits")
      .section("run", runParamSpecs(), "Stop rule and run options")
      .plugin("map", "volumetric_map", "octomap", "Volumetric map plugin")
      .plugin("sensor", "sensor", "depth_camera", "Sensor plugin")
      .plugin("collision", "collision_checker", "fcl", "Collision checker plugin")
      .plugin("surface", "surface_model", "tsdf", "Surface model plugin")
      .plugin("analysis", "surface_analyzer", "poisson",
              "Surface analyzer for the end-of-run low-confidence export")
      .plugin("planner", "planner", "rh_nbv", "Planner plugin");
  return specs;
}

namespace {

template <class... Interfaces>
void createByInterface(const Registry& registry, const std::string& interface,
                       const PluginChoice& choice) {
  const bool known =
      ((interface == Interfaces::kInterfaceName && (registry.create<Interfaces>(choice), true)) ||
       ...);
  if (!known) throw RegistryError("no interface '" + interface + "' to construct");
}

void constructNested(const Registry& registry, const ParamSpecs& specs, const ParamSet& values,
                     const std::string& path);

// Each plugin the config chooses, nested ones too (a planner's sampler, a
// solver's base), so that what their constructors check fails here.
void constructChoice(const Registry& registry, const std::string& interface,
                     const PluginChoice& choice, const std::string& path) {
  callPlugin([&] { return path + " '" + choice.type + "': construction"; },
             [&] {
               createByInterface<VolumetricMap, Sensor, CollisionChecker, SurfaceModel,
                                 SurfaceAnalyzer, Planner, Sampler, TourSolver>(registry, interface,
                                                                                choice);
             });
  if (const PluginInfo* info = registry.find(interface, choice.type)) {
    constructNested(registry, info->params, *choice.params, path);
  }
}

void constructNested(const Registry& registry, const ParamSpecs& specs, const ParamSet& values,
                     const std::string& path) {
  for (const ParamSpec& spec : specs.specs()) {
    const std::string key = path.empty() ? spec.name : path + "." + spec.name;
    if (spec.type == ParamType::kPlugin) {
      constructChoice(registry, spec.plugin_interface, values.getPlugin(spec.name), key);
    } else if (spec.type == ParamType::kSection) {
      constructNested(registry, *spec.section, values.getSection(spec.name), key);
    }
  }
}

}  // namespace

void constructPlugins(const LoadedConfig& config, const PluginHost& host) {
  constructNested(host.registry(), experimentSchema(), config.root, "");
}

void checkResultsFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const std::string where = "results folder '" + dir.string() + "'";
  if (dir.empty()) throw ResultsFolderError("results folder: the path is empty");
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(dir, error)) && !fs::exists(dir, error)) {
    throw ResultsFolderError(where + ": a symbolic link to nothing");
  }
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error))
      throw ResultsFolderError(where + ": exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      throw ResultsFolderError(where + ": is not writable");
    }
    return;
  }
  fs::path ancestor = fs::absolute(dir, error).parent_path();
  while (!fs::exists(ancestor, error) && ancestor.has_relative_path()) {
    ancestor = ancestor.parent_path();
  }
  if (!fs::is_directory(ancestor, error)) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not writable");
  }
}

void checkRunInputs(const LoadedConfig& config, const PluginHost& host) {
  constructPlugins(config, host);
  buildScene(config.root.getSection("scene"));
  loadRobot(config.root.getSection("robot"));
}

RunOutcome runExperiment(const LoadedConfig& config, const PluginHost& host,
                         const RunOptions& options) {
  checkResultsFolder(options.out_dir);
  constructPlugins(config, host);
  Mission mission(config, host, options);
  return mission.run();
}

void writeFileAtomically(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

std::string gitRevision() { return SURFSCOUT_GIT_REVISION; }

std::string versionString() {
  return std::string(SURFSCOUT_VERSION) + " (" + SURFSCOUT_GIT_REVISION + ")";
}

}  // namespace surfscout
