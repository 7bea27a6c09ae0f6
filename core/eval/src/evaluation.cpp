#include "surfscout/eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace surfscout {
namespace {

// ------------------------------------------------------------------ sampling

// A convex polygon; a triangle clipped by the six box planes has at most 9
// vertices, and by four more lattice lines at most 13.
template <class Point>
struct Polygon {
  static constexpr int kCapacity = 16;
  std::array<Point, kCapacity> vertices;
  int size = 0;

  void push(const Point& p) { vertices[static_cast<std::size_t>(size++)] = p; }
  const Point& operator[](int i) const { return vertices[static_cast<std::size_t>(i)]; }
  bool empty() const { return size < 3; }
};

using Polygon2 = Polygon<Eigen::Vector2d>;
using Polygon3 = Polygon<Vec3>;

// Sutherland–Hodgman against the half-space sign * (p[axis] - value) >= 0.
// New vertices get exactly `value` on `axis`, so that later span queries at
// the clip line see the edge the clip made.
template <class Point>
Polygon<Point> clip(const Polygon<Point>& polygon, int axis, double value, double sign) {
  Polygon<Point> out;
  for (int i = 0; i < polygon.size; ++i) {
    const Point& p = polygon[i];
    const Point& q = polygon[(i + 1) % polygon.size];
    const double dp = sign * (p[axis] - value);
    const double dq = sign * (q[axis] - value);
    if (dp >= 0) out.push(p);
    if ((dp > 0 && dq < 0) || (dp < 0 && dq > 0)) {
      Point cut = p + (dp / (dp - dq)) * (q - p);
      cut[axis] = value;
      out.push(cut);
    }
  }
  return out;
}

template <class Point>
Polygon<Point> clipBand(const Polygon<Point>& polygon, int axis, double lo, double hi) {
  return clip(clip(polygon, axis, lo, 1.0), axis, hi, -1.0);
}

// Extent of the polygon along `axis`.
std::pair<double, double> extent(const Polygon2& polygon, int axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < polygon.size; ++i) {
    lo = std::min(lo, polygon[i][axis]);
    hi = std::max(hi, polygon[i][axis]);
  }
  return {lo, hi};
}

// The u-interval where the convex polygon meets the line v = `v` (empty: lo > hi).
std::pair<double, double> spanAt(const Polygon2& polygon, double v) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int i = 0; i < polygon.size; ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size];
    if ((p.y() < v && q.y() < v) || (p.y() > v && q.y() > v)) continue;
    if (p.y() == q.y()) {
      lo = std::min({lo, p.x(), q.x()});
      hi = std::max({hi, p.x(), q.x()});
    } else {
      const double u = p.x() + (v - p.y()) / (q.y() - p.y()) * (q.x() - p.x());
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
  }
  return {lo, hi};
}

// Shoelace area and area centroid, taken relative to the first vertex so
// that cancellation errors scale with the piece, not with its distance from
// the lattice origin.
std::pair<double, Eigen::Vector2d> areaAndCentroid(const Polygon2& polygon) {
  double twice_area = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  const Eigen::Vector2d& base = polygon[0];
  for (int i = 1; i + 1 < polygon.size; ++i) {
    const Eigen::Vector2d p = polygon[i] - base;
    const Eigen::Vector2d q = polygon[i + 1] - base;
    const double cross = p.x() * q.y() - q.x() * p.y();
    twice_area += cross;
    moment += cross * (p + q);
  }
  if (twice_area == 0) return {0.0, base};
  return {0.5 * std::abs(twice_area), base + moment / (3.0 * twice_area)};
}

Polygon3 clipToBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  Polygon3 polygon;
  polygon.push(a);
  polygon.push(b);
  polygon.push(c);
  for (int axis = 0; axis < 3 && !polygon.empty(); ++axis) {
    polygon = clipBand(polygon, axis, box.min[axis], box.max[axis]);
  }
  return polygon;
}

