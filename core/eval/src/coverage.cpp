#include "surfscout/eval/coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "evaluation_internal.hpp"

namespace surfscout {
namespace {

// Reconstructed points bucketed in cubes of twice the threshold: the ball of
// radius threshold around a point meets at most the 2 x 2 x 2 block of cubes
// whose lowest cube holds the point minus threshold on every axis.
class PointGrid {
 public:
  using Cell = std::array<std::uint64_t, 3>;
  using Range = std::pair<const Eigen::Vector3f*, const Eigen::Vector3f*>;
  /// The eight cubes' point ranges, x fastest; cubes past the grid are empty.
  using Block = std::array<Range, 8>;

  PointGrid(const std::vector<Eigen::Vector3f>& points, const Aabb& box, double cell_m)
      : origin_(box.min - Vec3::Constant(cell_m)), cell_m_(cell_m) {
    for (int axis = 0; axis < 3; ++axis) {
      dims_[axis] = static_cast<std::uint64_t>(std::floor(box.size()[axis] / cell_m)) + 3;
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    keyed.reserve(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      keyed.emplace_back(key(cellOf(points[k].cast<double>())), static_cast<std::uint32_t>(k));
    }
    std::sort(keyed.begin(), keyed.end());
    points_.reserve(points.size());
    for (const auto& [cell_key, k] : keyed) points_.push_back(points[k]);
    ranges_.reserve(keyed.size() / 4 + 1);
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        ranges_[keyed[k].first] = {points_.data() + k, points_.data() + k};
      }
      ++ranges_[keyed[k].first].second;
    }
  }

  Cell cellOf(const Vec3& p) const {
    Cell cell;
    for (int axis = 0; axis < 3; ++axis) {
      const double c = std::floor((p[axis] - origin_[axis]) / cell_m_);
      cell[axis] =
          static_cast<std::uint64_t>(std::clamp(c, 0.0, static_cast<double>(dims_[axis] - 1)));
    }
    return cell;
  }

  Block block(const Cell& lo) const {
    Block block{};
    for (std::uint64_t d = 0; d < 8; ++d) {
      const Cell cell{lo[0] + (d & 1), lo[1] + ((d >> 1) & 1), lo[2] + ((d >> 2) & 1)};
      if (cell[0] >= dims_[0] || cell[1] >= dims_[1] || cell[2] >= dims_[2]) continue;
      const auto it = ranges_.find(key(cell));
      if (it != ranges_.end()) block[d] = it->second;
    }
    return block;
  }

 private:
  std::uint64_t key(const Cell& cell) const {
    return cell[0] + dims_[0] * (cell[1] + dims_[1] * cell[2]);
  }

  Vec3 origin_;
  double cell_m_;
  Cell dims_{};
  std::vector<Eigen::Vector3f> points_;
  std::unordered_map<std::uint64_t, Range> ranges_;
};

// The last few blocks looked up. A patch's points come in rows that alternate
// between the (at most four) blocks its area straddles.
class BlockCache {
 public:
  explicit BlockCache(const PointGrid& grid) : grid_(grid) {}

  const PointGrid::Block& find(const PointGrid::Cell& lo) {
    for (Entry& entry : entries_) {
      if (entry.valid && entry.lo == lo) return entry.block;
    }
    Entry& entry = entries_[next_];
    next_ = (next_ + 1) % entries_.size();
    entry = {lo, grid_.block(lo), true};
    return entry.block;
  }

 private:
  struct Entry {
    PointGrid::Cell lo{};
    PointGrid::Block block{};
    bool valid = false;
  };
  const PointGrid& grid_;
  std::array<Entry, 4> entries_{};
  std::size_t next_ = 0;
};

// Throws what evaluateCoverage documents for its inputs: a threshold that is
// not positive and finite, or per-point arrays of the ground truth whose sizes
// disagree.
void requireCoverageInputs(const SurfaceGroundTruth& ground_truth, double threshold_m) {
  requirePositive(threshold_m, "threshold_m", "evaluateCoverage");
  const std::size_t n = ground_truth.points_W.size();
  if (ground_truth.weights_m2.size() != n) {
    throw std::invalid_argument(
        "evaluateCoverage: " + std::to_string(ground_truth.weights_m2.size()) + " weights for " +
        std::to_string(n) + " ground-truth points");
  }
  if (!ground_truth.observable.empty() && ground_truth.observable.size() != n) {
    throw std::invalid_argument(
        "evaluateCoverage: " + std::to_string(ground_truth.observable.size()) +
        " observable flags for " + std::to_string(n) + " ground-truth points");
  }
}

}  // namespace

