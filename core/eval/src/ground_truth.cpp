#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/sdk/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace surfscout {
namespace {

constexpr std::uint8_t kUnvisited = 0;
constexpr std::uint8_t kStructure = 1;
constexpr std::uint8_t kReached = 2;
// Candidate ranges are widened by this fraction of a voxel so that rounding
// never drops a voxel the exact test would accept; the test itself decides.
constexpr double kCandidateSlack = 1e-9;
constexpr double kMaxVoxels = 2147483648.0;

// True when `axis` separates the triangle (relative to the box centre) from
// the box [-half, half]. A zero axis never separates.
bool separatedOn(const Vec3& axis, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                 const Vec3& half) {
  const double p0 = axis.dot(v0);
  const double p1 = axis.dot(v1);
  const double p2 = axis.dot(v2);
  const double radius = half.dot(axis.cwiseAbs());
  return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
}

// The 13 axes of Akenine-Möller's test: the box normals, the triangle normal,
// and the nine cross products of box normals with triangle edges.
bool overlapsCenteredBox(const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& half) {
  for (int axis = 0; axis < 3; ++axis) {
    if (std::min({v0[axis], v1[axis], v2[axis]}) > half[axis] ||
        std::max({v0[axis], v1[axis], v2[axis]}) < -half[axis]) {
      return false;
    }
  }
  const Vec3 edges[3] = {v1 - v0, v2 - v1, v0 - v2};
  if (separatedOn(edges[0].cross(edges[1]), v0, v1, v2, half)) return false;
  for (const Vec3& edge : edges) {
    for (int axis = 0; axis < 3; ++axis) {
      if (separatedOn(Vec3::Unit(axis).cross(edge), v0, v1, v2, half)) return false;
    }
  }
  return true;
}

class VoxelGrid {
 public:
  VoxelGrid(const Eigen::Vector3i& dims, double resolution_m)
      : dims_(dims), resolution_m_(resolution_m) {}

  std::size_t linear(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_.y()) * k);
  }

  // First and last voxel index along `axis` whose closed extent may contain
  // [lo, hi] (grid coordinates in metres), clamped to the grid; empty when last < first.
  std::pair<int, int> range(int axis, double lo, double hi) const {
    const double first = std::floor(lo / resolution_m_ - kCandidateSlack);
    const double last = std::floor(hi / resolution_m_ + kCandidateSlack);
    return {static_cast<int>(std::clamp(first, 0.0, static_cast<double>(dims_[axis]))),
            static_cast<int>(std::clamp(last, -1.0, static_cast<double>(dims_[axis] - 1)))};
  }

  // Marks every voxel the triangle (grid coordinates, metres from box.min)
  // intersects. Only voxels near the triangle's plane are tested: along the
  // axis where the normal is largest, each column of the other two axes
  // holds the plane within a span of at most two voxels.
  void markTriangle(const Vec3& a, const Vec3& b, const Vec3& c, std::vector<std::uint8_t>& state) {
    const Vec3 lo = a.cwiseMin(b).cwiseMin(c);
    const Vec3 hi = a.cwiseMax(b).cwiseMax(c);
    std::pair<int, int> ranges[3];
    for (int axis = 0; axis < 3; ++axis) {
      ranges[axis] = range(axis, lo[axis], hi[axis]);
      if (ranges[axis].second < ranges[axis].first) return;
    }
    const Vec3 normal = (b - a).cross(c - a);
    int up = 0;
    normal.cwiseAbs().maxCoeff(&up);
    const int u = (up + 1) % 3;
    const int v = (up + 2) % 3;
    const Vec3 half = Vec3::Constant(0.5 * resolution_m_);
    Eigen::Vector3i index;
    for (int i = ranges[u].first; i <= ranges[u].second; ++i) {
      for (int j = ranges[v].first; j <= ranges[v].second; ++j) {
        std::pair<int, int> column = ranges[up];
        if (normal[up] != 0.0) {
          // Height of the plane along `up` over the column's four corners.
          double plane_lo = std::numeric_limits<double>::infinity();
          double plane_hi = -plane_lo;
          for (int corner = 0; corner < 4; ++corner) {
            const double pu = (i + (corner & 1)) * resolution_m_;
            const double pv = (j + (corner >> 1)) * resolution_m_;
            const double height =
                a[up] - (normal[u] * (pu - a[u]) + normal[v] * (pv - a[v])) / normal[up];
            plane_lo = std::min(plane_lo, height);
            plane_hi = std::max(plane_hi, height);
          }
          const auto plane = range(up, plane_lo, plane_hi);
          column = {std::max(column.first, plane.first), std::min(column.second, plane.second)};
        }
        index[u] = i;
        index[v] = j;
        for (int k = column.first; k <= column.second; ++k) {
          index[up] = k;
          const std::size_t cell = linear(index.x(), index.y(), index.z());
          if (state[cell] == kStructure) continue;
          const Vec3 center = (index.cast<double>() + Vec3::Constant(0.5)) * resolution_m_;
          if (overlapsCenteredBox(a - center, b - center, c - center, half)) {
            state[cell] = kStructure;
          }
        }
      }
    }
  }

 private:
  Eigen::Vector3i dims_;
  double resolution_m_;
};

}  // namespace

