// TsdfVolume::integrate: projective integration of a depth frame in two
// steps, the blocks the frame can reach (touchedBlocks) and the update of
// their voxels (VoxelProjector). The method is explained in
// docs/surface-model.md.
#include "tsdf_volume.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include "tsdf_volume_internal.hpp"

namespace surfscout::tsdf {
namespace {

/// Marks pixels that do not take part in the frame (no return, beyond range).
constexpr float kInvalidDepth = -1.0f;
/// Steepest view of a surface that depth is interpolated across (PreparedFrame).
constexpr double kMaxSlopeIncidence_rad = 80.0 * std::numbers::pi / 180.0;
/// Voxels nearer than this to the camera plane are not projected.
constexpr float kMinProjectionDepth_m = 1e-3f;

/// Collects the blocks a frame touches, skipping most repeats with a small
/// direct-mapped cache (neighbouring pixels mostly name the same blocks).
class BlockCollector {
 public:
  BlockCollector() {
    constexpr int kNone = std::numeric_limits<int>::min();
    cache_.fill(BlockIndex{kNone, kNone, kNone});
  }
  void add(const BlockIndex& b) {
    BlockIndex& slot = cache_[BlockIndexHash{}(b) % cache_.size()];
    if (slot == b) return;
    slot = b;
    blocks_.insert(b);
  }
  const std::unordered_set<BlockIndex, BlockIndexHash>& blocks() const { return blocks_; }

 private:
  std::array<BlockIndex, 1024> cache_;
  std::unordered_set<BlockIndex, BlockIndexHash> blocks_;
};

/// A depth frame ready for projective integration: depths outside
/// (0, max_integration_range_m] marked invalid, inverse depths beside them,
/// camera constants in float.
class PreparedFrame {
 public:
  PreparedFrame(const DepthImage& frame, const TsdfConfig& config)
      : width(frame.intrinsics.width),
        height(frame.intrinsics.height),
        intrinsics(frame.intrinsics),
        fx(static_cast<float>(frame.intrinsics.fx)),
        fy(static_cast<float>(frame.intrinsics.fy)),
        cx(static_cast<float>(frame.intrinsics.cx)),
        cy(static_cast<float>(frame.intrinsics.cy)),
        tau(static_cast<float>(config.truncation_m)),
        tau_behind(static_cast<float>(config.truncation_behind_m)),
        // A plane seen at kMaxSlopeIncidence_rad changes depth by this much per
        // metre of depth between diagonal neighbours.
        depth_step_per_m_(static_cast<float>(std::sqrt(2.0) * std::tan(kMaxSlopeIncidence_rad) /
                                             std::min(frame.intrinsics.fx, frame.intrinsics.fy))),
        depth_(frame.depth_m.size()),
        inverse_depth_(frame.depth_m.size()),
        smooth_(frame.depth_m.size(), 0) {
    const auto max_range = static_cast<float>(config.max_integration_range_m);
    for (std::size_t i = 0; i < depth_.size(); ++i) {
      const float d = frame.depth_m[i];
      depth_[i] = (std::isfinite(d) && d > 0 && d <= max_range) ? d : kInvalidDepth;
      inverse_depth_[i] = 1.0f / depth_[i];
    }
    for (int v0 = 0; v0 + 1 < height; ++v0) {
      for (int u0 = 0; u0 + 1 < width; ++u0) {
        const std::size_t i00 = index(u0, v0), i01 = i00 + static_cast<std::size_t>(width);
        const float lo = std::min(std::min(depth_[i00], depth_[i00 + 1]),
                                  std::min(depth_[i01], depth_[i01 + 1]));
        const float hi = std::max(std::max(depth_[i00], depth_[i00 + 1]),
                                  std::max(depth_[i01], depth_[i01 + 1]));
        smooth_[i00] = lo != kInvalidDepth && hi - lo <= maxDepthStep(lo);
      }
    }
  }

  float at(int u, int v) const { return depth_[index(u, v)]; }

  /// Neighbouring pixels whose depths differ by more than a plane seen at
  /// kMaxSlopeIncidence_rad could produce (and by more than the truncation)
  /// straddle an occlusion boundary, across which depth is not interpolated.
  /// Closer than that a steep slope and an edge cannot be told apart locally,
  /// and treating the slope as an edge would turn it into steps.
  float maxDepthStep(float near_depth_m) const {
    return std::max(tau, depth_step_per_m_ * near_depth_m);
  }

