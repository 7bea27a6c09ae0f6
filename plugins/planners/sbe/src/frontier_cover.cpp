#include "frontier_cover.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "sbe_internal.hpp"
#include "visibility.hpp"

namespace surfscout {
namespace {

using Segment = std::pair<Vec3, Vec3>;

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// The segments of a path; a one-pose path is one degenerate segment.
std::vector<Segment> pathSegments(const std::vector<Pose4>& path) {
  std::vector<Segment> segments;
  for (std::size_t k = 1; k < path.size(); ++k) segments.emplace_back(path[k - 1].p_W, path[k].p_W);
  if (segments.empty()) segments.emplace_back(path.front().p_W, path.front().p_W);
  return segments;
}

/// The frontier points some sample could see: near[t] lists the segments
/// within reach of point t, uncovered_near[s] counts the uncovered points
/// segment s is within reach of.
struct Targets {
  std::vector<Vec3> points_W;
  std::vector<std::vector<int>> near;
  std::vector<int> uncovered_near;
};

Targets reachableTargets(const std::vector<Vec3>& frontiers_W, const std::vector<Segment>& segments,
                         double reach_m) {
  Targets targets;
  targets.uncovered_near.assign(segments.size(), 0);
  for (const Vec3& x : frontiers_W) {
    std::vector<int> close;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (distanceToSegment(x, segments[s].first, segments[s].second) <= reach_m) {
        close.push_back(static_cast<int>(s));
      }
    }
    if (close.empty()) continue;
    for (int s : close) ++targets.uncovered_near[s];
    targets.points_W.push_back(x);
    targets.near.push_back(std::move(close));
  }
  return targets;
}

/// A segment of the sampling domain, the segments still within reach of an
/// uncovered point, drawn by length (uniformly when they are all degenerate).
const Segment& drawSegment(const std::vector<Segment>& segments,
                           const std::vector<int>& uncovered_near, Rng& rng) {
  std::vector<std::size_t> active;
  std::vector<double> cumulative;
  double total = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (uncovered_near[s] == 0) continue;
    total += (segments[s].second - segments[s].first).norm();
    active.push_back(s);
    cumulative.push_back(total);
  }
  std::size_t segment;
  if (total > 0) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), rng.uniform(0.0, total));
    segment = active[std::min<std::size_t>(it - cumulative.begin(), active.size() - 1)];
  } else {
    segment = active[rng.index(active.size())];
  }
  return segments[segment];
}

/// A position uniform along `segment` plus an offset uniform in the ball of
/// radius sample_distance_m.
Vec3 drawPosition(const Segment& segment, double sample_distance_m, Rng& rng) {
  const auto& [a, b] = segment;
  // One draw per statement: argument evaluation order is unspecified, and
  // the same seed must give the same samples with every compiler.
  Vec3 offset;
  for (int axis = 0; axis < 3; ++axis) offset[axis] = rng.normal();
  offset = offset.norm() > 0 ? offset.normalized() : Vec3::UnitX();
  const double along = rng.uniform();
  const double radius = sample_distance_m * std::cbrt(rng.uniform());
  return a + along * (b - a) + radius * offset;
}

/// The yaw of a sample at p_W: with facing_probability the one centring the
/// nearest uncovered target (when yawCentering finds one), else uniform.
double drawYaw(const Vec3& p_W, const Targets& targets, const StreamingSetCover& cover,
               double facing_probability, const SensorModel& sensor, Rng& rng) {
  std::optional<double> yaw;
  if (rng.uniform() < facing_probability) {
    double best = kInf;
    std::size_t nearest = 0;
    for (std::size_t t = 0; t < targets.points_W.size(); ++t) {
      const double d = (targets.points_W[t] - p_W).squaredNorm();
      if (!cover.covered(static_cast<int>(t)) && d < best) {
        best = d;
        nearest = t;
      }
    }
    yaw = yawCentering(p_W, targets.points_W[nearest], sensor);
  }
  return yaw ? *yaw : wrapAngle(rng.uniform(-std::numbers::pi, std::numbers::pi));
}

}  // namespace

using sbe_internal::require;