Eigen::Vector3i FreeSpaceGroundTruth::voxelOf(const Vec3& p_W) const {
  Eigen::Vector3i index;
  for (int axis = 0; axis < 3; ++axis) {
    const double cell = std::floor((p_W[axis] - box_W.min[axis]) / resolution_m);
    // NaN fails both comparisons and lands outside the grid too.
    index[axis] =
        cell >= -1.0 ? static_cast<int>(std::min(cell, static_cast<double>(dims[axis]))) : -1;
  }
  return index;
}

Vec3 FreeSpaceGroundTruth::centerOf(const Eigen::Vector3i& index) const {
  return box_W.min + (index.cast<double>() + Vec3::Constant(0.5)) * resolution_m;
}

bool FreeSpaceGroundTruth::isFree(const Vec3& p_W) const {
  const Eigen::Vector3i index = voxelOf(p_W);
  if ((index.array() < 0).any() || (index.array() >= dims.array()).any()) return false;
  return free[static_cast<std::size_t>(index.x()) +
              static_cast<std::size_t>(dims.x()) *
                  (static_cast<std::size_t>(index.y()) +
                   static_cast<std::size_t>(dims.y()) * index.z())] != 0;
}

namespace {

constexpr int kUnbounded = std::numeric_limits<int>::max();

/// 6-connected breadth-first search over a grid of `dims` (x fastest) from
/// `seeds`, entering the voxels `enter` admits, at most `max_steps` steps from
/// a seed. Returns the voxels reached, seeds first, in visit order: the first
/// one meeting a condition is the nearest.
template <class Enter>
std::vector<std::size_t> breadthFirst(const Eigen::Vector3i& dims,
                                      const std::vector<std::size_t>& seeds, const Enter& enter,
                                      int max_steps) {
  const std::size_t nx = static_cast<std::size_t>(dims.x());
  const std::size_t ny = static_cast<std::size_t>(dims.y());
  const std::size_t nz = static_cast<std::size_t>(dims.z());
  const std::size_t stride_z = nx * ny;
  std::vector<int> steps(stride_z * nz, -1);
  std::vector<std::size_t> queue;
  for (std::size_t s : seeds) {
    if (steps[s] >= 0) continue;
    steps[s] = 0;
    queue.push_back(s);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t cell = queue[head];
    if (steps[cell] >= max_steps) continue;
    const auto visit = [&](std::size_t next) {
      if (steps[next] >= 0 || !enter(next)) return;
      steps[next] = steps[cell] + 1;
      queue.push_back(next);
    };
    const std::size_t i = cell % nx;
    const std::size_t j = (cell / nx) % ny;
    const std::size_t k = cell / stride_z;
    if (i > 0) visit(cell - 1);
    if (i + 1 < nx) visit(cell + 1);
    if (j > 0) visit(cell - nx);
    if (j + 1 < ny) visit(cell + nx);
    if (k > 0) visit(cell - stride_z);
    if (k + 1 < nz) visit(cell + stride_z);
  }
  return queue;
}

/// computeFreeSpace's passage rule on a finished flood fill: keeps in
/// truth.free only the reachable voxels within r + 1 steps of the voxels the
/// robot fits around (no structure within r voxels, Chebyshev) that are
/// connected to the start.
void restrictToAccessible(FreeSpaceGroundTruth& truth, const std::vector<std::uint8_t>& state,
                          std::size_t start_cell, int r) {
  const Eigen::Vector3i& dims = truth.dims;
  const std::size_t total = truth.free.size();
  const auto linear = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y()) * k);
  };
  std::vector<std::uint8_t> near(total, 0);  // within r voxels of structure
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (state[linear(i, j, k)] != kStructure) continue;
        for (int c = std::max(0, k - r); c <= std::min(dims.z() - 1, k + r); ++c) {
          for (int b = std::max(0, j - r); b <= std::min(dims.y() - 1, j + r); ++b) {
            for (int a = std::max(0, i - r); a <= std::min(dims.x() - 1, i + r); ++a) {
              near[linear(a, b, c)] = 1;
            }
          }
        }
      }
    }
  }
  const auto reachable = [&](std::size_t cell) { return truth.free[cell] != 0; };
  // The fitting voxel nearest the start (the start itself may sit close to
  // the structure).
  const std::vector<std::size_t> around_start =
      breadthFirst(dims, {start_cell}, reachable, kUnbounded);
  const auto seed = std::find_if(around_start.begin(), around_start.end(),
                                 [&](std::size_t cell) { return !near[cell]; });
  if (seed == around_start.end()) {
    throw GroundTruthError(
        "free-space ground truth: no voxel reachable from the start is clear of the structure by " +
        std::to_string(r) + " voxels (run.ground_truth_min_passage_m too large for this scene?)");
  }
  const std::vector<std::size_t> core = breadthFirst(
      dims, {*seed}, [&](std::size_t cell) { return reachable(cell) && !near[cell]; }, kUnbounded);
  const std::vector<std::size_t> accessible = breadthFirst(dims, core, reachable, r + 1);
  std::vector<std::uint8_t> free(total, 0);
  for (std::size_t cell : accessible) free[cell] = 1;
  truth.free = std::move(free);
  truth.free_count = accessible.size();
}

}  // namespace

