#include "surfscout/eval/observability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "evaluation_internal.hpp"

namespace surfscout {
namespace {

// ------------------------------------------------------------- ray casting

// Bounding-volume hierarchy over the mesh's triangles for occlusion queries:
// median splits on the longest axis of the centroids, up to kLeafSize
// triangles per leaf. The core links no ray tracer, and occlusion is the only
// query the evaluation needs.
class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh) {
    triangles_.reserve(mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      triangles_.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                            mesh.vertices[t[2]].cast<double>()});
    }
    order_.resize(triangles_.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (!triangles_.empty()) build(0, order_.size());
  }

  /// True when a triangle crosses the open segment origin + t·direction, t in (0, t_max).
  bool occluded(const Vec3& origin, const Vec3& direction, double t_max) const {
    if (nodes_.empty()) return false;
    const Vec3 inverse = direction.cwiseInverse();
    std::array<std::uint32_t, 64> stack;
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!hitsBox(node, origin, inverse, t_max)) continue;
      if (node.count > 0) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
          if (hitsTriangle(triangles_[order_[k]], origin, direction, t_max)) return true;
        }
        continue;
      }
      stack[top++] = node.first;  // right child
      stack[top++] = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
    }
    return false;
  }

 private:
  static constexpr std::size_t kLeafSize = 4;

  using Triangle = std::array<Vec3, 3>;

  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: right child
    std::uint32_t count = 0;  // 0 for inner nodes, whose left child follows them
  };

  void build(std::size_t begin, std::size_t end) {
    const std::size_t index = nodes_.size();
    nodes_.emplace_back();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    Vec3 centroid_lo = lo;
    Vec3 centroid_hi = hi;
    for (std::size_t k = begin; k < end; ++k) {
      const Triangle& t = triangles_[order_[k]];
      for (const Vec3& v : t) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const Vec3 centroid = (t[0] + t[1] + t[2]) / 3.0;
      centroid_lo = centroid_lo.cwiseMin(centroid);
      centroid_hi = centroid_hi.cwiseMax(centroid);
    }
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    if (end - begin <= kLeafSize) {
      nodes_[index].first = static_cast<std::uint32_t>(begin);
      nodes_[index].count = static_cast<std::uint32_t>(end - begin);
      return;
    }
    int axis = 0;
    (centroid_hi - centroid_lo).maxCoeff(&axis);
    const std::size_t middle = begin + (end - begin) / 2;
    std::nth_element(
        order_.begin() + static_cast<long>(begin), order_.begin() + static_cast<long>(middle),
        order_.begin() + static_cast<long>(end), [&](std::uint32_t x, std::uint32_t y) {
          const Triangle& tx = triangles_[x];
          const Triangle& ty = triangles_[y];
          return tx[0][axis] + tx[1][axis] + tx[2][axis] < ty[0][axis] + ty[1][axis] + ty[2][axis];
        });
    build(begin, middle);
    nodes_[index].first = static_cast<std::uint32_t>(nodes_.size());
    build(middle, end);
  }

  // Slab test; an infinite inverse (axis-parallel ray) gives ±inf or NaN
  // products, which the min/max below treat as "no constraint" or a miss.
  static bool hitsBox(const Node& node, const Vec3& origin, const Vec3& inverse, double t_max) {
    double t0 = 0.0;
    double t1 = t_max;
    for (int axis = 0; axis < 3; ++axis) {
      double near = (node.lo[axis] - origin[axis]) * inverse[axis];
      double far = (node.hi[axis] - origin[axis]) * inverse[axis];
      if (std::isnan(near) || std::isnan(far)) {
        // Parallel to the slab and on one of its planes: inside it.
        continue;
      }
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near);
      t1 = std::min(t1, far);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Möller–Trumbore.
  static bool hitsTriangle(const Triangle& t, const Vec3& origin, const Vec3& direction,
                           double t_max) {
    const Vec3 e1 = t[1] - t[0];
    const Vec3 e2 = t[2] - t[0];
    const Vec3 p = direction.cross(e2);
    const double det = e1.dot(p);
    if (det == 0) return false;
    const double inverse = 1.0 / det;
    const Vec3 s = origin - t[0];
    const double u = s.dot(p) * inverse;
    if (u < 0 || u > 1) return false;
    const Vec3 q = s.cross(e1);
    const double v = direction.dot(q) * inverse;
    if (v < 0 || u + v > 1) return false;
    const double hit = e2.dot(q) * inverse;
    return hit > 0 && hit < t_max;
  }

  std::vector<Triangle> triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

// --------------------------------------------------------------- visibility

// Rays start this far off the face, so that the face itself is never hit.
constexpr double kRayOffset_m = 1e-3;
// A depth camera returns nothing useful at grazing incidence.
const double kMaxIncidenceCos = std::cos(80.0 * std::numbers::pi / 180.0);
constexpr int kAzimuths = 16;
constexpr int kElevations = 5;

// Flags the reachable free voxels whose 26 neighbours inside the grid are
// reachable free too.
std::vector<std::uint8_t> clearVoxels(const FreeSpaceGroundTruth& free_space) {
  const Eigen::Vector3i& dims = free_space.dims;
  std::vector<std::uint8_t> clear(free_space.free.size(), 0);
  const auto at = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y()) * k);
  };
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (free_space.free[at(i, j, k)] == 0) continue;
        bool all_free = true;
        for (int dk = std::max(k - 1, 0); all_free && dk <= std::min(k + 1, dims.z() - 1); ++dk) {
          for (int dj = std::max(j - 1, 0); all_free && dj <= std::min(j + 1, dims.y() - 1); ++dj) {
            for (int di = std::max(i - 1, 0); di <= std::min(i + 1, dims.x() - 1); ++di) {
              if (free_space.free[at(di, dj, dk)] == 0) {
                all_free = false;
                break;
              }
            }
          }
        }
        clear[at(i, j, k)] = all_free ? 1 : 0;
      }
    }
  }
  return clear;
}