  /// The depth seen at image point (uf, vf), with uf in [-0.5, width - 0.5)
  /// and vf likewise, or kInvalidDepth. Inside a 2x2 block of valid pixels of
  /// one surface (smooth_, decided once per frame rather than per voxel) it
  /// interpolates inverse depth bilinearly (exact on planes, whose inverse
  /// depth is affine in the image), elsewhere it takes the nearest pixel
  /// (occlusion boundaries, holes, the image border).
  float depthAt(float uf, float vf) const {
    // uf, vf >= -0.5, so truncating uf + 1 floors: cheaper than a call to
    // floorf, which baseline x86-64 (no SSE4.1 round) cannot inline.
    const int u0 = static_cast<int>(uf + 1.0f) - 1;
    const int v0 = static_cast<int>(vf + 1.0f) - 1;
    if (u0 >= 0 && v0 >= 0 && u0 + 1 < width && v0 + 1 < height) {
      const std::size_t i00 = index(u0, v0), i01 = i00 + static_cast<std::size_t>(width);
      if (smooth_[i00]) {
        const float fu = uf - static_cast<float>(u0), fv = vf - static_cast<float>(v0);
        const float inverse =
            (1 - fv) * ((1 - fu) * inverse_depth_[i00] + fu * inverse_depth_[i00 + 1]) +
            fv * ((1 - fu) * inverse_depth_[i01] + fu * inverse_depth_[i01 + 1]);
        return 1.0f / inverse;
      }
    }
    return at(static_cast<int>(uf + 0.5f), static_cast<int>(vf + 0.5f));
  }

  const int width, height;
  const CameraIntrinsics intrinsics;
  const float fx, fy, cx, cy;
  const float tau, tau_behind;

 private:
  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * width + u; }

  float depth_step_per_m_;
  std::vector<float> depth_, inverse_depth_;
  /// smooth_[index(u0, v0)]: pixels (u0..u0+1, v0..v0+1) are valid and of
  /// one surface, so depth is interpolated between them.
  std::vector<std::uint8_t> smooth_;
};

struct BlockRange {
  BlockIndex lo, hi;  // inclusive
};

/// Adds the blocks of `box` holding a voxel centre inside the camera-frame box
/// [min_C, max_C] to `collector` (a superset: the box's AABB in W is used).
void claim(const Vec3& min_C, const Vec3& max_C, const Transform& T_W_C,
           const Eigen::Matrix3d& abs_R_W_C, const BlockRange& box, double block_m, double margin_m,
           BlockCollector& collector) {
  const Vec3 center_W = T_W_C * (0.5 * (min_C + max_C));
  const Vec3 half_W = abs_R_W_C * (0.5 * (max_C - min_C)) + Vec3::Constant(margin_m);
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double lo_block = std::floor((center_W[a] - half_W[a]) / block_m);
    const double hi_block = std::floor((center_W[a] + half_W[a]) / block_m);
    // Compared as doubles first: a far frame's blocks may exceed int.
    if (hi_block < component(box.lo, a) || lo_block > component(box.hi, a)) return;
    lo[a] = static_cast<int>(std::max(lo_block, static_cast<double>(component(box.lo, a))));
    hi[a] = static_cast<int>(std::min(hi_block, static_cast<double>(component(box.hi, a))));
  }
  for (int bz = lo[2]; bz <= hi[2]; ++bz) {
    for (int by = lo[1]; by <= hi[1]; ++by) {
      for (int bx = lo[0]; bx <= hi[0]; ++bx) collector.add({bx, by, bz});
    }
  }
}

/// The camera-frame box holding the voxel centres that project within one
/// pixel of pixels [u0, u1] x [v0, v1] at depths z0 .. z1.
void pixelFrustum(const CameraIntrinsics& k, int u0, int u1, int v0, int v1, double z0, double z1,
                  Vec3& min_C, Vec3& max_C) {
  const double ax0 = (u0 - 1 - k.cx) / k.fx, ax1 = (u1 + 1 - k.cx) / k.fx;
  const double ay0 = (v0 - 1 - k.cy) / k.fy, ay1 = (v1 + 1 - k.cy) / k.fy;
  min_C = Vec3(std::min(ax0 * z0, ax0 * z1), std::min(ay0 * z0, ay0 * z1), z0);
  max_C = Vec3(std::max(ax1 * z0, ax1 * z1), std::max(ay1 * z0, ay1 * z1), z1);
}