Vec3 freeSpaceGridCells(const Aabb& box_W, double resolution_m) {
  // Whole voxels only: the map keeps the cells whose centres lie in the box,
  // and a voxel of a partial last layer has its centre in a cell just outside
  // it whenever the map's grid is not aligned with the box, so no explorer
  // could ever map it.
  return (box_W.size() / resolution_m + Vec3::Constant(kCandidateSlack))
      .array()
      .floor()
      .max(1.0)
      .matrix();
}

double groundTruthBytes(const Aabb& box_W, double resolution_m, double area_m2, double spacing_m) {
  // Per voxel of the box: the state, near and free grids, the flood fill's
  // queues, and the map's octree of the same cells, which a run holds beside
  // them (measured: a run's peak RSS grows by 37-60 bytes per voxel at
  // 0.03-0.05 m on the quick scene). Per surface point: a float position and
  // weight, the observable flag and the coverage state.
  constexpr double kBytesPerVoxel = 64;
  constexpr double kBytesPerSample = 32;
  const double voxels = freeSpaceGridCells(box_W, resolution_m).prod();
  return kBytesPerVoxel * voxels + kBytesPerSample * area_m2 / (spacing_m * spacing_m);
}

bool triangleIntersectsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  const Vec3 center = box.center();
  return overlapsCenteredBox(a - center, b - center, c - center, 0.5 * box.size());
}

