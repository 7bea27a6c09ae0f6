#pragma once
// The referee's view of free space: the box V voxelised, every voxel the
// structure's surface touches marked as structure, and the rest split into
// the free space reachable from the start (what a perfect explorer could map)
// and pockets sealed off by the structure (enclosed, never counted as free).
// The stop criterion and the explored fraction are measured against it.

#include <cstdint>
#include <functional>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// A box, start or passage rule the free-space ground truth cannot be built
/// from; the message names the value and the rule. Reported as a scene error.
class GroundTruthError : public InputError {
 public:
  explicit GroundTruthError(const std::string& message) : InputError("scene error", message) {}
};

/// Voxel grid anchored at box_W.min; voxel (i, j, k) is the cube
/// box_W.min + [i, i+1) x [j, j+1) x [k, k+1) times resolution_m. Only whole
/// voxels inside box_W count: a partial last layer (thinner than one voxel,
/// when the box's size is not a multiple of the resolution) is left out, so
/// that every voxel centre lies in a map cell whose own centre is in the box.
/// (computeFreeSpace refuses a box thinner than one voxel.) Immutable once computed; safe
/// to read from several threads.
struct FreeSpaceGroundTruth {
  double resolution_m = 0;
  Aabb box_W;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  /// One flag per voxel, x fastest then y then z (index = i + dims.x * (j + dims.y * k)):
  /// 1 = free and 6-connected to the start voxel, 0 = structure or enclosed.
  std::vector<std::uint8_t> free;
  std::size_t free_count = 0;
  double free_volume_m3 = 0;       // free_count voxels
  double structure_volume_m3 = 0;  // voxels whose closed cube intersects a triangle
  double enclosed_volume_m3 = 0;   // non-structure voxels not reachable from the start
  /// Reachable voxels left out because the robot cannot get near them: they
  /// lie behind gaps narrower than min_passage_m (e.g. cracks into a closed
  /// hall). Not in free_count; 0 when min_passage_m is 0.
  double inaccessible_volume_m3 = 0;

  /// Index of the voxel holding p_W. Points outside the grid give an index
  /// outside [0, dims) on the offending axis (clamped to -1 or dims).
  Eigen::Vector3i voxelOf(const Vec3& p_W) const;
  /// Centre of voxel `index` in W (any index, inside the grid or not).
  Vec3 centerOf(const Eigen::Vector3i& index) const;
  /// True when p_W lies in a reachable free voxel; false outside the grid.
  bool isFree(const Vec3& p_W) const;
};

/// Voxels per axis of computeFreeSpace's grid (whole voxels, at least one),
/// as doubles so that a huge box can be rejected before any conversion.
Vec3 freeSpaceGridCells(const Aabb& box_W, double resolution_m);

/// An upper estimate of what the ground truth allocates: the free-space grid
/// of `box_W` at `resolution_m` (computeFreeSpace, its flood fills and the
/// observability pass) and the surface samples of `area_m2` at `spacing_m`
/// (sampleSurface and the coverage state), in bytes.
double groundTruthBytes(const Aabb& box_W, double resolution_m, double area_m2, double spacing_m);

/// Exact overlap test of a triangle and a closed box (separating axis theorem,
/// Akenine-Möller 2001): touching counts as overlapping.
bool triangleIntersectsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box);

/// Voxelises `box_W` at `resolution_m`, marks structure voxels (exact
/// triangle-cube overlap), and flood-fills (6-connected) the free space from
/// the voxel of `start_W`. Triangles outside the box are ignored.
///
/// With min_passage_m > 0, the free space is what a robot needing passages
/// that wide can get near: a voxel "fits" the robot when the cube of
/// (2r + 1)^3 voxels around it, r = floor((min_passage_m / resolution_m - 1)
/// / 2), holds no structure; the fitting voxels 6-connected to the start (or
/// to the fitting voxel nearest it) are flood-filled, and the free space is
/// every reachable voxel at most r + 1 steps from them. What lies behind a
/// narrower gap is inaccessible_volume_m3. 0 keeps the plain flood fill.
///
/// Throws SceneError when the resolution is not positive, the box is empty or
/// thinner than one voxel along some axis,
/// the grid would exceed 2^31 voxels, the start lies outside the box, the
/// start voxel is structure, or no voxel reachable from the start fits the
/// robot. Cost: O(voxels + surface area / resolution^2).
FreeSpaceGroundTruth computeFreeSpace(const TriangleMesh& mesh_W, const Aabb& box_W,
                                      const Vec3& start_W, double resolution_m,
                                      double min_passage_m = 0.0);

/// True when some free voxel lies on the grid's sides or top: the flood fill
/// reached the open space around the structure. False means the start was
/// inside a closed structure (a pocket the robot could never leave). The
/// bottom does not count: a structure may stand on the box's floor.
bool reachesBoxSidesOrTop(const FreeSpaceGroundTruth& free_space);

/// How many ground-truth free voxels have a centre that `is_known_free` calls
/// free (the explored fraction's numerator). Calls the predicate once per free
/// voxel, from the calling thread.
std::size_t countMappedFree(const FreeSpaceGroundTruth& ground_truth,
                            const std::function<bool(const Vec3&)>& is_known_free);

}  // namespace surfscout