CoverageResult evaluateCoverage(const SurfaceGroundTruth& ground_truth,
                                const std::vector<SurfacePoint>& reconstruction_W,
                                double threshold_m) {
  requireCoverageInputs(ground_truth, threshold_m);
  const std::size_t n = ground_truth.points_W.size();
  const bool has_observability = !ground_truth.observable.empty();

  CoverageResult result;
  // A surface on the box's boundary (the ground at z = 0) is reconstructed on
  // both sides of it: points up to the threshold outside may match.
  const Vec3 reach = Vec3::Constant(threshold_m);
  const Aabb match_box{ground_truth.box_W.min - reach, ground_truth.box_W.max + reach};
  std::vector<Eigen::Vector3f> candidates;
  candidates.reserve(reconstruction_W.size());
  double confidence_sum = 0;
  std::size_t confident = 0;
  for (std::size_t k = 0; k < reconstruction_W.size(); ++k) {
    const SurfacePoint& point = reconstruction_W[k];
    if (!match_box.contains(point.p_W)) continue;
    candidates.push_back(point.p_W.cast<float>());
    if (!ground_truth.box_W.contains(point.p_W)) continue;
    ++result.reconstructed_points;
    const double c = point.confidence;
    if (std::isnan(c)) continue;
    if (!(c >= 0.0 && c <= 1.0)) {
      throw std::invalid_argument("evaluateCoverage: reconstructed point " + std::to_string(k) +
                                  " has confidence " + formatNumber(c) + ", outside [0, 1]");
    }
    confidence_sum += c;
    ++confident;
    const auto bin = static_cast<std::size_t>(std::floor(c * kConfidenceBins + 1e-6));
    ++result.confidence_histogram[std::min(bin, kConfidenceBins - 1)];
  }
  result.avg_confidence = confident > 0 ? confidence_sum / static_cast<double>(confident)
                                        : std::numeric_limits<double>::quiet_NaN();

  const PointGrid grid(candidates, match_box, 2.0 * threshold_m);
  BlockCache cache(grid);
  const double radius_squared = threshold_m * threshold_m;
  double area = 0, observed_area = 0, observable_area = 0, observed_observable_area = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f& p_f = ground_truth.points_W[k];
    const Vec3 p = p_f.cast<double>();
    const PointGrid::Cell lo = grid.cellOf(p - Vec3::Constant(threshold_m));
    const PointGrid::Block& block = cache.find(lo);
    // The cube holding p itself is the likeliest to hold a match: try it first.
    const PointGrid::Cell own = grid.cellOf(p);
    const std::size_t first = (own[0] - lo[0]) + 2 * (own[1] - lo[1]) + 4 * (own[2] - lo[2]);
    bool observed = false;
    for (std::size_t d = 0; d < 8 && !observed; ++d) {
      const auto [begin, end] = block[(first + d) % 8];
      observed = std::any_of(begin, end, [&](const Eigen::Vector3f& q) {
        return (q.cast<double>() - p).squaredNorm() <= radius_squared;
      });
    }
    const double weight = ground_truth.weights_m2[k];
    const bool observable = has_observability && ground_truth.observable[k] != 0;
    area += weight;
    if (observed) {
      ++result.observed_points;
      observed_area += weight;
    }
    if (observable) {
      observable_area += weight;
      if (observed) observed_observable_area += weight;
    }
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  result.gt_points = n;
  result.surface_coverage = area > 0 ? observed_area / area : kNaN;
  result.observable_share = has_observability && area > 0 ? observable_area / area : kNaN;
  result.observable_coverage =
      has_observability && observable_area > 0 ? observed_observable_area / observable_area : kNaN;
  return result;
}

}  // namespace surfscout
