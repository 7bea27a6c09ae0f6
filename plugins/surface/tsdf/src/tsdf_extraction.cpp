// TsdfVolume::extract: the zero crossings of the field along voxel edges, with
// normals from the TSDF gradient.
#include "tsdf_volume.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "tsdf_volume_internal.hpp"

namespace surfscout::tsdf {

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

void TsdfVolume::markChanged(const BlockIndex& b) {
  const std::lock_guard<std::mutex> lock(area_mutex_);
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) stale_area_.insert(BlockIndex{b.x + dx, b.y + dy, b.z + dz});
    }
  }
}

void TsdfVolume::clear() {
  blocks_.clear();
  const std::lock_guard<std::mutex> lock(area_mutex_);
  stale_area_.clear();
  block_area_m2_.clear();
  area_m2_ = 0;
}

double TsdfVolume::surfaceAreaM2() const {
  const std::lock_guard<std::mutex> lock(area_mutex_);
  const double face_m2 = config_.voxel_size_m * config_.voxel_size_m;
  std::vector<SurfacePoint> points;
  for (const BlockIndex& b : stale_area_) {
    double& area = block_area_m2_[b];
    area_m2_ -= area;
    area = 0;
    if (!blocks_.count(b)) continue;
    points.clear();
    extractBlock(b, box_W_, points);
    for (const SurfacePoint& p : points) area += face_m2 / p.normal_W.lpNorm<1>();
    area_m2_ += area;
  }
  stale_area_.clear();
  return std::max(area_m2_, 0.0);
}

}  // namespace surfscout::tsdf