// Area and perimeter of the part of triangle t inside the box.
std::pair<double, double> clippedAreaAndPerimeter(const TriangleMesh& mesh,
                                                  const Eigen::Vector3i& t, const Aabb& box) {
  const Polygon3 clipped =
      clipToBox(mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                mesh.vertices[t[2]].cast<double>(), box);
  if (clipped.empty()) return {0.0, 0.0};
  Vec3 twice_area = Vec3::Zero();
  double perimeter = 0;
  for (int i = 0; i < clipped.size; ++i) {
    const Vec3& p = clipped[i];
    const Vec3& q = clipped[(i + 1) % clipped.size];
    perimeter += (q - p).norm();
    twice_area += (p - clipped[0]).cross(q - clipped[0]);
  }
  return {0.5 * twice_area.norm(), perimeter};
}

constexpr double kMinPieceArea = 1e-9;  // fraction of a lattice cell

// Emits the samples of one triangle. The lattice is anchored at vertex a with
// u along edge ab; patches are k x k lattice cells, and the points of a patch
// are emitted together so that a patch is a range of points.
class TriangleSampler {
 public:
  TriangleSampler(SurfaceGroundTruth& truth, int cells_per_patch)
      : truth_(truth), spacing_m_(truth.spacing_m), cells_per_patch_(cells_per_patch) {}

  void sample(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 normal = (b - a).cross(c - a);
    if (!(normal.norm() > 0)) return;
    const Polygon3 clipped = clipToBox(a, b, c, truth_.box_W);
    if (clipped.empty()) return;
    origin_ = a;
    axis_u_ = (b - a).normalized();
    normal_ = normal.normalized();
    axis_v_ = normal_.cross(axis_u_);
    Polygon2 flat;
    for (int i = 0; i < clipped.size; ++i) {
      const Vec3 d = clipped[i] - a;
      flat.push(Eigen::Vector2d(d.dot(axis_u_), d.dot(axis_v_)));
    }
    const double patch_m = spacing_m_ * cells_per_patch_;
    const auto [v_lo, v_hi] = extent(flat, 1);
    for (long pj = cellIndex(v_lo, patch_m); pj <= cellIndex(v_hi, patch_m); ++pj) {
      const Polygon2 row = clipBand(flat, 1, pj * patch_m, (pj + 1) * patch_m);
      if (row.empty()) continue;
      const auto [u_lo, u_hi] = extent(row, 0);
      for (long pi = cellIndex(u_lo, patch_m); pi <= cellIndex(u_hi, patch_m); ++pi) {
        const Polygon2 patch = clipBand(row, 0, pi * patch_m, (pi + 1) * patch_m);
        if (!patch.empty()) samplePatch(patch, pi * cells_per_patch_, pj * cells_per_patch_);
      }
    }
  }

 private:
  long cellIndex(double coordinate, double size) const {
    return static_cast<long>(std::floor(coordinate / size));
  }

  void samplePatch(const Polygon2& patch, long i0, long j0) {
    const double s = spacing_m_;
    const std::size_t first = truth_.points_W.size();
    double patch_area = 0;
    Eigen::Vector2d patch_moment = Eigen::Vector2d::Zero();
    const auto emit = [&](const Eigen::Vector2d& p, double area) {
      const Vec3 p_W = origin_ + p.x() * axis_u_ + p.y() * axis_v_;
      truth_.points_W.push_back(p_W.cast<float>());
      truth_.weights_m2.push_back(static_cast<float>(area));
      patch_area += area;
      patch_moment += area * p;
    };
    const auto [v_lo, v_hi] = extent(patch, 1);
    const long j_end = std::min(j0 + cells_per_patch_ - 1, cellIndex(v_hi, s));
    for (long j = std::max(j0, cellIndex(v_lo, s)); j <= j_end; ++j) {
      const double v0 = j * s;
      const double v1 = (j + 1) * s;
      const Polygon2 row = clipBand(patch, 1, v0, v1);
      if (row.empty()) continue;
      // A cell lies wholly inside the convex row when its u-range lies inside
      // the row's spans on both of its edges: those cells need no clipping.
      const auto [lo0, hi0] = spanAt(row, v0);
      const auto [lo1, hi1] = spanAt(row, v1);
      const double full_lo = std::max(lo0, lo1);
      const double full_hi = std::min(hi0, hi1);
      const auto [u_lo, u_hi] = extent(row, 0);
      const long i_end = std::min(i0 + cells_per_patch_ - 1, cellIndex(u_hi, s));
      for (long i = std::max(i0, cellIndex(u_lo, s)); i <= i_end; ++i) {
        const double u0 = i * s;
        const double u1 = (i + 1) * s;
        if (u0 >= full_lo && u1 <= full_hi) {
          emit(Eigen::Vector2d(u0 + 0.5 * s, v0 + 0.5 * s), s * s);
          continue;
        }
        const auto [area, centroid] = areaAndCentroid(clipBand(row, 0, u0, u1));
        // Slivers left by a clip line that meets an edge (area ~1e-16 s²)
        // have no meaningful centroid; what they drop is below 1e-9 of a cell.
        if (area > kMinPieceArea * s * s) emit(centroid, area);
      }
    }
    const std::size_t count = truth_.points_W.size() - first;
    if (count == 0) return;
    const Eigen::Vector2d center = patch_moment / patch_area;
    SurfacePatch record;
    record.center_W = (origin_ + center.x() * axis_u_ + center.y() * axis_v_).cast<float>();
    record.normal_W = normal_.cast<float>();
    record.first_point = first;
    record.point_count = static_cast<std::uint32_t>(count);
    truth_.patches.push_back(record);
  }