std::vector<Vec3> viewDirections(const ViewElevations& elevations) {
  std::vector<Vec3> directions;
  for (int e = 0; e < kElevations; ++e) {
    const double elevation =
        elevations.min_rad + (elevations.max_rad - elevations.min_rad) * e / (kElevations - 1);
    for (int a = 0; a < kAzimuths; ++a) {
      const double azimuth = 2.0 * std::numbers::pi * a / kAzimuths;
      directions.emplace_back(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    }
  }
  return directions;
}

class VisibilityTest {
 public:
  VisibilityTest(const TriangleMesh& mesh_W, const FreeSpaceGroundTruth& free_space,
                 double max_range_m, double min_range_m, const ViewElevations& elevations)
      : free_space_(free_space),
        clear_(clearVoxels(free_space)),
        bvh_(mesh_W),
        directions_(viewDirections(elevations)),
        max_range_m_(max_range_m),
        min_range_m_(min_range_m) {}

  bool observable(const Vec3& center_W, const Vec3& normal_W) const {
    for (const double side : {1.0, -1.0}) {
      const Vec3 normal = side * normal_W;
      const Vec3 origin = center_W + kRayOffset_m * normal;
      for (const Vec3& direction : directions_) {
        if (direction.dot(normal) < kMaxIncidenceCos) continue;
        if (seenAlong(origin, direction)) return true;
      }
    }
    return false;
  }

 private:
  // Walks the voxels the ray crosses (Amanatides & Woo) between the range
  // limits and the box. The first clear voxel is the only one to check
  // against the mesh: if the mesh blocks the segment to it, it blocks the
  // segments to every later one. The sensor is put mid-way through that voxel.
  bool seenAlong(const Vec3& origin, const Vec3& direction) const {
    const Aabb& box = free_space_.box_W;
    double t_begin = min_range_m_;
    double t_end = max_range_m_;
    for (int axis = 0; axis < 3; ++axis) {
      if (direction[axis] == 0) {
        if (origin[axis] < box.min[axis] || origin[axis] > box.max[axis]) return false;
        continue;
      }
      double t0 = (box.min[axis] - origin[axis]) / direction[axis];
      double t1 = (box.max[axis] - origin[axis]) / direction[axis];
      if (t0 > t1) std::swap(t0, t1);
      t_begin = std::max(t_begin, t0);
      t_end = std::min(t_end, t1);
    }
    if (t_begin > t_end) return false;

    const double resolution_m = free_space_.resolution_m;
    const Eigen::Vector3i& dims = free_space_.dims;
    const Vec3 grid = (origin + t_begin * direction - box.min) / resolution_m;
    const std::array<long, 3> stride{1, dims.x(), static_cast<long>(dims.x()) * dims.y()};
    std::array<int, 3> index{};
    std::array<int, 3> step{};
    std::array<double, 3> t_next{};
    std::array<double, 3> t_delta{};
    long cell = 0;
    for (int axis = 0; axis < 3; ++axis) {
      index[axis] = std::clamp(static_cast<int>(std::floor(grid[axis])), 0, dims[axis] - 1);
      cell += index[axis] * stride[axis];
      if (direction[axis] > 0) {
        step[axis] = 1;
        t_delta[axis] = resolution_m / direction[axis];
        t_next[axis] = t_begin + (index[axis] + 1 - grid[axis]) * t_delta[axis];
      } else if (direction[axis] < 0) {
        step[axis] = -1;
        t_delta[axis] = -resolution_m / direction[axis];
        t_next[axis] = t_begin + (grid[axis] - index[axis]) * t_delta[axis];
      } else {
        t_delta[axis] = t_next[axis] = std::numeric_limits<double>::infinity();
      }
    }
    double t_enter = t_begin;
    while (true) {
      const int axis =
          static_cast<int>(std::min_element(t_next.begin(), t_next.end()) - t_next.begin());
      const double t_leave = std::min(t_next[axis], t_end);
      if (clear_[static_cast<std::size_t>(cell)] != 0) {
        return !bvh_.occluded(origin, direction, 0.5 * (t_enter + t_leave));
      }
      if (t_next[axis] >= t_end) return false;
      t_enter = t_next[axis];
      index[axis] += step[axis];
      if (index[axis] < 0 || index[axis] >= dims[axis]) return false;
      cell += step[axis] * stride[axis];
      t_next[axis] += t_delta[axis];
    }
  }

  const FreeSpaceGroundTruth& free_space_;
  std::vector<std::uint8_t> clear_;
  TriangleBvh bvh_;
  std::vector<Vec3> directions_;
  double max_range_m_;
  double min_range_m_;
};

}  // namespace

