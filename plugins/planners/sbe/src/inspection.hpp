#pragma once
// Building blocks of the local inspection path (Song & Jo 2018, IV.D,
// Algorithm 2), shared by the SBE and Online-INSP planners:
//   surface part   clusterSurfacePoints -> sampleCoverRegion (dual sampling)
//                  -> planSurfaceTour (GTSP)
//   frontier part  dropCoveredFrontiers -> primalSampleCover (streaming set
//                  cover) -> orderViews (TSP) -> shortenPath (Englot & Hover)
// Everything goes through the core interfaces (VolumetricMap,
// CollisionChecker, TourSolver, SensorModel); docs/inspection.md lists the
// parameters and the approximations.
//
// Frames: W, metres, radians unless a name says _deg. Randomness: only from
// the Rng passed in, so a seed fixes every result. Ownership: inputs are
// borrowed for the call, except PathCost, which borrows its map and checker
// for its lifetime. Thread safety: the free functions are reentrant as long
// as the map and checker are not written meanwhile; PathCost is not thread safe.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

// ---------------------------------------------------------------- visibility

/// True when the straight line from_W -> to_W crosses no occupied cell of the
/// map, marched at half the map resolution and stopping one cell short of
/// to_W (the target's own cell, and the one in front of a surface point, may
/// be occupied). Unknown cells do not block: the targets are often unobserved.
bool lineOfSightFree(const VolumetricMap& map, const Vec3& from_W, const Vec3& to_W);

/// True when target_W is inside the sensor frustum (SensorModel::inFrustum)
/// from configuration q and in line of sight from the camera.
bool seesPoint(const Pose4& q, const Vec3& target_W, const SensorModel& sensor,
               const VolumetricMap& map);

/// seesPoint for an oriented surface point: also the angle between normal_W
/// (unit) and the direction from the point to the camera is below
/// min_incidence_deg (θ_min-inc, measured from the camera, not the body).
bool seesSurfacePoint(const Pose4& q, const Vec3& p_W, const Vec3& normal_W,
                      double min_incidence_deg, const SensorModel& sensor,
                      const VolumetricMap& map);

/// The yaw at which a robot whose body sits at p_W sees target_W on the
/// vertical centre line of the image (camera-frame x = 0) and in front of the
/// camera (z > 0), with the camera mounted at sensor.T_B_C. nullopt when no
/// yaw achieves it (the target is right above or below, or inside the mount
/// offset). The target need not be inside the frustum.
std::optional<double> yawCentering(const Vec3& p_W, const Vec3& target_W,
                                   const SensorModel& sensor);

// ------------------------------------------------------- 1. greedy clusters

struct ClusteringOptions {
  double cluster_distance_m = 1.0;  // θ_clustdist: largest distance to the seed point
  double cluster_angle_deg = 30.0;  // θ_clustangle: normals differ from the seed's by less
  /// Clusters with fewer points are dropped ("tiny clusters"; the paper gives
  /// no number). 5 points at the Poisson analyzer's 0.2 m spacing is a patch
  /// of about 0.4 x 0.4 m.
  int min_cluster_size = 5;
};

struct SurfaceCluster {
  Vec3 p_W;                  // mean of the member points
  Vec3 normal_W;             // normalised mean of the member normals
  std::vector<int> members;  // indices into the clustered points, ascending
};

/// Greedy clustering of oriented points (IV.D step 1): take the unassigned
/// points in an order shuffled by `rng`; each still unassigned one seeds a
/// cluster that absorbs every unassigned point within cluster_distance_m of the
/// seed whose normal is less than cluster_angle_deg from the seed's (no
/// transitive growth). Every point ends in exactly one cluster; clusters below
/// min_cluster_size are then dropped. Normals must be unit (the SurfacePoint
/// contract). Neighbours come from a hash grid of cluster_distance_m cells.
/// O(n) expected for bounded density. Throws std::invalid_argument for options
/// out of range.
std::vector<SurfaceCluster> clusterSurfacePoints(const std::vector<SurfacePoint>& points,
                                                 const ClusteringOptions& options, Rng& rng);

/// Whether an oriented tentative surface point lies where the map knows there
/// is no surface: its own cell and the point half a cell behind it (against
/// the normal) are both free. A point on a real surface that sits on the
/// boundary of a free cell still has its occupied cell half a cell behind it;
/// a bulge of a hole-filling reconstruction into observed free space does not.
bool inKnownFreeSpace(const SurfacePoint& point, const VolumetricMap& map);

