#include "tsdf_volume.hpp"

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
/// Steepest view of a surface that depth is interpolated across (see integrate()).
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
  const int width = k.width;
  const int height = k.height;
  const auto tau = static_cast<float>(config_.truncation_m);
  // Neighbouring pixels whose depths differ by more than a plane seen at
  // kMaxSlopeIncidence_rad could produce (or by more than the truncation) are
  // taken to straddle an occlusion boundary, across which depth is not
  // interpolated. Closer than that, a steep slope and an edge cannot be told
  // apart locally, and treating the slope as an edge would turn it into steps.
  const float depth_step_per_m =
      static_cast<float>(std::sqrt(2.0) * std::tan(kMaxSlopeIncidence_rad) / std::min(k.fx, k.fy));
  const auto maxDepthStep = [&](float near_depth_m) {
    return std::max(tau, depth_step_per_m * near_depth_m);
  };

  // Inverse depths too: they, unlike depths, are affine in (u, v) on a plane,
  // so interpolating them is exact there.
  std::vector<float> depth(pixels), inverse_depth(pixels);
  const auto max_range = static_cast<float>(config_.max_integration_range_m);
  for (std::size_t i = 0; i < pixels; ++i) {
    const float d = frame.depth_m[i];
    depth[i] = (std::isfinite(d) && d > 0 && d <= max_range) ? d : kInvalidDepth;
    inverse_depth[i] = 1.0f / depth[i];
  }
  const auto index = [&](int u, int v) { return static_cast<std::size_t>(v) * width + u; };
  const auto at = [&](int u, int v) { return depth[index(u, v)]; };

  // 1. Blocks that may hold a voxel within the truncation band of some pixel.
  // A voxel projecting to (u', v') reads the pixels within one pixel of it
  // (bilinear) and lies within `truncation` (in z, a bound on the distance
  // along the ray) of a depth among them. So each pixel claims the part of its
  // frustum within +-1 pixel and between the least and greatest depth of its
  // 3x3 neighbourhood (same surface only) widened by the truncation.
  const Transform& T_W_C = frame.T_W_C;
  const Eigen::Matrix3d abs_R_W_C = T_W_C.linear().cwiseAbs();
  const double block_m = kBlockSide * config_.voxel_size_m;
  const double margin_m = 1e-3 * config_.voxel_size_m;  // float rounding in step 2
  const BlockIndex box_block_lo = blockOf(box_lo_);
  const BlockIndex box_block_hi = blockOf(box_hi_);
  const int workers = config_.threads;
  std::vector<BlockCollector> collectors(static_cast<std::size_t>(std::max(workers, 1)));
  parallelChunks(
      static_cast<std::size_t>(height), 8, workers,
      [&](std::size_t worker, std::size_t v_begin, std::size_t v_end) {
        BlockCollector& collector = collectors[worker];
        for (int v = static_cast<int>(v_begin); v < static_cast<int>(v_end); ++v) {
          for (int u = 0; u < width; ++u) {
            const float d = at(u, v);
            if (d == kInvalidDepth) continue;
            float lo = d, hi = d;
            for (int dv = -1; dv <= 1; ++dv) {
              for (int du = -1; du <= 1; ++du) {
                const int nu = u + du, nv = v + dv;
                if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
                const float n = at(nu, nv);
                if (n == kInvalidDepth || std::abs(n - d) > maxDepthStep(std::min(n, d))) continue;
                lo = std::min(lo, n);
                hi = std::max(hi, n);
              }
            }
            const double z0 = std::max(double{lo} - tau, double{kMinProjectionDepth_m});
            const double z1 = double{hi} + tau;
            const double ax0 = (u - 1 - k.cx) / k.fx, ax1 = (u + 1 - k.cx) / k.fx;
            const double ay0 = (v - 1 - k.cy) / k.fy, ay1 = (v + 1 - k.cy) / k.fy;
            const Vec3 min_C(std::min(ax0 * z0, ax0 * z1), std::min(ay0 * z0, ay0 * z1), z0);
            const Vec3 max_C(std::max(ax1 * z0, ax1 * z1), std::max(ay1 * z0, ay1 * z1), z1);
            const Vec3 center_W = T_W_C * (0.5 * (min_C + max_C));
            const Vec3 half_W = abs_R_W_C * (0.5 * (max_C - min_C)) + Vec3::Constant(margin_m);
            int b_lo[3], b_hi[3];
            bool outside = false;
            for (int a = 0; a < 3; ++a) {
              const double lo_block = std::floor((center_W[a] - half_W[a]) / block_m);
              const double hi_block = std::floor((center_W[a] + half_W[a]) / block_m);
              const int box_lo = component(box_block_lo, a), box_hi = component(box_block_hi, a);
              // Compared as doubles first: a far frame's blocks may exceed int.
              outside = outside || hi_block < box_lo || lo_block > box_hi;
              if (outside) break;
              b_lo[a] = static_cast<int>(std::max(lo_block, static_cast<double>(box_lo)));
              b_hi[a] = static_cast<int>(std::min(hi_block, static_cast<double>(box_hi)));
            }
            if (outside) continue;
            for (int bz = b_lo[2]; bz <= b_hi[2]; ++bz) {
              for (int by = b_lo[1]; by <= b_hi[1]; ++by) {
                for (int bx = b_lo[0]; bx <= b_hi[0]; ++bx) collector.add({bx, by, bz});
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

  std::vector<Block*> targets(touched.size());
  std::vector<char> created(touched.size(), 0);
  for (std::size_t i = 0; i < touched.size(); ++i) {
    auto [it, inserted] = blocks_.try_emplace(touched[i]);
    if (inserted) {
      it->second = std::make_unique<Block>();
      created[i] = 1;
    }
    targets[i] = it->second.get();
  }

  // 2. Projective update of every voxel of those blocks (in the box): the
  // signed distance along the ray from the voxel centre to the depth
  // interpolated at its projection, fused by a running weighted average.
  const Transform T_C_W = T_W_C.inverse();
  const Eigen::Matrix3f R_C_W = T_C_W.linear().cast<float>();
  const auto s = static_cast<float>(config_.voxel_size_m);
  const Eigen::Vector3f step_x = R_C_W.col(0) * s, step_y = R_C_W.col(1) * s,
                        step_z = R_C_W.col(2) * s;
  const auto fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
  const auto cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const auto max_weight = static_cast<float>(config_.max_weight);
  const float u_end = static_cast<float>(width) - 0.5f;
  const float v_end = static_cast<float>(height) - 0.5f;

  const auto depthAt = [&](float uf, float vf) -> float {
    const auto u0 = static_cast<int>(std::floor(uf));
    const auto v0 = static_cast<int>(std::floor(vf));
    if (u0 >= 0 && v0 >= 0 && u0 + 1 < width && v0 + 1 < height) {
      const std::size_t i00 = index(u0, v0), i01 = i00 + static_cast<std::size_t>(width);
      const float lo =
          std::min(std::min(depth[i00], depth[i00 + 1]), std::min(depth[i01], depth[i01 + 1]));
      const float hi =
          std::max(std::max(depth[i00], depth[i00 + 1]), std::max(depth[i01], depth[i01 + 1]));
      if (lo != kInvalidDepth && hi - lo <= maxDepthStep(lo)) {
        const float fu = uf - static_cast<float>(u0), fv = vf - static_cast<float>(v0);
        const float inverse =
            (1 - fv) * ((1 - fu) * inverse_depth[i00] + fu * inverse_depth[i00 + 1]) +
            fv * ((1 - fu) * inverse_depth[i01] + fu * inverse_depth[i01 + 1]);
        return 1.0f / inverse;
      }
    }
    // Nearest pixel at occlusion boundaries, holes and the image border.
    return at(static_cast<int>(std::floor(uf + 0.5f)), static_cast<int>(std::floor(vf + 0.5f)));
  };

  std::vector<std::size_t> updated(touched.size(), 0);
  parallelChunks(touched.size(), 16, workers, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const BlockIndex& b = touched[i];
      Block& block = *targets[i];
      const BlockIndex g0{kBlockSide * b.x, kBlockSide * b.y, kBlockSide * b.z};
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(0, component(box_lo_, a) - component(g0, a));
        hi[a] = std::min(kBlockSide - 1, component(box_hi_, a) - component(g0, a));
      }
      const Vec3 origin_W = (Vec3(g0.x, g0.y, g0.z) + Vec3::Constant(0.5)) * config_.voxel_size_m;
      const Eigen::Vector3f origin_C = (T_C_W * origin_W).cast<float>();
      std::size_t count = 0;
      for (int z = lo[2]; z <= hi[2]; ++z) {
        for (int y = lo[1]; y <= hi[1]; ++y) {
          const Eigen::Vector3f row_C =
              origin_C + static_cast<float>(z) * step_z + static_cast<float>(y) * step_y;
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const Eigen::Vector3f p_C = row_C + static_cast<float>(x) * step_x;
            if (!(p_C.z() > kMinProjectionDepth_m)) continue;
            const float inv_z = 1.0f / p_C.z();
            const float uf = fx * p_C.x() * inv_z + cx;
            const float vf = fy * p_C.y() * inv_z + cy;
            if (!(uf >= -0.5f && uf < u_end && vf >= -0.5f && vf < v_end)) continue;
            const float measured = depthAt(uf, vf);
            if (measured == kInvalidDepth) continue;
            // z difference scaled to the distance along the ray through p_C.
            float sdf = (measured - p_C.z()) * p_C.norm() * inv_z;
            if (sdf < -tau) continue;  // hidden behind the surface
            sdf = std::min(sdf, tau);
            Voxel& voxel = block.voxels[linearIndex(x, y, z)];
            voxel.distance = (voxel.distance * voxel.weight + sdf) / (voxel.weight + 1.0f);
            voxel.weight = std::min(voxel.weight + 1.0f, max_weight);
            ++count;
          }
        }
      }
      updated[i] = count;
    }
  });

  IntegrationStats stats;
  stats.blocks_touched = touched.size();
  for (std::size_t i = 0; i < touched.size(); ++i) {
    stats.voxels_updated += updated[i];
    // Step 1 over-approximates; blocks it created in vain would only hold memory.
    if (created[i] && updated[i] == 0) blocks_.erase(touched[i]);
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
    }
  }
  return grad;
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
