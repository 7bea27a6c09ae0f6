#include "tsdf_volume.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <unordered_set>

namespace surfscout::tsdf {
namespace {

/// Marks pixels that do not take part in the frame (no return, beyond range).
constexpr float kInvalidDepth = -1.0f;
/// Steepest view of a surface that depth is interpolated across (PreparedFrame).
constexpr double kMaxSlopeIncidence_rad = 80.0 * std::numbers::pi / 180.0;
/// Voxels nearer than this to the camera plane are not projected.
constexpr float kMinProjectionDepth_m = 1e-3f;

// Arithmetic shift and mask give floor division and its remainder for negative
// indices too (C++20 defines >> on negative ints as arithmetic).
int blockOf(int g) { return g >> 3; }
int localOf(int g) { return g & (kBlockSide - 1); }
int linearIndex(int x, int y, int z) { return x + kBlockSide * (y + kBlockSide * z); }

BlockIndex blockOf(const BlockIndex& g) { return {blockOf(g.x), blockOf(g.y), blockOf(g.z)}; }
BlockIndex shifted(const BlockIndex& g, int axis, int step) {
  BlockIndex r = g;
  (axis == 0 ? r.x : axis == 1 ? r.y : r.z) += step;
  return r;
}
int component(const BlockIndex& g, int axis) { return axis == 0 ? g.x : axis == 1 ? g.y : g.z; }

std::string describe(const Aabb& box) {
  std::ostringstream out;
  out << "[" << box.min.transpose() << "] .. [" << box.max.transpose() << "]";
  return out.str();
}

/// Runs body(worker, begin, end) over [0, n) in chunks of `chunk` items, handed
/// to up to `threads` workers (the calling thread is worker 0) as they become
/// free. Which worker gets which chunk depends on timing, so bodies must write
/// only to per-item or per-worker outputs. Rethrows a worker's exception.
template <class Body>
void parallelChunks(std::size_t n, std::size_t chunk, int threads, const Body& body) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const auto wanted = static_cast<std::size_t>(std::max(threads, 1));
  const std::size_t workers = std::min(wanted, chunks);
  if (workers <= 1) {
    if (n > 0) body(std::size_t{0}, std::size_t{0}, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](std::size_t worker) {
    try {
      for (std::size_t c = next++; c < chunks; c = next++) {
        body(worker, c * chunk, std::min(n, (c + 1) * chunk));
      }
    } catch (...) {
      errors[worker] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(run, w);
    } catch (const std::system_error&) {
      break;  // no thread to be had: the workers already running take over its chunks
    }
  }
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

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

bool observed(const Voxel& v, float truncation_m) {
  // Voxels holding the clamp value +truncation were only ever seen far in front
  // of a surface: the surface's position is not known from them.
  return v.weight > 0 && std::abs(v.distance) < truncation_m;
}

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
        inverse_depth_(frame.depth_m.size()) {
    const auto max_range = static_cast<float>(config.max_integration_range_m);
    for (std::size_t i = 0; i < depth_.size(); ++i) {
      const float d = frame.depth_m[i];
      depth_[i] = (std::isfinite(d) && d > 0 && d <= max_range) ? d : kInvalidDepth;
      inverse_depth_[i] = 1.0f / depth_[i];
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
  /// one surface it interpolates inverse depth bilinearly (exact on planes,
  /// whose inverse depth is affine in the image), elsewhere it takes the
  /// nearest pixel (occlusion boundaries, holes, the image border).
  float depthAt(float uf, float vf) const {
    // uf, vf >= -0.5, so truncating uf + 1 floors: cheaper than a call to
    // floorf, which baseline x86-64 (no SSE4.1 round) cannot inline.
    const int u0 = static_cast<int>(uf + 1.0f) - 1;
    const int v0 = static_cast<int>(vf + 1.0f) - 1;
    if (u0 >= 0 && v0 >= 0 && u0 + 1 < width && v0 + 1 < height) {
      const std::size_t i00 = index(u0, v0), i01 = i00 + static_cast<std::size_t>(width);
      const float lo =
          std::min(std::min(depth_[i00], depth_[i00 + 1]), std::min(depth_[i01], depth_[i01 + 1]));
      const float hi =
          std::max(std::max(depth_[i00], depth_[i00 + 1]), std::max(depth_[i01], depth_[i01 + 1]));
      if (lo != kInvalidDepth && hi - lo <= maxDepthStep(lo)) {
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
    const float u_end = static_cast<float>(frame_.width) - 0.5f;
    const float v_end = static_cast<float>(frame_.height) - 0.5f;
    std::size_t count = 0;
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const Eigen::Vector3f row_C =
            origin_C + static_cast<float>(z) * step_z_ + static_cast<float>(y) * step_y_;
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const Eigen::Vector3f p_C = row_C + static_cast<float>(x) * step_x_;
          if (!(p_C.z() > kMinProjectionDepth_m)) continue;
          const float inv_z = 1.0f / p_C.z();
          const float uf = frame_.fx * p_C.x() * inv_z + frame_.cx;
          const float vf = frame_.fy * p_C.y() * inv_z + frame_.cy;
          if (!(uf >= -0.5f && uf < u_end && vf >= -0.5f && vf < v_end)) continue;
          const float measured = frame_.depthAt(uf, vf);
          if (measured == kInvalidDepth) continue;
          float sdf = (measured - p_C.z()) * p_C.norm() * inv_z;
          if (sdf < -frame_.tau_behind) continue;  // hidden behind the surface
          sdf = std::min(sdf, frame_.tau);
          Voxel& voxel = block.voxels[linearIndex(x, y, z)];
          voxel.distance = (voxel.distance * voxel.weight + sdf) / (voxel.weight + 1.0f);
          voxel.weight = std::min(voxel.weight + 1.0f, max_weight_);
          ++count;
        }
      }
    }
    return count;
  }

 private:
  const PreparedFrame& frame_;  // not owned; outlives this
  Transform T_C_W_;
  double voxel_m_;
  float max_weight_;
  BlockIndex box_lo_, box_hi_;
  Eigen::Vector3f step_x_, step_y_, step_z_;  // one voxel along x, y, z of W, in C
};

}  // namespace

TsdfVolume::TsdfVolume(const TsdfConfig& config, const Aabb& box_W)
    : config_(config), box_W_(box_W) {
  const double s = config_.voxel_size_m;
  // Lattice indices must stay far from int overflow, block arithmetic included.
  constexpr double kMaxIndex = 1 << 28;
  if (box_W.empty() || !box_W.min.allFinite() || !box_W.max.allFinite() ||
      (box_W.min.array().abs() / s).maxCoeff() > kMaxIndex ||
      (box_W.max.array().abs() / s).maxCoeff() > kMaxIndex) {
    throw std::invalid_argument("TsdfSurfaceModel::setup(): box " + describe(box_W) +
                                " is empty or exceeds the voxel lattice's range at " +
                                std::to_string(s) + " m voxels");
  }
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::ceil(box_W.min[a] / s - 0.5));
    hi[a] = static_cast<int>(std::floor(box_W.max[a] / s - 0.5));
    if (hi[a] < lo[a]) {
      throw std::invalid_argument(
          "TsdfSurfaceModel::setup(): box " + describe(box_W) +
          " contains no voxel centre at voxel_size_m = " + std::to_string(s));
    }
  }
  box_lo_ = {lo[0], lo[1], lo[2]};
  box_hi_ = {hi[0], hi[1], hi[2]};
}