// ---------------------------------------------------------- 2. dual sampling

struct DualSamplingOptions {
  /// θ_min-inc: the angle between the cluster normal and the direction from
  /// the point to the camera must be below this.
  double min_incidence_deg = 60.0;
  int samples_per_cluster = 10;   // accepted samples wanted per cluster
  int max_attempts = 300;         // draws per cluster, accepted or not
  double max_detour_ratio = 1.5;  // |q_curr q| + |q q_goal| <= ratio * |q_curr q_goal|
  /// ... or <= |q_curr q_goal| + this, whichever is larger (0: the paper's
  /// bound alone, which leaves nothing when q_goal is near q_curr).
  double min_detour_allowance_m = 0.0;
};

/// The view of `cluster` with the body at p_W, when p_W is in its cover
/// region: the yaw is yawCentering's, and the configuration must lie in
/// r_search_W, meet the detour bound, see the point inside the frustum at an
/// incidence below min_incidence_deg (both measured from the camera, not the
/// body), be free (UnknownPolicy::kBlocked) and have a free line of sight.
/// nullopt when any check fails. The checks of sampleCoverRegion and of tour
/// refinement (planSurfaceTour with CoverConstraints). Options are not
/// validated here.
std::optional<Pose4> coverView(const Vec3& p_W, const SurfaceCluster& cluster,
                               const DualSamplingOptions& options, const VolumetricMap& map,
                               const CollisionChecker& checker, const SensorModel& sensor,
                               const Pose4& q_curr, const Pose4& q_goal, const Aabb& r_search_W);

/// Uniform samples of the cover region of `cluster` (IV.D step 2): body
/// positions drawn uniformly in volume in the cone of half-angle
/// min_incidence_deg about the cluster normal, between the sensor's min and
/// max range from the cluster point, each kept when coverView accepts it.
/// Stops at samples_per_cluster accepted or max_attempts draws. Empty when
/// nothing is feasible: the caller drops the cluster. Throws
/// std::invalid_argument for options out of range.
std::vector<Pose4> sampleCoverRegion(const SurfaceCluster& cluster,
                                     const DualSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Pose4& q_curr, const Pose4& q_goal,
                                     const Aabb& r_search_W, Rng& rng);

// ------------------------------------------------------------- path costs

struct PathCostOptions {
  /// The A* search is confined to the box around the two endpoints grown by
  /// this much on every side; when it finds nothing the margin doubles, up to
  /// max_search_margin_m (or until the box holds the whole map).
  double search_margin_m = 2.0;
  double max_search_margin_m = 16.0;
  /// Cells one A* search may expand before giving up (unreachable).
  std::size_t max_expansions = 300000;
};

/// Travel cost between configurations registered with addNode(): the straight
/// length when the segment is free (UnknownPolicy::kBlocked), otherwise the
/// length of a 26-connected A* path through known-free finest map cells
/// (free state and the checker's isFree with the robot's centre at the cell
/// centre, yaw 0), shortened by string pulling; every segment of a returned
/// path is verified with isSegmentFree. +infinity when no verified path is
/// found in the bounded search. Yaw does not add to the cost. Results are
/// cached per ordered pair (cost(i, j) and cost(j, i) are searched separately,
/// as the yaws along them differ) and cell tests across pairs.
///
/// Ownership: map and checker are borrowed and must outlive this object. The
/// caches assume the map does not change: build a new PathCost per planning
/// round. Not thread safe.
class PathCost {
 public:
  PathCost(const VolumetricMap& map, const CollisionChecker& checker,
           const PathCostOptions& options = {});

  const VolumetricMap& map() const { return map_; }
  const CollisionChecker& checker() const { return checker_; }

  /// Registers a configuration; returns its id (0, 1, 2, ... in call order).
  int addNode(const Pose4& q);
  int numNodes() const { return static_cast<int>(nodes_.size()); }
  const Pose4& node(int id) const;
  /// Metres from node `from` to node `to`; +infinity when unreachable.
  double cost(int from, int to);
  /// cost(from, to) if it has been computed already, else nullopt (no work).
  std::optional<double> cachedCost(int from, int to) const;
  /// The waypoints to fly from `from` to `to`, both included: {q_from, q_to}
  /// for a straight segment, with the A* corners between otherwise (they keep
  /// q_from's yaw; the last segment turns to q_to's). Consecutive waypoints are
  /// free straight segments. Empty when unreachable.
  std::vector<Pose4> path(int from, int to);

