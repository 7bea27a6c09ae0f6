// TsdfVolume's construction and voxel lookup; integration, extraction and
// meshing are in tsdf_integration.cpp, tsdf_extraction.cpp and tsdf_mesh.cpp.
#include "tsdf_volume.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "surfscout/sdk/format.hpp"

#include "tsdf_volume_internal.hpp"

namespace surfscout::tsdf {
namespace {}  // namespace

TsdfVolume::TsdfVolume(const TsdfConfig& config, const Aabb& box_W)
    : config_(config), box_W_(box_W) {
  const double s = config_.voxel_size_m;
  // Lattice indices must stay far from int overflow, block arithmetic included.
  constexpr double kMaxIndex = 1 << 28;
  if (box_W.empty() || !box_W.min.allFinite() || !box_W.max.allFinite() ||
      (box_W.min.array().abs() / s).maxCoeff() > kMaxIndex ||
      (box_W.max.array().abs() / s).maxCoeff() > kMaxIndex) {
    throw std::invalid_argument("TsdfSurfaceModel::setup(): box " + formatBox(box_W) +
                                " is empty or exceeds the voxel lattice's range at " +
                                std::to_string(s) + " m voxels");
  }
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::ceil(box_W.min[a] / s - 0.5));
    hi[a] = static_cast<int>(std::floor(box_W.max[a] / s - 0.5));
    if (hi[a] < lo[a]) {
      throw std::invalid_argument(
          "TsdfSurfaceModel::setup(): box " + formatBox(box_W) +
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

}  // namespace surfscout::tsdf
