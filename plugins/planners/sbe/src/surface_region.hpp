#pragma once
// The surface-containing region of Song & Jo 2018, IV (Algorithm 1,
// DivideParts): the points within a distance of an occupied cell. It splits
// the inspection targets between the two parts of the local path: frontiers
// there are left to the surface part, and low-confidence surface points
// elsewhere (Poisson closing its surface far out in unknown space) are not
// inspected.
//
// Frames: W, metres.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// The points within distance_m of one of the given occupied cell centres,
/// answered from a hash grid of the centres with cells of that distance. A
/// default-constructed region is empty.
class SurfaceRegion {
 public:
  SurfaceRegion() = default;
  SurfaceRegion(const std::vector<Vec3>& occupied_W, double distance_m);
  bool contains(const Vec3& p_W) const;

 private:
  std::uint64_t bin(const Vec3& p_W) const;
  double distance_m_ = 1.0;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> bins_;
};

}  // namespace surfscout