/// Step 1 of integration, sorted: every block that may hold a voxel whose
/// projective distance lies within [-truncation_behind, truncation]. A voxel
/// projecting to (u', v') reads the pixels within one pixel of it and lies
/// within the band (in z, a bound on the distance along the ray) around a
/// depth among them. So each pixel claims the part of its frustum within +-1
/// pixel between the least and greatest depth of its 3x3 neighbourhood (same
/// surface only), widened by the band; a tile of kTile x kTile pixels whose
/// depths (border included) span less than a block claims the union at once.
std::vector<BlockIndex> touchedBlocks(const PreparedFrame& f, const Transform& T_W_C,
                                      const BlockRange& box, double voxel_m, int threads) {
  constexpr int kTile = 4;
  const Eigen::Matrix3d abs_R_W_C = T_W_C.linear().cwiseAbs();
  const double block_m = kBlockSide * voxel_m;
  const double margin_m = 1e-3 * voxel_m;  // float rounding in the projection
  const int tile_rows = (f.height + kTile - 1) / kTile;
  std::vector<BlockCollector> collectors(static_cast<std::size_t>(std::max(threads, 1)));
  parallelChunks(
      static_cast<std::size_t>(tile_rows), 2, threads,
      [&](std::size_t worker, std::size_t row_begin, std::size_t row_end) {
        BlockCollector& collector = collectors[worker];
        Vec3 min_C, max_C;
        for (int v0 = static_cast<int>(row_begin) * kTile;
             v0 < std::min(f.height, static_cast<int>(row_end) * kTile); v0 += kTile) {
          const int v1 = std::min(v0 + kTile, f.height) - 1;
          for (int u0 = 0; u0 < f.width; u0 += kTile) {
            const int u1 = std::min(u0 + kTile, f.width) - 1;
            float lo = std::numeric_limits<float>::infinity(), hi = 0;
            bool any = false;
            for (int v = std::max(v0 - 1, 0); v <= std::min(v1 + 1, f.height - 1); ++v) {
              for (int u = std::max(u0 - 1, 0); u <= std::min(u1 + 1, f.width - 1); ++u) {
                const float d = f.at(u, v);
                if (d == kInvalidDepth) continue;
                lo = std::min(lo, d);
                hi = std::max(hi, d);
                any = any || (u >= u0 && u <= u1 && v >= v0 && v <= v1);
              }
            }
            if (!any) continue;
            if (hi - lo < block_m) {
              pixelFrustum(f.intrinsics, u0, u1, v0, v1,
                           std::max(double{lo} - f.tau, double{kMinProjectionDepth_m}),
                           double{hi} + f.tau_behind, min_C, max_C);
              claim(min_C, max_C, T_W_C, abs_R_W_C, box, block_m, margin_m, collector);
              continue;
            }
            for (int v = v0; v <= v1; ++v) {
              for (int u = u0; u <= u1; ++u) {
                const float d = f.at(u, v);
                if (d == kInvalidDepth) continue;
                float near = d, far = d;
                for (int nv = std::max(v - 1, 0); nv <= std::min(v + 1, f.height - 1); ++nv) {
                  for (int nu = std::max(u - 1, 0); nu <= std::min(u + 1, f.width - 1); ++nu) {
                    const float n = f.at(nu, nv);
                    if (n == kInvalidDepth || std::abs(n - d) > f.maxDepthStep(std::min(n, d))) {
                      continue;
                    }
                    near = std::min(near, n);
                    far = std::max(far, n);
                  }
                }
                pixelFrustum(f.intrinsics, u, u, v, v,
                             std::max(double{near} - f.tau, double{kMinProjectionDepth_m}),
                             double{far} + f.tau_behind, min_C, max_C);
                claim(min_C, max_C, T_W_C, abs_R_W_C, box, block_m, margin_m, collector);
              }
            }
          }
        }
      });
  std::vector<BlockIndex> touched;
  for (const BlockCollector& c : collectors) {
    touched.insert(touched.end(), c.blocks().begin(), c.blocks().end());
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  return touched;
}

/// Step 2 of integration: the projective update of one block's voxels (those
/// in the box). A voxel's signed distance is the depth seen at its projection
/// minus its own depth, scaled to the distance along the ray through it;
/// voxels more than truncation_behind behind the surface are left alone,
/// distances beyond +truncation are clamped to it (free space carves), and
/// each updated voxel's running weighted average gets weight 1.
class VoxelProjector {
 public:
  VoxelProjector(const PreparedFrame& frame, const Transform& T_C_W, const TsdfConfig& config,
                 const BlockIndex& box_lo, const BlockIndex& box_hi)
      : frame_(frame),
        T_C_W_(T_C_W),
        voxel_m_(config.voxel_size_m),
        max_weight_(static_cast<float>(config.max_weight)),
        box_lo_(box_lo),
        box_hi_(box_hi) {
    const Eigen::Matrix3f R_C_W = T_C_W.linear().cast<float>();
    const auto s = static_cast<float>(voxel_m_);
    step_x_ = R_C_W.col(0) * s;
    step_y_ = R_C_W.col(1) * s;
    step_z_ = R_C_W.col(2) * s;
  }

  /// Returns the number of voxels updated.
  std::size_t integrate(const BlockIndex& b, Block& block) const {
    const BlockIndex g0{kBlockSide * b.x, kBlockSide * b.y, kBlockSide * b.z};
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, component(box_lo_, a) - component(g0, a));
      hi[a] = std::min(kBlockSide - 1, component(box_hi_, a) - component(g0, a));
    }
    const Vec3 origin_W = (Vec3(g0.x, g0.y, g0.z) + Vec3::Constant(0.5)) * voxel_m_;
    const Eigen::Vector3f origin_C = (T_C_W_ * origin_W).cast<float>();
    std::size_t count = 0;
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const Eigen::Vector3f row_C =
            origin_C + static_cast<float>(z) * step_z_ + static_cast<float>(y) * step_y_;
        count += integrateRow(projectRow(row_C), lo[0], hi[0], &block.voxels[linearIndex(0, y, z)]);
      }
    }
    return count;
  }

 private:
  /// The camera-frame depth, image point and ray length of the voxels of one
  /// block row (x = 0 .. kBlockSide - 1).
  struct RowProjection {
    std::array<float, kBlockSide> z, u, v, norm, inv_z;
  };

  /// Straight-line arithmetic over the whole row, so that the compiler
  /// vectorises it (the divisions and square roots are most of a voxel's
  /// cost); the same operations in the same order as one voxel at a time,
  /// so the result is the same to the bit.
  RowProjection projectRow(const Eigen::Vector3f& row_C) const {
    RowProjection r;
    // Unrolled, a loop of kBlockSide would reach the vectoriser as straight
    // code, of which it packs only part.
#pragma GCC unroll 1
    for (int x = 0; x < kBlockSide; ++x) {
      const float fx_index = static_cast<float>(x);
      const float px = row_C.x() + fx_index * step_x_.x();
      const float py = row_C.y() + fx_index * step_x_.y();
      const float pz = row_C.z() + fx_index * step_x_.z();
      const float inv_z = 1.0f / pz;
      r.z[x] = pz;
      r.inv_z[x] = inv_z;
      r.u[x] = frame_.fx * px * inv_z + frame_.cx;
      r.v[x] = frame_.fy * py * inv_z + frame_.cy;
      r.norm[x] = std::sqrt(px * px + (py * py + pz * pz));  // Eigen's norm() sums so
    }
    return r;
  }

  /// Updates voxels x_lo .. x_hi of a row starting at `row`; returns how many.
  /// The depth lookups are gathers, one voxel at a time; the update after
  /// them is straight-line again (a voxel left alone is written back as it
  /// was), so that it vectorises like projectRow.
  std::size_t integrateRow(const RowProjection& r, int x_lo, int x_hi, Voxel* row) const {
    const float u_end = static_cast<float>(frame_.width) - 0.5f;
    const float v_end = static_cast<float>(frame_.height) - 0.5f;
    std::array<float, kBlockSide> measured;
    measured.fill(kInvalidDepth);
    for (int x = x_lo; x <= x_hi; ++x) {
      const float uf = r.u[x], vf = r.v[x];
      if (r.z[x] > kMinProjectionDepth_m && uf >= -0.5f && uf < u_end && vf >= -0.5f &&
          vf < v_end) {
        measured[x] = frame_.depthAt(uf, vf);
      }
    }
    int count = 0;
#pragma GCC unroll 1  // as in projectRow
    for (int x = 0; x < kBlockSide; ++x) {
      const float sdf = (measured[x] - r.z[x]) * r.norm[x] * r.inv_z[x];
      // Not where nothing was measured, nor hidden behind the surface (a
      // measured voxel lies in front of the camera, so its sdf is a number).
      const bool update = (measured[x] != kInvalidDepth) & (sdf >= -frame_.tau_behind);
      const float clamped = std::min(sdf, frame_.tau);
      const float d = row[x].distance, w = row[x].weight;
      const float new_d = (d * w + clamped) / (w + 1.0f);
      const float new_w = std::min(w + 1.0f, max_weight_);
      row[x].distance = update ? new_d : d;
      row[x].weight = update ? new_w : w;
      count += update ? 1 : 0;
    }
    return static_cast<std::size_t>(count);
  }

  const PreparedFrame& frame_;  // not owned; outlives this
  Transform T_C_W_;
  double voxel_m_;
  float max_weight_;
  BlockIndex box_lo_, box_hi_;
  Eigen::Vector3f step_x_, step_y_, step_z_;  // one voxel along x, y, z of W, in C
};

}  // namespace