FreeSpaceGroundTruth computeFreeSpace(const TriangleMesh& mesh_W, const Aabb& box_W,
                                      const Vec3& start_W, double resolution_m,
                                      double min_passage_m) {
  if (!(min_passage_m >= 0.0) || !std::isfinite(min_passage_m)) {
    throw GroundTruthError("free-space ground truth: minimum passage " +
                           std::to_string(min_passage_m) + " m must be >= 0");
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw GroundTruthError("free-space ground truth: resolution " + std::to_string(resolution_m) +
                           " m must be positive");
  }
  if ((box_W.max.array() <= box_W.min.array()).any()) {
    throw GroundTruthError("free-space ground truth: box " + formatBox(box_W) +
                           " must have min < max on every axis");
  }
  // One voxel layer would hold more volume than the box itself (the grid's
  // slack: 1.1 to 1.4 m is one 0.3 m layer despite rounding).
  if (((box_W.size() / resolution_m).array() + kCandidateSlack < 1.0).any()) {
    throw GroundTruthError("free-space ground truth: box " + formatBox(box_W) +
                           " is thinner than one voxel (" + std::to_string(resolution_m) +
                           " m, the map's resolution) along some axis");
  }
  if (!box_W.contains(start_W)) {
    throw GroundTruthError("free-space ground truth: start " + formatPoint(start_W) +
                           " is outside the box " + formatBox(box_W));
  }
  FreeSpaceGroundTruth truth;
  truth.resolution_m = resolution_m;
  truth.box_W = box_W;
  const Vec3 cells = freeSpaceGridCells(box_W, resolution_m);
  const double voxel_total = cells.prod();
  if (voxel_total > kMaxVoxels) {
    throw GroundTruthError("free-space ground truth: box " + formatBox(box_W) + " at " +
                           std::to_string(resolution_m) + " m exceeds 2^31 voxels");
  }
  truth.dims = cells.cast<int>();
  const auto total = static_cast<std::size_t>(voxel_total);
  std::vector<std::uint8_t> state(total, kUnvisited);

  VoxelGrid grid(truth.dims, resolution_m);
  for (const Eigen::Vector3i& triangle : mesh_W.triangles) {
    grid.markTriangle(mesh_W.vertices[triangle[0]].cast<double>() - box_W.min,
                      mesh_W.vertices[triangle[1]].cast<double>() - box_W.min,
                      mesh_W.vertices[triangle[2]].cast<double>() - box_W.min, state);
  }

  // A start on the box's max face belongs to the last layer.
  const Eigen::Vector3i start =
      truth.voxelOf(start_W).cwiseMin(truth.dims - Eigen::Vector3i::Ones());
  const std::size_t start_cell = grid.linear(start.x(), start.y(), start.z());
  if (state[start_cell] == kStructure) {
    std::ostringstream message;
    message << "free-space ground truth: start " << formatPoint(start_W)
            << " is inside the structure (its " << resolution_m << " m voxel (" << start.x() << ", "
            << start.y() << ", " << start.z() << ") intersects the mesh)";
    throw GroundTruthError(message.str());
  }

  const std::vector<std::size_t> reached = breadthFirst(
      truth.dims, {start_cell}, [&](std::size_t cell) { return state[cell] != kStructure; },
      kUnbounded);
  for (std::size_t cell : reached) state[cell] = kReached;

  truth.free.assign(total, 0);
  std::size_t structure_count = 0;
  for (std::size_t cell = 0; cell < total; ++cell) {
    if (state[cell] == kReached) truth.free[cell] = 1;
    if (state[cell] == kStructure) ++structure_count;
  }
  const std::size_t reached_count = reached.size();
  truth.free_count = reached_count;
  const double voxel_volume_m3 = resolution_m * resolution_m * resolution_m;
  const int r = static_cast<int>(std::floor((min_passage_m / resolution_m - 1.0) / 2.0 + 1e-9));
  if (r > 0) {
    restrictToAccessible(truth, state, start_cell, r);
    truth.inaccessible_volume_m3 =
        static_cast<double>(reached_count - truth.free_count) * voxel_volume_m3;
  }
  truth.free_volume_m3 = static_cast<double>(truth.free_count) * voxel_volume_m3;
  truth.structure_volume_m3 = static_cast<double>(structure_count) * voxel_volume_m3;
  truth.enclosed_volume_m3 =
      static_cast<double>(total - structure_count - reached_count) * voxel_volume_m3;
  return truth;
}

bool reachesBoxSidesOrTop(const FreeSpaceGroundTruth& free_space) {
  const Eigen::Vector3i& dims = free_space.dims;
  std::size_t cell = 0;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i, ++cell) {
        const bool outer =
            i == 0 || j == 0 || i == dims.x() - 1 || j == dims.y() - 1 || k == dims.z() - 1;
        if (outer && free_space.free[cell] != 0) return true;
      }
    }
  }
  return false;
}

std::size_t countMappedFree(const FreeSpaceGroundTruth& ground_truth,
                            const std::function<bool(const Vec3&)>& is_known_free) {
  std::size_t mapped = 0;
  std::size_t cell = 0;
  Eigen::Vector3i index;
  for (index.z() = 0; index.z() < ground_truth.dims.z(); ++index.z()) {
    for (index.y() = 0; index.y() < ground_truth.dims.y(); ++index.y()) {
      for (index.x() = 0; index.x() < ground_truth.dims.x(); ++index.x(), ++cell) {
        if (ground_truth.free[cell] != 0 && is_known_free(ground_truth.centerOf(index))) {
          ++mapped;
        }
      }
    }
  }
  return mapped;
}

}  // namespace surfscout