 private:
  struct Edge {
    double cost_m = 0;
    std::vector<Pose4> corners;  // A* corners between the endpoints; none when straight
  };
  using Key = Eigen::Vector3i;

  const Edge& edge(int from, int to);
  Edge search(const Pose4& a, const Pose4& b);
  /// One A* within the endpoints' box grown by margin_m; nullopt when it finds
  /// no cell path. `region_cells` gets the number of map cells searched over.
  std::optional<std::vector<Vec3>> searchCells(const Pose4& a, const Pose4& b, double margin_m,
                                               std::size_t& region_cells, bool& exhausted);
  bool cellFree(const Key& key, const Vec3& center_W);
  Key keyOf(const Vec3& p_W) const;

  const VolumetricMap& map_;
  const CollisionChecker& checker_;
  PathCostOptions options_;
  std::vector<Pose4> nodes_;
  std::unordered_map<std::uint64_t, Edge> edges_;
  std::unordered_map<std::uint64_t, bool> free_cells_;
  std::optional<Vec3> lattice_origin_W_;  // a cell centre: fixes the map's lattice
};

/// Cost used in tour problems for an unreachable pair, so that solvers work on
/// finite numbers; a tour that still needs such an edge is reported kInvalid.
inline constexpr double kUnreachableEdgeCostM = 1e6;

// ------------------------------------------------------------------ tours

struct InspectionTour {
  TourStatus status = TourStatus::kInvalid;
  std::string message;
  /// The path to fly: first q_curr, last q_goal, A* detours expanded, so
  /// consecutive waypoints are free straight segments. Empty when kInvalid.
  std::vector<Pose4> waypoints;
  /// The visited configurations in order, without q_curr and q_goal.
  std::vector<Pose4> views;
  /// views[k] is a configuration of input set view_sources[k] (a cluster's
  /// sample set for planSurfaceTour, a view for orderViews).
  std::vector<int> view_sources;
  /// Input sets left out because none of their configurations has a path from
  /// q_curr and a path to q_goal.
  std::vector<int> dropped;
  double cost_m = 0;  // length of `waypoints`
};

/// Solve-and-evaluate rounds of planSurfaceTour and orderViews at most.
inline constexpr int kMaxLazyTourRounds = 32;

/// IV.D step 3: the GTSP visiting one sample of each cluster's set, from
/// q_curr (fixed start) to q_goal (fixed end), costs from `path_cost` (which
/// gets every configuration as a node). The solver must accept clusters
/// (e.g. gtsp_two_opt).
///
/// Costs are evaluated lazily, because an A* per blocked pair of hundreds of
/// samples is far too slow: the solver sees the exact cost of pairs already
/// evaluated and the straight-line distance (a lower bound) for the others;
/// the legs of its tour are then evaluated exactly and the problem re-solved
/// until the tour's legs were all exact before solving (it is then as good as
/// a solve on the full matrix would find, since every other tour only looked
/// cheaper). A tour leg with no path makes its samples that cannot be reached
/// from q_curr or cannot reach q_goal leave the problem; a set left empty is
/// reported in `dropped`. At most kMaxLazyTourRounds rounds are solved, so
/// the result does not depend on the machine's speed; budget_s (wall clock)
/// is a safety limit on the whole call (solves and evaluations), and running
/// out of either returns the last tour, exactly costed, with kTimeout. Only
/// the wall-clock limit makes a result depend on the machine. kInvalid (with a message) when q_goal
/// is unreachable or the solver fails.
InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               TourSolver& solver, PathCost& path_cost, double budget_s);

/// What the views of planSurfaceTour's sample sets must satisfy, so that a
/// solver may move them (TourProblem::refinement, e.g. `nlopt_refined`): a
/// view of set k is any configuration coverView accepts for clusters[k] with
/// these options, the PathCost's map and checker, q_curr and q_goal.
struct CoverConstraints {
  std::vector<SurfaceCluster> clusters;  // one per sample set, in the same order
  DualSamplingOptions options;
  SensorModel sensor;
  Aabb r_search_W;
};

