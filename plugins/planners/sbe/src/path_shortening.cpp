#include "path_shortening.hpp"

#include <utility>

namespace surfscout {

std::vector<Pose4> shortenPath(const std::vector<Pose4>& path,
                               const std::function<bool(const std::vector<Pose4>&)>& keeps_coverage,
                               const CollisionChecker& checker) {
  std::vector<Pose4> result = path;
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i + 2 < result.size(); ++i) {
      for (std::size_t j = result.size() - 1; j >= i + 2; --j) {
        if (!checker.isSegmentFree(result[i], result[j], UnknownPolicy::kBlocked)) continue;
        std::vector<Pose4> candidate(result.begin(), result.begin() + static_cast<long>(i) + 1);
        candidate.insert(candidate.end(), result.begin() + static_cast<long>(j), result.end());
        if (!keeps_coverage(candidate)) continue;
        result = std::move(candidate);
        changed = true;
        break;
      }
    }
  }
  return result;
}

}  // namespace surfscout