ViewElevations viewElevations(const SensorModel& sensor) {
  const double half_fov_rad = 0.5 * sensor.fov_vertical_rad;
  if (!(half_fov_rad > 0) || !(half_fov_rad < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument("viewElevations: fov_vertical_rad = " +
                                formatNumber(sensor.fov_vertical_rad) + " must be in (0, pi)");
  }
  // With level image rows the centre column lies in a vertical plane, so its
  // rays span the optical axis's elevation plus or minus half the field of
  // view; the directions back from the surface are those reversed.
  const Vec3 axis_B = sensor.T_B_C.linear().col(2).normalized();
  const double axis_rad = std::asin(std::clamp(axis_B.z(), -1.0, 1.0));
  constexpr double kVertical_rad = 0.5 * std::numbers::pi;
  return {std::max(-kVertical_rad, -axis_rad - half_fov_rad),
          std::min(kVertical_rad, -axis_rad + half_fov_rad)};
}

void computeObservability(SurfaceGroundTruth& ground_truth, const TriangleMesh& mesh_W,
                          const FreeSpaceGroundTruth& free_space, double max_range_m,
                          double min_range_m, ViewElevations elevations) {
  if (!(min_range_m >= 0) || !(max_range_m > min_range_m) || !std::isfinite(max_range_m)) {
    throw std::invalid_argument("computeObservability: ranges [" + formatNumber(min_range_m) +
                                ", " + formatNumber(max_range_m) +
                                "] m must satisfy 0 <= min < max < inf");
  }
  if (!(elevations.min_rad >= -0.5 * std::numbers::pi) ||
      !(elevations.max_rad <= 0.5 * std::numbers::pi) ||
      !(elevations.min_rad < elevations.max_rad)) {
    throw std::invalid_argument(
        "computeObservability: elevations [" + formatNumber(elevations.min_rad) + ", " +
        formatNumber(elevations.max_rad) + "] rad must satisfy -pi/2 <= min < max <= pi/2");
  }
  if (free_space.free.empty() || !(free_space.resolution_m > 0)) {
    throw std::invalid_argument("computeObservability: the free-space ground truth is empty");
  }
  const VisibilityTest test(mesh_W, free_space, max_range_m, min_range_m, elevations);
  ground_truth.observable.assign(ground_truth.points_W.size(), 0);
  double observable_area = 0;
  for (const SurfacePatch& patch : ground_truth.patches) {
    if (!test.observable(patch.center_W.cast<double>(), patch.normal_W.cast<double>())) continue;
    for (std::size_t k = patch.first_point; k < patch.first_point + patch.point_count; ++k) {
      ground_truth.observable[k] = 1;
      observable_area += ground_truth.weights_m2[k];
    }
  }
  ground_truth.observable_share = ground_truth.area_m2 > 0
                                      ? observable_area / ground_truth.area_m2
                                      : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace surfscout