/// planSurfaceTour that lets the solver move the views within `constraints`.
/// Once the lazy rounds have settled the tour, the problem is solved once more
/// with a ViewRefinement: `place` is coverView for the node's cluster, `travel`
/// the straight length when isSegmentFree (UnknownPolicy::kBlocked), +infinity
/// otherwise. When the solver returns refined configurations, they become the
/// views; their legs are costed with path_cost (which gets them as nodes) and
/// the refined tour is kept only when every leg has a path and it is not
/// longer. A solver that does not refine gives the plain tour at the price of
/// that one more solve. Throws std::invalid_argument when constraints.clusters
/// and samples_per_cluster differ in size.
InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               const CoverConstraints& constraints, TourSolver& solver,
                               PathCost& path_cost, double budget_s);

/// IV.D step 5 ordering: the open TSP path through every view from q_curr to
/// q_goal (both fixed), costs from `path_cost`, evaluated lazily as in
/// planSurfaceTour; views with no path from q_curr or to q_goal are dropped.
/// A plain TSP, so any TourSolver works.
InspectionTour orderViews(const Pose4& q_curr, const Pose4& q_goal, const std::vector<Pose4>& views,
                          TourSolver& solver, PathCost& path_cost, double budget_s);

// ----------------------------------------------------------- frontier part

/// IV.D step 4: the frontier points not seen (seesPoint) from any of `views`.
std::vector<Vec3> dropCoveredFrontiers(const std::vector<Vec3>& frontiers_W,
                                       const std::vector<Pose4>& views, const SensorModel& sensor,
                                       const VolumetricMap& map);

/// The streaming set cover of primalSampleCover (Online-INSP), over elements
/// 0..n-1 and sets offered one at a time: every covered element has an owner,
/// the chosen set that covered it last. An offered set is chosen when it
/// covers an uncovered element, or when it covers every element owned by at
/// least two chosen sets (it replaces them with one); a chosen set takes
/// ownership of all its elements, and chosen sets left owning nothing drop out
/// of the cover. Not thread safe.
class StreamingSetCover {
 public:
  explicit StreamingSetCover(int num_elements);

  /// Offers the set `elements` (ids in [0, n), no repeats); true when chosen.
  /// Throws std::out_of_range for an unknown id.
  bool offer(const std::vector<int>& elements);
  bool covered(int element) const { return owner_.at(element) >= 0; }
  int numUncovered() const { return uncovered_; }
  /// The sets in the cover, as offer numbers (0 = the first offer), ascending.
  std::vector<int> cover() const;

 private:
  std::vector<int> owner_;    // per element: the offer number of its owner, -1 when uncovered
  std::map<int, int> owned_;  // per chosen set (offer number): elements it owns
  int offers_ = 0;
  int uncovered_ = 0;
};

struct PrimalSamplingOptions {
  double sample_distance_m = 1.5;  // d_sample: largest distance of a sample from the path
  int max_samples = 400;           // configurations drawn, feasible or not
  /// Chance that a sample's yaw centres the nearest uncovered frontier point
  /// (yawCentering) instead of being uniform.
  double facing_probability = 0.5;
};

/// IV.D step 5, primal sampling with a streaming set cover (Online-INSP):
/// draws configurations within sample_distance_m of `path` (a point uniform
/// along the path's length, plus an offset uniform in the ball of that
/// radius), keeps the free ones (UnknownPolicy::kBlocked) inside r_search_W,
/// and offers the frontier points each sees (seesPoint) to a StreamingSetCover.
/// The sampling domain shrinks as the cover grows: only path segments within
/// reach (max range + d_sample + camera offset) of a still-uncovered point are
/// sampled. Points out of reach of the whole path cannot be covered and are
/// ignored. Stops when every reachable point is covered or after max_samples
/// draws. Returns the chosen samples in the order they were chosen. `path`
/// must not be empty.
std::vector<Pose4> primalSampleCover(const std::vector<Vec3>& frontiers_W,
                                     const std::vector<Pose4>& path,
                                     const PrimalSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Aabb& r_search_W, Rng& rng);

/// Englot & Hover's shortening heuristic: with the first and last waypoints
/// fixed, for each waypoint i in turn take the farthest later waypoint j > i + 1
/// such that the straight segment i -> j is free (UnknownPolicy::kBlocked) and
/// the path without the waypoints between still satisfies `keeps_coverage`, and
/// cut them out (j = i + 2 drops one waypoint); repeat the pass until it
/// changes nothing. The length never grows and the result stays flyable when
/// the input was.
std::vector<Pose4> shortenPath(const std::vector<Pose4>& path,
                               const std::function<bool(const std::vector<Pose4>&)>& keeps_coverage,
                               const CollisionChecker& checker);

}  // namespace surfscout