const Voxel* TsdfVolume::voxel(const BlockIndex& g) const {
  const auto it = blocks_.find(blockOf(g));
  if (it == blocks_.end()) return nullptr;
  return &it->second->voxels[linearIndex(localOf(g.x), localOf(g.y), localOf(g.z))];
}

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
  }
  return stats;
}

std::vector<BlockIndex> TsdfVolume::blocksNear(const Aabb& region_W) const {
  std::vector<BlockIndex> near;
  if (region_W.empty()) return near;
  const double s = config_.voxel_size_m;
  const Vec3 lo_W = region_W.min - Vec3::Constant(s);
  const Vec3 hi_W = region_W.max + Vec3::Constant(s);
  for (const auto& [b, block] : blocks_) {
    const Vec3 first_W = (Vec3(b.x, b.y, b.z) * kBlockSide + Vec3::Constant(0.5)) * s;
    const Vec3 last_W = first_W + Vec3::Constant((kBlockSide - 1) * s);
    if ((last_W.array() >= lo_W.array()).all() && (first_W.array() <= hi_W.array()).all()) {
      near.push_back(b);
    }
  }
  std::sort(near.begin(), near.end());
  return near;
}

Vec3 TsdfVolume::gradient(const BlockIndex& g) const {
  const Voxel* center = voxel(g);
  Vec3 grad = Vec3::Zero();
  bool complete = true;
  for (int a = 0; a < 3; ++a) {
    const Voxel* plus = voxel(shifted(g, a, 1));
    const Voxel* minus = voxel(shifted(g, a, -1));
    const bool has_plus = plus && plus->weight > 0;
    const bool has_minus = minus && minus->weight > 0;
    if (has_plus && has_minus) {
      grad[a] = 0.5 * (plus->distance - minus->distance);
    } else if (has_plus && center) {
      grad[a] = plus->distance - center->distance;
    } else if (has_minus && center) {
      grad[a] = center->distance - minus->distance;
    } else {
      complete = false;
    }
  }
  if (complete) return grad;
  // An axis without observed neighbours (the edge of what was seen, often at
  // grazing incidence): fit d = c + grad . x to the observed voxels around g.
  Eigen::Matrix4d normal_matrix = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  const auto tau = static_cast<float>(config_.truncation_m);
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Voxel* v = voxel(BlockIndex{g.x + dx, g.y + dy, g.z + dz});
        if (!v || !observed(*v, tau)) continue;
        const Eigen::Vector4d row(1.0, dx, dy, dz);
        normal_matrix += row * row.transpose();
        rhs += row * double{v->distance};
      }
    }
  }
  const Eigen::LDLT<Eigen::Matrix4d> fit(normal_matrix);
  if (fit.info() != Eigen::Success || fit.rcond() < 1e-6) return grad;
  return fit.solve(rhs).tail<3>();
}

