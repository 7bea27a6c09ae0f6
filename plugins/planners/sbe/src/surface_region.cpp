#include "surface_region.hpp"

#include <algorithm>

#include "surfscout/sdk/grid_key.hpp"

namespace surfscout {

SurfaceRegion::SurfaceRegion(const std::vector<Vec3>& occupied_W, double distance_m)
    : distance_m_(std::max(distance_m, 1e-6)) {
  for (const Vec3& p : occupied_W) bins_[bin(p)].push_back(p);
}

std::uint64_t SurfaceRegion::bin(const Vec3& p_W) const {
  return packCellKey(cellIndex(p_W, distance_m_));
}

bool SurfaceRegion::contains(const Vec3& p_W) const {
  if (bins_.empty()) return false;
  const Eigen::Vector3i c = cellIndex(p_W, distance_m_);
  const double d2 = distance_m_ * distance_m_;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = bins_.find(packCellKey(c + Eigen::Vector3i(dx, dy, dz)));
        if (it == bins_.end()) continue;
        for (const Vec3& o : it->second) {
          if ((o - p_W).squaredNorm() <= d2) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace surfscout