IntegrationStats TsdfVolume::integrate(const DepthImage& frame) {
  const CameraIntrinsics& k = frame.intrinsics;
  const std::size_t pixels = static_cast<std::size_t>(std::max(k.width, 0)) *
                             static_cast<std::size_t>(std::max(k.height, 0));
  if (k.width <= 0 || k.height <= 0 || frame.depth_m.size() != pixels || !(k.fx > 0) ||
      !(k.fy > 0)) {
    throw std::invalid_argument(
        "TsdfSurfaceModel::integrate(): frame at t = " + std::to_string(frame.stamp_s) +
        " s holds " + std::to_string(frame.depth_m.size()) + " depths for a " +
        std::to_string(k.width) + "x" + std::to_string(k.height) +
        " image with fx = " + std::to_string(k.fx) + ", fy = " + std::to_string(k.fy));
  }
  const PreparedFrame prepared(frame, config_);
  const BlockRange box_blocks{blockOf(box_lo_), blockOf(box_hi_)};
  const std::vector<BlockIndex> touched =
      touchedBlocks(prepared, frame.T_W_C, box_blocks, config_.voxel_size_m, config_.threads);

  std::vector<Block*> targets(touched.size(), nullptr);  // nullptr: not allocated yet
  for (std::size_t i = 0; i < touched.size(); ++i) {
    const auto it = blocks_.find(touched[i]);
    if (it != blocks_.end()) targets[i] = it->second.get();
  }
  // Step 1 over-approximates, so a block is allocated only once a voxel of it
  // has been updated: new blocks are integrated into a per-worker scratch block.
  const VoxelProjector projector(prepared, frame.T_W_C.inverse(), config_, box_lo_, box_hi_);
  std::vector<std::unique_ptr<Block>> fresh(touched.size());
  std::vector<std::size_t> updated(touched.size(), 0);
  std::vector<Block> scratch(static_cast<std::size_t>(std::max(config_.threads, 1)));
  parallelChunks(touched.size(), 16, config_.threads,
                 [&](std::size_t worker, std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) {
                     if (targets[i]) {
                       updated[i] = projector.integrate(touched[i], *targets[i]);
                       continue;
                     }
                     Block& block = scratch[worker];
                     block.voxels.fill(Voxel{});
                     updated[i] = projector.integrate(touched[i], block);
                     if (updated[i] > 0) fresh[i] = std::make_unique<Block>(block);
                   }
                 });

  IntegrationStats stats;
  stats.blocks_touched = touched.size();
  for (std::size_t i = 0; i < touched.size(); ++i) {
    stats.voxels_updated += updated[i];
    if (fresh[i]) blocks_.emplace(touched[i], std::move(fresh[i]));
    if (updated[i] > 0) markChanged(touched[i]);
  }
  return stats;
}

}  // namespace surfscout::tsdf
