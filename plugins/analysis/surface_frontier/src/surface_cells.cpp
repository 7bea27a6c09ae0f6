#include "surface_cells.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace surfscout::surface_frontier {
namespace {

// 20 bits per axis (2^20 cells a side, far beyond any box), and 3 for the side bin.
constexpr int kAxisBits = 20;
constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;
/// Normals whose average is shorter than this cancel (both sides in one bin).
constexpr double kMinAveragedNormal = 0.1;

/// Any unit vector perpendicular to n.
Vec3 perpendicular(const Vec3& n) {
  const Vec3 other = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(other).normalized();
}

}  // namespace

SurfaceCells::SurfaceCells(const std::vector<SurfacePoint>& points_W, const Aabb& extent_W,
                           const CellOptions& options)
    : options_(options), origin_W_(extent_W.min - Vec3::Constant(options.cell_m)) {
  struct Accumulator {
    Vec3 sum_p = Vec3::Zero();
    Vec3 sum_n = Vec3::Zero();
    double sum_confidence = 0;
    std::size_t count = 0;
  };
  // Ordered by (cell, side): the samples come out in the same order every run.
  std::map<std::uint64_t, Accumulator> bins;
  for (const SurfacePoint& point : points_W) {
    // A point without a direction or a confidence says nothing a cell could use.
    if (!extent_W.contains(point.p_W) || !point.normal_W.allFinite() ||
        !std::isfinite(point.confidence))
      continue;
    Accumulator& bin =
        bins[cellKey(point.p_W) * 8 + static_cast<std::uint64_t>(sideOf(point.normal_W))];
    bin.sum_p += point.p_W;
    bin.sum_n += point.normal_W;
    bin.sum_confidence += point.confidence;
    ++bin.count;
  }
  for (const auto& [key, bin] : bins) {
    const auto count = static_cast<double>(bin.count);
    if (bin.sum_n.norm() < kMinAveragedNormal * count) continue;
    if (!add(CellSample{bin.sum_p / count, bin.sum_n.normalized(), 0})) continue;
    sum_confidence_.push_back(bin.sum_confidence);
    count_.push_back(bin.count);
  }
  observed_ = samples_.size();
}

std::uint64_t SurfaceCells::cellKey(const Vec3& p_W) const {
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double c = std::floor((p_W[axis] - origin_W_[axis]) / options_.cell_m);
    key = (key << kAxisBits) |
          static_cast<std::uint64_t>(std::clamp<double>(c, 0, static_cast<double>(kAxisCells - 1)));
  }
  return key;
}

int SurfaceCells::sideOf(const Vec3& normal_W) {
  Eigen::Index axis = 0;
  normal_W.cwiseAbs().maxCoeff(&axis);
  return static_cast<int>(2 * axis) + (normal_W[axis] < 0 ? 1 : 0);
}

bool SurfaceCells::add(const CellSample& sample) {
  auto [it, fresh] = cells_.try_emplace(cellKey(sample.p_W));
  if (fresh) it->second.fill(-1);
  int& slot = it->second[static_cast<std::size_t>(sideOf(sample.normal_W))];
  if (slot >= 0) return false;
  slot = static_cast<int>(samples_.size());
  samples_.push_back(sample);
  return true;
}

template <class Visit>
void SurfaceCells::forNeighbours(const Vec3& p_W, Visit visit) const {
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(cellKey(p_W + options_.cell_m * Vec3(dx, dy, dz)));
        if (it == cells_.end()) continue;
        for (const int sample : it->second) {
          if (sample >= 0) visit(sample);
        }
      }
    }
  }
}