std::vector<Vec3> dropCoveredFrontiers(const std::vector<Vec3>& frontiers_W,
                                       const std::vector<Pose4>& views, const SensorModel& sensor,
                                       const VolumetricMap& map) {
  std::vector<Vec3> remaining;
  for (const Vec3& x : frontiers_W) {
    const bool seen = std::any_of(views.begin(), views.end(),
                                  [&](const Pose4& q) { return seesPoint(q, x, sensor, map); });
    if (!seen) remaining.push_back(x);
  }
  return remaining;
}

StreamingSetCover::StreamingSetCover(int num_elements) {
  if (num_elements < 0) {
    throw std::invalid_argument(
        "StreamingSetCover: num_elements = " + std::to_string(num_elements) + " is negative");
  }
  owner_.assign(static_cast<std::size_t>(num_elements), -1);
  uncovered_ = num_elements;
}

bool StreamingSetCover::offer(const std::vector<int>& elements) {
  const int id = offers_++;
  int fresh = 0;
  std::map<int, int> hits;  // chosen set -> how many of its elements this one has
  for (int e : elements) {
    const int owner = owner_.at(static_cast<std::size_t>(e));
    if (owner < 0) {
      ++fresh;
    } else {
      ++hits[owner];
    }
  }
  int emptied = 0;
  for (const auto& [set, count] : hits) emptied += count == owned_.at(set) ? 1 : 0;
  if (fresh == 0 && emptied < 2) return false;
  for (int e : elements) {
    int& owner = owner_[static_cast<std::size_t>(e)];
    if (owner >= 0 && --owned_.at(owner) == 0) owned_.erase(owner);
    owner = id;
  }
  owned_[id] = static_cast<int>(elements.size());
  uncovered_ -= fresh;
  return true;
}

std::vector<int> StreamingSetCover::cover() const {
  std::vector<int> sets;
  for (const auto& [set, count] : owned_) sets.push_back(set);
  return sets;
}

std::vector<Pose4> primalSampleCover(const std::vector<Vec3>& frontiers_W,
                                     const std::vector<Pose4>& path,
                                     const PrimalSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Aabb& r_search_W, Rng& rng) {
  require(options.sample_distance_m >= 0 && std::isfinite(options.sample_distance_m),
          "PrimalSamplingOptions::sample_distance_m", options.sample_distance_m,
          "must be a non-negative finite length");
  require(options.max_samples >= 0, "PrimalSamplingOptions::max_samples", options.max_samples,
          "must be non-negative");
  require(options.facing_probability >= 0 && options.facing_probability <= 1,
          "PrimalSamplingOptions::facing_probability", options.facing_probability,
          "must lie in [0, 1]");
  if (path.empty()) throw std::invalid_argument("primalSampleCover: the path is empty");

  const std::vector<Segment> segments = pathSegments(path);
  const double reach_m =
      sensor.max_range_m + options.sample_distance_m + sensor.T_B_C.translation().norm();
  Targets targets = reachableTargets(frontiers_W, segments, reach_m);

  StreamingSetCover cover(static_cast<int>(targets.points_W.size()));
  std::vector<Pose4> offered;
  for (int draw = 0; draw < options.max_samples && cover.numUncovered() > 0; ++draw) {
    const Segment& segment = drawSegment(segments, targets.uncovered_near, rng);
    const Vec3 p_W = drawPosition(segment, options.sample_distance_m, rng);
    const Pose4 q{p_W, drawYaw(p_W, targets, cover, options.facing_probability, sensor, rng)};
    if (!r_search_W.contains(p_W) || !checker.isFree(q, UnknownPolicy::kBlocked)) continue;

    std::vector<int> sees;
    std::vector<int> fresh;
    for (std::size_t t = 0; t < targets.points_W.size(); ++t) {
      if (!seesPoint(q, targets.points_W[t], sensor, map)) continue;
      sees.push_back(static_cast<int>(t));
      if (!cover.covered(static_cast<int>(t))) fresh.push_back(static_cast<int>(t));
    }
    if (sees.empty()) continue;
    offered.push_back(q);
    if (!cover.offer(sees)) continue;
    for (int t : fresh) {
      for (int s : targets.near[t]) --targets.uncovered_near[s];
    }
  }
  std::vector<Pose4> views;
  for (int k : cover.cover()) views.push_back(offered[k]);
  return views;
}

}  // namespace surfscout
