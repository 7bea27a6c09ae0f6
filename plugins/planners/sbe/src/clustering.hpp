#pragma once
// Greedy clustering of the low-confidence surface points P_surf (Song & Jo
// 2018, IV.D step 1): each cluster becomes one inspection target, so the dual
// sampling and the surface tour work on a few dozen clusters instead of
// hundreds of points.
//
// Frames: W, metres, degrees where a name says _deg. Randomness: only from the
// Rng passed in, so a seed fixes every result.

#include <vector>

#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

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

}  // namespace surfscout