bool SurfaceCells::frontierDirection(int sample, Vec3& direction_W) const {
  const CellSample& s = samples_[static_cast<std::size_t>(sample)];
  const Vec3 u = perpendicular(s.normal_W);
  const Vec3 w = s.normal_W.cross(u);
  std::vector<double> angles;
  forNeighbours(s.p_W, [&](int other) {
    const CellSample& o = samples_[static_cast<std::size_t>(other)];
    if (other == sample || static_cast<std::size_t>(other) >= observed_) return;
    if (o.normal_W.dot(s.normal_W) < options_.same_surface_cos) return;
    const Vec3 offset = o.p_W - s.p_W;
    const Vec3 along = offset - offset.dot(s.normal_W) * s.normal_W;
    if (along.norm() < 1e-9) return;
    angles.push_back(std::atan2(along.dot(w), along.dot(u)));
  });
  // A lone sample has no surface around it to continue.
  if (angles.size() < 2) return false;
  std::sort(angles.begin(), angles.end());
  double widest = angles.front() + 2 * std::numbers::pi - angles.back();
  double middle = angles.back() + 0.5 * widest;
  for (std::size_t k = 1; k < angles.size(); ++k) {
    const double gap = angles[k] - angles[k - 1];
    if (gap > widest) {
      widest = gap;
      middle = angles[k - 1] + 0.5 * gap;
    }
  }
  if (widest <= options_.min_gap_rad) return false;
  direction_W = std::cos(middle) * u + std::sin(middle) * w;
  return true;
}

bool SurfaceCells::nearOtherSurface(const Vec3& p_W, const Vec3& normal_W) const {
  // Within one cell, which the 27 cells around p_W always hold, wherever the
  // grid's lines fall.
  const double radius_sq = options_.cell_m * options_.cell_m;
  bool near = false;
  forNeighbours(p_W, [&](int other) {
    const CellSample& o = samples_[static_cast<std::size_t>(other)];
    near = near || (static_cast<std::size_t>(other) < observed_ &&
                    o.normal_W.dot(normal_W) < options_.same_surface_cos &&
                    (o.p_W - p_W).squaredNorm() <= radius_sq);
  });
  return near;
}

void SurfaceCells::fill(const Aabb& region_W) {
  const int steps = static_cast<int>(std::floor(options_.fill_distance_m / options_.cell_m));
  for (std::size_t s = 0; s < observed_; ++s) {
    Vec3 direction_W;
    if (!frontierDirection(static_cast<int>(s), direction_W)) continue;
    const CellSample source = samples_[s];
    // Where another surface meets this one the surface turns (a convex edge,
    // a wall's foot): there is no gap to continue into.
    if (nearOtherSurface(source.p_W, source.normal_W)) continue;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 p_W = source.p_W + k * options_.cell_m * direction_W;
      if (!region_W.contains(p_W) || nearOtherSurface(p_W, source.normal_W)) break;
      // A cell that holds this surface already (observed or filled) ends the gap.
      const auto it = cells_.find(cellKey(p_W));
      if (it != cells_.end() && std::any_of(it->second.begin(), it->second.end(), [&](int o) {
            return o >= 0 && samples_[static_cast<std::size_t>(o)].normal_W.dot(source.normal_W) >=
                                 options_.same_surface_cos;
          })) {
        break;
      }
      if (!add(CellSample{p_W, source.normal_W, 0})) break;
    }
  }
}

void SurfaceCells::score() {
  const double radius_sq = options_.conf_radius_m * options_.conf_radius_m;
  for (CellSample& sample : samples_) {
    double sum = 0;
    std::size_t count = 0;
    forNeighbours(sample.p_W, [&](int other) {
      const auto o = static_cast<std::size_t>(other);
      if (o >= observed_ || (samples_[o].p_W - sample.p_W).squaredNorm() > radius_sq) return;
      sum += sum_confidence_[o];
      count += count_[o];
    });
    sample.confidence = count > 0 ? std::clamp(sum / static_cast<double>(count), 0.0, 1.0) : 0.0;
  }
}

std::vector<SurfacePoint> SurfaceCells::samples(const Aabb& region_W) const {
  std::vector<SurfacePoint> out;
  for (const CellSample& sample : samples_) {
    if (region_W.contains(sample.p_W))
      out.push_back({sample.p_W, sample.normal_W, sample.confidence});
  }
  return out;
}

}  // namespace surfscout::surface_frontier