void TsdfVolume::extractBlock(const BlockIndex& b, const Aabb& region_W,
                              std::vector<SurfacePoint>& out) const {
  const Block& block = *blocks_.at(b);
  const double s = config_.voxel_size_m;
  const auto tau = static_cast<float>(config_.truncation_m);
  for (int z = 0; z < kBlockSide; ++z) {
    for (int y = 0; y < kBlockSide; ++y) {
      for (int x = 0; x < kBlockSide; ++x) {
        const Voxel& v0 = block.voxels[linearIndex(x, y, z)];
        if (!observed(v0, tau)) continue;
        const BlockIndex g{kBlockSide * b.x + x, kBlockSide * b.y + y, kBlockSide * b.z + z};
        const int local[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          const BlockIndex g1 = shifted(g, a, 1);
          const Voxel* v1 =
              local[a] + 1 < kBlockSide
                  ? &block.voxels[linearIndex(localOf(g1.x), localOf(g1.y), localOf(g1.z))]
                  : voxel(g1);
          if (!v1 || !observed(*v1, tau)) continue;
          if ((v0.distance < 0) == (v1->distance < 0)) continue;
          const double t = double{v0.distance} / (double{v0.distance} - double{v1->distance});
          Vec3 p_W = (Vec3(g.x, g.y, g.z) + Vec3::Constant(0.5)) * s;
          p_W[a] += t * s;
          if (!region_W.contains(p_W)) continue;
          Vec3 normal = (1 - t) * gradient(g) + t * gradient(g1);
          if (normal.norm() > 1e-12) {
            normal.normalize();
          } else {
            // A flat neighbourhood (sparse observations): the edge's own direction.
            normal = Vec3::Unit(a) * (v0.distance < 0 ? 1.0 : -1.0);
          }
          const double weight = v0.weight + t * (v1->weight - v0.weight);
          out.push_back(
              SurfacePoint{p_W, normal, std::clamp(weight / config_.max_weight, 0.0, 1.0)});
        }
      }
    }
  }
}

std::vector<SurfacePoint> TsdfVolume::extract(const Aabb& region_W) const {
  const std::vector<BlockIndex> near = blocksNear(region_W);
  std::vector<std::vector<SurfacePoint>> per_block(near.size());
  parallelChunks(near.size(), 32, config_.threads,
                 [&](std::size_t, std::size_t begin, std::size_t end) {
                   for (std::size_t i = begin; i < end; ++i) {
                     extractBlock(near[i], region_W, per_block[i]);
                   }
                 });
  std::size_t total = 0;
  for (const auto& block_points : per_block) total += block_points.size();
  std::vector<SurfacePoint> points;
  points.reserve(total);
  for (const auto& block_points : per_block) {
    points.insert(points.end(), block_points.begin(), block_points.end());
  }
  return points;
}

