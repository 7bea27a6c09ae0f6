#pragma once
// The frontier part of the local inspection path (Song & Jo 2018, IV.D steps
// 4-5, after Online-INSP, Song & Jo 2017): the frontier points the surface
// views do not already see are covered by primal samples drawn near the
// surface path, chosen by a streaming set cover so that few views remain.
//
// Frames: W, metres. Randomness: only from the Rng passed in, so a seed fixes
// every result. Reentrant as long as the map and checker are not written
// meanwhile; StreamingSetCover is not thread safe.

#include <map>
#include <vector>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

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

}  // namespace surfscout
