#include "surfscout/testing/grid_map_double.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace surfscout::conformance {
namespace {

const char* stateName(CellState state) {
  switch (state) {
    case CellState::kUnknown:
      return "unknown";
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
  }
  return "?";
}

}  // namespace

GridMap::GridMap(double resolution_m) : resolution_m_(resolution_m) {
  if (!(resolution_m > 0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("GridMap: resolution_m = " + std::to_string(resolution_m) +
                                " must be a positive finite length");
  }
}

void GridMap::setup(const Aabb& box_W) {
  lifecycle_.requireNotSetUp("setup");
  const Vec3 cells = (box_W.size() / resolution_m_).array() + 1e-9;
  const Index dims = cells.array().floor().cast<int>();
  if (box_W.empty() || (dims.array() < 1).any()) {
    throw std::invalid_argument("GridMap::setup: the box must hold at least one cell of " +
                                std::to_string(resolution_m_) + " m along every axis");
  }
  box_W_ = box_W;
  dims_ = dims;
  states_.assign(static_cast<std::size_t>(dims.prod()), CellState::kUnknown);
  lifecycle_.markSetUp();
}

bool GridMap::inside(const Index& index) const {
  return (index.array() >= 0).all() && (index.array() < dims_.array()).all();
}

GridMap::Index GridMap::indexOf(const Vec3& p_W) const {
  return ((p_W - box_W_.min) / resolution_m_).array().floor().cast<int>();
}

Vec3 GridMap::centerOf(const Index& index) const {
  return box_W_.min + (index.cast<double>().array() + 0.5).matrix() * resolution_m_;
}

std::size_t GridMap::flat(const Index& index) const {
  return (static_cast<std::size_t>(index.z()) * dims_.y() + index.y()) * dims_.x() + index.x();
}

CellState GridMap::at(const Index& index) const {
  return inside(index) ? states_[flat(index)] : CellState::kUnknown;
}

std::pair<GridMap::Index, GridMap::Index> GridMap::range(const Aabb& region_W) const {
  const Vec3 lo = ((region_W.min - box_W_.min) / resolution_m_).array() - 0.5;
  const Vec3 hi = ((region_W.max - box_W_.min) / resolution_m_).array() - 0.5;
  const Index first = lo.array().ceil().cast<int>().max(0);
  const Index last = hi.array().floor().cast<int>().min(dims_.array() - 1);
  return {first, last};
}

void GridMap::integrate(const DepthImage& frame) {
  lifecycle_.requireSetUp("integrate");
  const Vec3 origin_W = frame.T_W_C.translation();
  for (int v = 0; v < frame.intrinsics.height; ++v) {
    for (int u = 0; u < frame.intrinsics.width; ++u) {
      const Vec3 ray_C = frame.rayAtUnitDepth(u, v);
      const float depth = frame.at(u, v);
      if (depth == DepthImage::kNoReturn) {
        clearRay(origin_W, frame.T_W_C * (ray_C.normalized() * frame.max_range_m));
        continue;
      }
      const Vec3 hit_W = frame.T_W_C * (ray_C * depth);
      clearRay(origin_W, hit_W);
      if (inside(indexOf(hit_W))) states_[flat(indexOf(hit_W))] = CellState::kOccupied;
    }
  }
}

void GridMap::clearRay(const Vec3& p0_W, const Vec3& p1_W) {
  const double length = (p1_W - p0_W).norm();
  const int steps = static_cast<int>(std::ceil(length / (0.5 * resolution_m_)));
  const Index end = indexOf(p1_W);
  for (int i = 0; i < steps; ++i) {
    const Index index = indexOf(p0_W + (p1_W - p0_W) * (static_cast<double>(i) / steps));
    if (index == end) break;
    if (inside(index) && states_[flat(index)] != CellState::kOccupied) {
      states_[flat(index)] = CellState::kFree;
    }
  }
}

CellState GridMap::state(const Vec3& p_W) const {
  lifecycle_.requireSetUp("state");
  return at(indexOf(p_W));
}

std::vector<MapCell> GridMap::cells(const Aabb& region_W) const {
  lifecycle_.requireSetUp("cells");
  std::vector<MapCell> result;
  const auto [lo, hi] = range(region_W);
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index index(x, y, z);
        result.push_back(MapCell{centerOf(index), resolution_m_, at(index)});
      }
    }
  }
  return result;
}