  SurfaceGroundTruth& truth_;
  double spacing_m_;
  long cells_per_patch_;
  Vec3 origin_, axis_u_, axis_v_, normal_;
};

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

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

// ----------------------------------------------------------------- coverage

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

void requirePositive(double value, const std::string& name, const std::string& where) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(where + ": " + name + " = " + formatNumber(value) +
                                " must be positive and finite");
  }
}

}  // namespace

double areaInBox(const TriangleMesh& mesh_W, const Aabb& box_W) {
  double area = 0;
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    area += clippedAreaAndPerimeter(mesh_W, t, box_W).first;
  }
  return area;
}

SurfaceGroundTruth sampleSurface(const TriangleMesh& mesh_W, const Aabb& box_W, double spacing_m,
                                 double patch_size_m) {
  requirePositive(spacing_m, "spacing_m", "sampleSurface");
  requirePositive(patch_size_m, "patch_size_m", "sampleSurface");
  if (box_W.empty() || !box_W.min.allFinite() || !box_W.max.allFinite()) {
    throw std::invalid_argument("sampleSurface: the box must be finite with min <= max");
  }
  SurfaceGroundTruth truth;
  truth.box_W = box_W;
  truth.spacing_m = spacing_m;
  const int cells_per_patch =
      std::max(1, static_cast<int>(std::floor(patch_size_m / spacing_m + 1e-9)));
  truth.patch_size_m = cells_per_patch * spacing_m;
  truth.observable_share = std::numeric_limits<double>::quiet_NaN();

  // One reservation, from the clipped areas and perimeters, so that tens of
  // millions of points never reallocate.
  double expected_points = 0;
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    const auto [area, perimeter] = clippedAreaAndPerimeter(mesh_W, t, box_W);
    if (area > 0)
      expected_points += area / (spacing_m * spacing_m) + 2.0 * perimeter / spacing_m + 4;
  }
  truth.points_W.reserve(static_cast<std::size_t>(expected_points));
  truth.weights_m2.reserve(static_cast<std::size_t>(expected_points));

  TriangleSampler sampler(truth, cells_per_patch);
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    sampler.sample(mesh_W.vertices[t[0]].cast<double>(), mesh_W.vertices[t[1]].cast<double>(),
                   mesh_W.vertices[t[2]].cast<double>());
  }
  truth.area_m2 = std::accumulate(truth.weights_m2.begin(), truth.weights_m2.end(), 0.0);
  return truth;
}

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

CoverageResult evaluateCoverage(const SurfaceGroundTruth& ground_truth,
                                const std::vector<SurfacePoint>& reconstruction_W,
                                double threshold_m) {
  requirePositive(threshold_m, "threshold_m", "evaluateCoverage");
  const std::size_t n = ground_truth.points_W.size();
  if (ground_truth.weights_m2.size() != n) {
    throw std::invalid_argument(
        "evaluateCoverage: " + std::to_string(ground_truth.weights_m2.size()) + " weights for " +
        std::to_string(n) + " ground-truth points");
  }
  const bool has_observability = !ground_truth.observable.empty();
  if (has_observability && ground_truth.observable.size() != n) {
    throw std::invalid_argument(
        "evaluateCoverage: " + std::to_string(ground_truth.observable.size()) +
        " observable flags for " + std::to_string(n) + " ground-truth points");
  }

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
