#pragma once
// TsdfVolume: a truncated signed distance field on hashed voxel blocks
// (voxblox-style), integrated projectively from depth frames. The design and
// its defaults are explained in docs/surface-model.md.
//
// Grid: voxel g (integer triple) covers [g s, (g + 1) s) in W and has its
// centre at (g + 1/2) s; blocks hold 8 x 8 x 8 voxels, block b the voxels
// 8 b .. 8 b + 7. Only voxels whose centre lies in the box are ever updated.
//
// Thread safety: integrate() and clear() need exclusive access; the const
// methods may run concurrently with each other. Results never depend on the
// number of threads or their timing: every voxel's update is a function of the
// frame and the voxel alone, and outputs are assembled in block-index order.
//
// Sources: tsdf_volume.cpp (construction, lookup), tsdf_integration.cpp,
// tsdf_extraction.cpp, tsdf_mesh.cpp; tsdf_volume_internal.hpp holds their
// shared helpers.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout::tsdf {

struct TsdfConfig {
  double voxel_size_m = 0.03125;
  double truncation_m = 0.125;          // band in front of a measured surface
  double truncation_behind_m = 0.0625;  // band behind it
  double max_weight = 10.0;
  double max_integration_range_m = 8.0;
  int threads = 2;
};

/// A point of the integer lattice: the index of a block, or, where a variable
/// says so (g, voxel), of a voxel.
struct BlockIndex {
  int x = 0, y = 0, z = 0;
  friend bool operator==(const BlockIndex&, const BlockIndex&) = default;
  friend auto operator<=>(const BlockIndex&, const BlockIndex&) = default;
};

struct BlockIndexHash {
  std::size_t operator()(const BlockIndex& b) const {
    // The usual spatial-hash primes (Teschner et al. 2003), as in voxblox.
    return static_cast<std::size_t>(static_cast<std::uint32_t>(b.x) * 73856093u ^
                                    static_cast<std::uint32_t>(b.y) * 19349669u ^
                                    static_cast<std::uint32_t>(b.z) * 83492791u);
  }
};

struct Voxel {
  float distance = 0;  // m, along the viewing ray; > 0 in front of the surface
  float weight = 0;    // observations, capped at max_weight; 0 = never observed
};

inline constexpr int kBlockSide = 8;
inline constexpr int kBlockVoxels = kBlockSide * kBlockSide * kBlockSide;

struct Block {
  std::array<Voxel, kBlockVoxels> voxels{};  // x fastest, then y, then z
};

struct IntegrationStats {
  std::size_t blocks_touched = 0;  // blocks whose voxels were tested against the frame
  std::size_t voxels_updated = 0;  // voxels that received weight from the frame
};

class TsdfVolume {
 public:
  /// Throws std::invalid_argument when the box holds no voxel centre or lies
  /// beyond the lattice's integer range.
  TsdfVolume(const TsdfConfig& config, const Aabb& box_W);

  /// Fuses one frame by projective integration (tsdf_integration.cpp:
  /// touchedBlocks, VoxelProjector; docs/surface-model.md). Throws
  /// std::invalid_argument on a frame whose pixel count or focal lengths do
  /// not fit its intrinsics.
  IntegrationStats integrate(const DepthImage& frame);

  /// Zero crossings along voxel edges inside region_W, in block-index order.
  std::vector<SurfacePoint> extract(const Aabb& region_W) const;

  /// The zero level set inside region_W as a triangle mesh (marching
  /// tetrahedra), with each vertex's confidence in `confidences`.
  TriangleMesh mesh(const Aabb& region_W, std::vector<double>& confidences) const;

  /// Area of the zero crossings in the box, m^2: each crossing on an edge
  /// along axis a stands for s^2 / |n|_1 of a surface with unit normal n,
  /// which sums to the true area of a plane at any orientation. Blocks are
  /// recounted only where integrate() changed them since the last call
  /// (they and their 26 neighbours, whose crossings and normals read them).
  /// Thread safe with the other const methods.
  double surfaceAreaM2() const;

  void clear();
  std::size_t blockCount() const { return blocks_.size(); }
  const Aabb& box() const { return box_W_; }

 private:
  using BlockMap = std::unordered_map<BlockIndex, std::unique_ptr<Block>, BlockIndexHash>;

  /// nullptr when the voxel's block does not exist.
  const Voxel* voxel(const BlockIndex& g) const;
  /// TSDF gradient at voxel g, unnormalised, in distance per voxel: central
  /// differences, one-sided where a neighbour is unobserved, and a
  /// least-squares fit over the 3x3x3 neighbourhood where an axis has neither.
  Vec3 gradient(const BlockIndex& g) const;
  /// Appends the zero crossings on the +x, +y, +z edges of block b's voxels.
  void extractBlock(const BlockIndex& b, const Aabb& region_W,
                    std::vector<SurfacePoint>& out) const;
  /// Blocks whose voxels (widened by one voxel) can meet region_W, sorted.
  std::vector<BlockIndex> blocksNear(const Aabb& region_W) const;
  void markChanged(const BlockIndex& b);

  TsdfConfig config_;
  Aabb box_W_;
  BlockIndex box_lo_, box_hi_;  // inclusive voxel index range of the box
  BlockMap blocks_;

  // surfaceAreaM2()'s bookkeeping: per-block areas, and the blocks whose
  // area is stale. Guarded by area_mutex_: a const query updates them.
  using BlockSet = std::unordered_set<BlockIndex, BlockIndexHash>;
  mutable std::mutex area_mutex_;
  mutable BlockSet stale_area_;
  mutable std::unordered_map<BlockIndex, double, BlockIndexHash> block_area_m2_;
  mutable double area_m2_ = 0;
};

}  // namespace surfscout::tsdf