std::vector<FrontierCluster> GridMap::frontierClusters(const Aabb& region_W) const {
  lifecycle_.requireSetUp("frontierClusters");
  const auto [lo, hi] = range(region_W);
  auto isFrontier = [&](const Index& index) {
    if (at(index) != CellState::kFree) return false;
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        Index neighbour = index;
        neighbour[axis] += sign;
        if (inside(neighbour) && at(neighbour) == CellState::kUnknown) return true;
      }
    }
    return false;
  };
  auto inRange = [&](const Index& index) {
    return (index.array() >= lo.array()).all() && (index.array() <= hi.array()).all();
  };
  std::vector<bool> visited(states_.size(), false);
  std::vector<FrontierCluster> clusters;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index seed(x, y, z);
        if (visited[flat(seed)] || !isFrontier(seed)) continue;
        FrontierCluster cluster;
        Vec3 sum = Vec3::Zero();
        std::vector<Index> stack{seed};
        visited[flat(seed)] = true;
        while (!stack.empty()) {
          const Index cell = stack.back();
          stack.pop_back();
          cluster.cells_W.push_back(centerOf(cell));
          sum += cluster.cells_W.back();
          for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dx = -1; dx <= 1; ++dx) {
                const Index next = cell + Index(dx, dy, dz);
                if (!inRange(next) || visited[flat(next)] || !isFrontier(next)) continue;
                visited[flat(next)] = true;
                stack.push_back(next);
              }
            }
          }
        }
        cluster.center_W = sum / static_cast<double>(cluster.cells_W.size());
        clusters.push_back(std::move(cluster));
      }
    }
  }
  return clusters;
}

double GridMap::visibleUnknownVolume(const Pose4& q, const SensorModel& sensor,
                                     const Aabb& region_W) const {
  lifecycle_.requireSetUp("visibleUnknownVolume");
  const Transform T_W_C = q.transform() * sensor.T_B_C;
  const Transform T_C_W = T_W_C.inverse();
  const Vec3 origin_W = T_W_C.translation();
  const double cell_volume = std::pow(resolution_m_, 3);
  double volume = 0;
  for (const MapCell& cell : cells(region_W)) {
    if (cell.state != CellState::kUnknown || !sensor.inFrustum(T_C_W * cell.center_W)) continue;
    const Index target = indexOf(cell.center_W);
    const double length = (cell.center_W - origin_W).norm();
    const int steps = static_cast<int>(std::ceil(length / (0.5 * resolution_m_)));
    bool blocked = false;
    for (int i = 0; i < steps && !blocked; ++i) {
      const Index index =
          indexOf(origin_W + (cell.center_W - origin_W) * (static_cast<double>(i) / steps));
      if (index == target) break;
      blocked = at(index) == CellState::kOccupied;
    }
    if (!blocked) volume += cell_volume;
  }
  return volume;
}

void GridMap::save(const std::filesystem::path& file) const {
  lifecycle_.requireSetUp("save");
  std::ofstream out(file);
  if (!out) throw std::runtime_error("GridMap::save: cannot write " + file.string());
  std::array<std::size_t, 3> counts{};
  for (CellState s : states_) ++counts[static_cast<std::size_t>(s)];
  out << "# surfscout conformance GridMap\n"
      << "resolution_m " << resolution_m_ << "\n"
      << "box_W " << box_W_.min.transpose() << " " << box_W_.max.transpose() << "\n"
      << "dims " << dims_.transpose() << "\n"
      << "unknown " << counts[0] << "\nfree " << counts[1] << "\noccupied " << counts[2] << "\n";
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x) {
        const CellState s = at(Index(x, y, z));
        if (s != CellState::kUnknown)
          out << x << " " << y << " " << z << " " << stateName(s) << "\n";
      }
    }
  }
  if (!out) throw std::runtime_error("GridMap::save: writing " + file.string() + " failed");
}

void GridMap::reset() {
  lifecycle_.requireSetUp("reset");
  std::fill(states_.begin(), states_.end(), CellState::kUnknown);
}

void GridMap::setState(const Vec3& p_W, CellState state) {
  lifecycle_.requireSetUp("setState");
  const Index index = indexOf(p_W);
  if (!inside(index)) {
    throw std::out_of_range("GridMap::setState: point outside the mapped cells");
  }
  states_[flat(index)] = state;
}

void GridMap::fill(const Aabb& region_W, CellState state) {
  lifecycle_.requireSetUp("fill");
  const auto [lo, hi] = range(region_W);
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) states_[flat(Index(x, y, z))] = state;
    }
  }
}

}  // namespace surfscout::conformance