namespace {

/// The edge of the voxel lattice between two voxels, as the key of the mesh
/// vertex on it.
struct Edge {
  BlockIndex a, b;  // a < b
  friend bool operator==(const Edge&, const Edge&) = default;
};

struct EdgeHash {
  std::size_t operator()(const Edge& e) const {
    const BlockIndexHash h;
    return h(e.a) * 31u + h(e.b);
  }
};

/// The six tetrahedra of the Kuhn triangulation of a cube, by corner number
/// (bit 0 = +x, bit 1 = +y, bit 2 = +z): each follows one monotone path from
/// corner 0 to corner 7. Neighbouring cubes split their shared face along the
/// same diagonal, so the surface has no cracks.
constexpr int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                   {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

}  // namespace

TriangleMesh TsdfVolume::mesh(const Aabb& region_W, std::vector<double>& confidences) const {
  TriangleMesh mesh;
  confidences.clear();
  const double s = config_.voxel_size_m;
  const auto tau = static_cast<float>(config_.truncation_m);
  std::unordered_map<Edge, int, EdgeHash> vertex_of;

  struct Corner {
    BlockIndex g;
    Vec3 p_W;
    float distance;
    float weight;
  };
  const auto vertexOn = [&](const Corner& a, const Corner& b) {
    const Edge edge = a.g < b.g ? Edge{a.g, b.g} : Edge{b.g, a.g};
    const auto [it, inserted] = vertex_of.try_emplace(edge, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      const double t = double{a.distance} / (double{a.distance} - double{b.distance});
      mesh.vertices.push_back((a.p_W + t * (b.p_W - a.p_W)).cast<float>());
      const double weight = a.weight + t * (b.weight - a.weight);
      confidences.push_back(std::clamp(weight / config_.max_weight, 0.0, 1.0));
    }
    return it->second;
  };
  // Counter-clockwise seen from the free side: the right-hand normal points
  // from the negative (inside) corners towards the positive ones.
  const auto addTriangle = [&](int i0, int i1, int i2, const Vec3& towards_free) {
    const Vec3 p0 = mesh.vertices[i0].cast<double>();
    const Vec3 n =
        (mesh.vertices[i1].cast<double>() - p0).cross(mesh.vertices[i2].cast<double>() - p0);
    if (n.dot(towards_free) < 0) std::swap(i1, i2);
    mesh.triangles.emplace_back(i0, i1, i2);
  };

  for (const BlockIndex& b : blocksNear(region_W)) {
    for (int z = 0; z < kBlockSide; ++z) {
      for (int y = 0; y < kBlockSide; ++y) {
        for (int x = 0; x < kBlockSide; ++x) {
          const BlockIndex g{kBlockSide * b.x + x, kBlockSide * b.y + y, kBlockSide * b.z + z};
          const Vec3 cube_center_W = (Vec3(g.x, g.y, g.z) + Vec3::Constant(1.0)) * s;
          if (!region_W.contains(cube_center_W)) continue;
          std::array<Corner, 8> corners;
          bool complete = true;
          int negatives = 0;
          for (int c = 0; c < 8 && complete; ++c) {
            const BlockIndex gc{g.x + (c & 1), g.y + ((c >> 1) & 1), g.z + ((c >> 2) & 1)};
            const Voxel* v = voxel(gc);
            complete = v && observed(*v, tau);
            if (!complete) break;
            corners[c] = Corner{gc, (Vec3(gc.x, gc.y, gc.z) + Vec3::Constant(0.5)) * s, v->distance,
                                v->weight};
            negatives += v->distance < 0;
          }
          if (!complete || negatives == 0 || negatives == 8) continue;
          for (const auto& tet : kTetrahedra) {
            std::array<const Corner*, 4> neg{}, pos{};
            int n_neg = 0, n_pos = 0;
            for (int c : tet) {
              if (corners[c].distance < 0) {
                neg[n_neg++] = &corners[c];
              } else {
                pos[n_pos++] = &corners[c];
              }
            }
            if (n_neg == 0 || n_pos == 0) continue;
            Vec3 towards_free = Vec3::Zero();
            for (int i = 0; i < n_pos; ++i) towards_free += pos[i]->p_W / n_pos;
            for (int i = 0; i < n_neg; ++i) towards_free -= neg[i]->p_W / n_neg;
            if (n_neg == 2) {
              // The level set cuts a quad; its corners in cyclic order.
              const int q0 = vertexOn(*neg[0], *pos[0]);
              const int q1 = vertexOn(*neg[0], *pos[1]);
              const int q2 = vertexOn(*neg[1], *pos[1]);
              const int q3 = vertexOn(*neg[1], *pos[0]);
              addTriangle(q0, q1, q2, towards_free);
              addTriangle(q0, q2, q3, towards_free);
            } else {
              // One corner alone on its side: a triangle around it.
              const Corner& odd = n_neg == 1 ? *neg[0] : *pos[0];
              const auto& others = n_neg == 1 ? pos : neg;
              addTriangle(vertexOn(odd, *others[0]), vertexOn(odd, *others[1]),
                          vertexOn(odd, *others[2]), towards_free);
            }
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace surfscout::tsdf
