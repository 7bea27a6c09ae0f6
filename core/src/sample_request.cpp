#include "surfscout/sample_request.hpp"

namespace surfscout {

std::optional<std::string> sampleRequestRejection(const SampleRequest& request,
                                                  const CollisionChecker& checker) {
  const Aabb& region = request.region_W;
  if (region.empty() || region.volume() <= 0) return "empty region";
  if (!region.contains(request.root.p_W)) return "root outside the region";
  if (!checker.isFree(request.root, request.unknown)) return "root configuration is not free";
  return std::nullopt;
}

}  // namespace surfscout
