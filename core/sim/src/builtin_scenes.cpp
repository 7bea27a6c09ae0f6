#include "surfscout/sim/builtin_scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

// Collects a scene's faces, every face outward. Parts built separately may
// touch along a face: both then emit the same quad with opposite orientation,
// and finishing drops the pair, which leaves the surface of the union. Faces on
// the ground plane z = 0 facing down are dropped too: no camera can see them,
// and they would only lower the coverage a perfect explorer could reach.
class MeshBuilder {
 public:
  int vertex(const Vec3& p) {
    vertices_.push_back(p.cast<float>());
    return static_cast<int>(vertices_.size()) - 1;
  }
  void triangle(int a, int b, int c) { triangles_.emplace_back(a, b, c); }
  // Corners counter-clockwise seen from outside.
  void quad(int a, int b, int c, int d) { quads_.push_back({a, b, c, d}); }

  TriangleMesh finish() && {
    using Corner = std::array<float, 3>;
    std::map<std::array<Corner, 4>, std::vector<std::size_t>> by_corners;
    for (std::size_t i = 0; i < quads_.size(); ++i) {
      std::array<Corner, 4> key;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3f& p = vertices_[quads_[i][k]];
        key[k] = {p.x(), p.y(), p.z()};
      }
      std::sort(key.begin(), key.end());
      by_corners[key].push_back(i);
    }
    std::vector<bool> inside(quads_.size(), false);
    for (const auto& [corners, copies] : by_corners) {
      if (copies.size() == 1) continue;
      if (copies.size() != 2 || normal(quads_[copies[0]]).dot(normal(quads_[copies[1]])) >= 0) {
        throw std::logic_error("builtin scene: a face is shared other than by two touching parts");
      }
      inside[copies[0]] = inside[copies[1]] = true;
    }
    std::vector<Eigen::Vector3i> triangles = std::move(triangles_);
    for (std::size_t i = 0; i < quads_.size(); ++i) {
      if (inside[i]) continue;
      const auto& q = quads_[i];
      triangles.emplace_back(q[0], q[1], q[2]);
      triangles.emplace_back(q[0], q[2], q[3]);
    }
    TriangleMesh mesh;
    mesh.vertices = std::move(vertices_);
    for (const Eigen::Vector3i& t : triangles) {
      const Eigen::Vector3f& a = mesh.vertices[t[0]];
      const Eigen::Vector3f& b = mesh.vertices[t[1]];
      const Eigen::Vector3f& c = mesh.vertices[t[2]];
      const bool on_ground = a.z() == 0.0f && b.z() == 0.0f && c.z() == 0.0f;
      if (on_ground && (b - a).cross(c - a).z() < 0.0f) continue;
      mesh.triangles.push_back(t);
    }
    return mesh;
  }

 private:
  Eigen::Vector3f normal(const std::array<int, 4>& q) const {
    return (vertices_[q[2]] - vertices_[q[0]]).cross(vertices_[q[3]] - vertices_[q[1]]);
  }

  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<std::array<int, 4>> quads_;
};

Aabb box(const Vec3& min, const Vec3& max) { return Aabb{min, max}; }

// Union of axis-aligned solids minus holes as one closed surface. The boxes'
// faces cut space into a rectilinear grid whose cells are solid or empty; only
// faces between a solid and an empty cell are emitted, so touching or
// overlapping boxes leave no inner faces and every edge is shared.
// `extra_planes` add cuts so that a face matches the seams of a touching part.
void addRectilinearSolid(MeshBuilder& mesh, const std::vector<Aabb>& solids,
                         const std::vector<Aabb>& holes,
                         const std::array<std::vector<double>, 3>& extra_planes = {}) {
  std::array<std::vector<double>, 3> planes = extra_planes;
  for (const auto* boxes : {&solids, &holes}) {
    for (const Aabb& b : *boxes) {
      for (int axis = 0; axis < 3; ++axis) {
        planes[axis].push_back(b.min[axis]);
        planes[axis].push_back(b.max[axis]);
      }
    }
  }
  Eigen::Vector3i cells;
  for (int axis = 0; axis < 3; ++axis) {
    std::sort(planes[axis].begin(), planes[axis].end());
    planes[axis].erase(std::unique(planes[axis].begin(), planes[axis].end()), planes[axis].end());
    cells[axis] = static_cast<int>(planes[axis].size()) - 1;
  }
  const auto cellIndex = [&](const Eigen::Vector3i& c) {
    return c.x() + cells.x() * (c.y() + cells.y() * c.z());
  };
  std::vector<char> filled(static_cast<std::size_t>(cells.prod()), 0);
  Eigen::Vector3i c;
  for (c.z() = 0; c.z() < cells.z(); ++c.z()) {
    for (c.y() = 0; c.y() < cells.y(); ++c.y()) {
      for (c.x() = 0; c.x() < cells.x(); ++c.x()) {
        Vec3 center;
        for (int axis = 0; axis < 3; ++axis) {
          center[axis] = 0.5 * (planes[axis][c[axis]] + planes[axis][c[axis] + 1]);
        }
        const auto holds = [&](const Aabb& b) { return b.contains(center); };
        filled[cellIndex(c)] = std::any_of(solids.begin(), solids.end(), holds) &&
                               std::none_of(holes.begin(), holes.end(), holds);
      }
    }
  }
  const auto isFilled = [&](const Eigen::Vector3i& cell) {
    return (cell.array() >= 0).all() && (cell.array() < cells.array()).all() &&
           filled[cellIndex(cell)];
  };
  std::map<std::array<int, 3>, int> corners;
  const auto corner = [&](const Eigen::Vector3i& g) {
    const auto [it, inserted] = corners.try_emplace({g.x(), g.y(), g.z()}, -1);
    if (inserted) {
      it->second = mesh.vertex(Vec3(planes[0][g.x()], planes[1][g.y()], planes[2][g.z()]));
    }
    return it->second;
  };
  for (c.z() = 0; c.z() < cells.z(); ++c.z()) {
    for (c.y() = 0; c.y() < cells.y(); ++c.y()) {
      for (c.x() = 0; c.x() < cells.x(); ++c.x()) {
        if (!filled[cellIndex(c)]) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            Eigen::Vector3i neighbour = c;
            neighbour[axis] += side == 1 ? 1 : -1;
            if (isFilled(neighbour)) continue;
            // (b, c) cyclic after `axis`, so the b-c square's normal is +axis.
            const int ab = (axis + 1) % 3;
            const int ac = (axis + 2) % 3;
            Eigen::Vector3i g = c;
            g[axis] += side;
            std::array<int, 4> ids;
            for (int k = 0; k < 4; ++k) {
              Eigen::Vector3i q = g;
              q[ab] += (k == 1 || k == 2) ? 1 : 0;
              q[ac] += (k >= 2) ? 1 : 0;
              ids[k] = corner(q);
            }
            if (side == 1) {
              mesh.quad(ids[0], ids[1], ids[2], ids[3]);
            } else {
              mesh.quad(ids[0], ids[3], ids[2], ids[1]);
            }
          }
        }
      }
    }
  }
}

// Convex rings swept into a closed solid. Every ring lists its corners
// counter-clockwise about the sweep direction and all rings have the same
// count, except that a last ring of one point closes the solid with an apex.
// Two consecutive rings at the same height make a horizontal step.
void addLoft(MeshBuilder& mesh, const std::vector<std::vector<Vec3>>& rings) {
  std::vector<std::vector<int>> ids;
  for (const auto& ring : rings) {
    std::vector<int>& ring_ids = ids.emplace_back();
    for (const Vec3& p : ring) ring_ids.push_back(mesh.vertex(p));
  }
  const auto cap = [&](std::size_t r, bool facing_forward) {
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : rings[r]) centroid += p;
    const int center = mesh.vertex(centroid / static_cast<double>(rings[r].size()));
    const std::size_t n = ids[r].size();
    for (std::size_t i = 0; i < n; ++i) {
      const int a = ids[r][i];
      const int b = ids[r][(i + 1) % n];
      if (facing_forward) {
        mesh.triangle(center, a, b);
      } else {
        mesh.triangle(center, b, a);
      }
    }
  };
  cap(0, false);
  for (std::size_t r = 0; r + 1 < rings.size(); ++r) {
    const std::size_t n = ids[r].size();
    for (std::size_t i = 0; i < n; ++i) {
      const int a0 = ids[r][i];
      const int a1 = ids[r][(i + 1) % n];
      if (ids[r + 1].size() == 1) {
        mesh.triangle(a0, a1, ids[r + 1][0]);
      } else {
        mesh.quad(a0, a1, ids[r + 1][(i + 1) % n], ids[r + 1][i]);
      }
    }
  }
  if (rings.back().size() > 1) cap(rings.size() - 1, true);
}

std::vector<Vec3> circle(const Vec3& center, const Vec3& axis, double radius_m, int segments) {
  const Vec3 e1 = axis.unitOrthogonal();
  const Vec3 e2 = axis.normalized().cross(e1);
  std::vector<Vec3> ring;
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * kPi * i / segments;
    ring.push_back(center + radius_m * (std::cos(angle) * e1 + std::sin(angle) * e2));
  }
  return ring;
}

std::vector<Vec3> square(double x_min, double y_min, double x_max, double y_max, double z) {
  return {Vec3(x_min, y_min, z), Vec3(x_max, y_min, z), Vec3(x_max, y_max, z),
          Vec3(x_min, y_max, z)};
}

// Upright cylinder-like solid: (radius, height) profile from the ground up.
void addRevolved(MeshBuilder& mesh, const Vec2& center_xy,
                 const std::vector<std::pair<double, double>>& profile, int segments) {
  std::vector<std::vector<Vec3>> rings;
  for (const auto& [radius_m, z_m] : profile) {
    rings.push_back(
        circle(Vec3(center_xy.x(), center_xy.y(), z_m), Vec3::UnitZ(), radius_m, segments));
  }
  addLoft(mesh, rings);
}

// A planar region in a wall's (u, v) coordinates as counter-clockwise
// triangles. Points closer than the weld tolerance are one point, so regions
// built piece by piece share their seams.
class Outline {
 public:
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c) {
    const Vec2 ab = b - a;
    const Vec2 ac = c - a;
    if (ab.x() * ac.y() - ab.y() * ac.x() <= 0) {
      throw std::logic_error("builtin scene: outline triangle not counter-clockwise");
    }
    triangles_.push_back({point(a), point(b), point(c)});
  }
  void quad(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  const std::vector<Vec2>& points() const { return points_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  static constexpr double kWeld = 1e-9;
  int point(const Vec2& p) {
    const std::pair<long long, long long> key{std::llround(p.x() / kWeld),
                                              std::llround(p.y() / kWeld)};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  std::vector<Vec2> points_;
  std::vector<std::array<int, 3>> triangles_;
  std::map<std::pair<long long, long long>, int> index_;
};

// Places an outline in W: (u, v, w) -> origin + u*U + v*V + w*(U x V).
struct WallFrame {
  Vec3 origin;
  Vec3 u;
  Vec3 v;
  Vec3 at(const Vec2& uv, double w) const {
    return origin + uv.x() * u + uv.y() * v + w * u.cross(v);
  }
};

// The outline swept along w from w0 to w1 into a closed solid: both caps, and
// one side quad for every boundary edge (an edge used by a single triangle).
void addExtrusion(MeshBuilder& mesh, const Outline& outline, const WallFrame& frame, double w0,
                  double w1) {
  std::vector<int> back;
  std::vector<int> front;
  for (const Vec2& p : outline.points()) {
    back.push_back(mesh.vertex(frame.at(p, w0)));
    front.push_back(mesh.vertex(frame.at(p, w1)));
  }
  std::set<std::pair<int, int>> edges;
  for (const auto& t : outline.triangles()) {
    mesh.triangle(front[t[0]], front[t[1]], front[t[2]]);
    mesh.triangle(back[t[0]], back[t[2]], back[t[1]]);
    for (int k = 0; k < 3; ++k) edges.emplace(t[k], t[(k + 1) % 3]);
  }
  for (const auto& t : outline.triangles()) {
    for (int k = 0; k < 3; ++k) {
      const int i = t[k];
      const int j = t[(k + 1) % 3];
      if (!edges.contains({j, i})) mesh.quad(back[i], back[j], front[j], front[i]);
    }
  }
}

// One bay of a wall, u in [u_min, u_max] and v in [0, top], pierced at its
// centre by a round-arched opening: straight jambs from the sill to the
// springing line, then a semicircle. Each spandrel above the springing line
// is a fan from its top corner, which sees its whole quarter of the arch, so
// the bay's sides have corners only at 0, sill, springing and top.
struct ArchBay {
  double u_min = 0;
  double u_max = 0;
  double sill_v = 0;
  double spring_v = 0;
  double radius = 0;
  double top_v = 0;
  int segments = 16;  // along the semicircle; even
};

void addArchBay(Outline& outline, const ArchBay& bay) {
  // Sides exactly at u_min and u_max, where neighbouring parts meet them.
  const double c = 0.5 * (bay.u_min + bay.u_max);
  const double r = bay.radius;
  const double left = bay.u_min;
  const double right = bay.u_max;
  const double q = bay.sill_v;
  const double s = bay.spring_v;
  const double t = bay.top_v;
  if (q > 0) {
    outline.quad({left, 0}, {c - r, 0}, {c - r, q}, {left, q});
    outline.quad({c - r, 0}, {c + r, 0}, {c + r, q}, {c - r, q});
    outline.quad({c + r, 0}, {right, 0}, {right, q}, {c + r, q});
  }
  outline.quad({left, q}, {c - r, q}, {c - r, s}, {left, s});
  outline.quad({c + r, q}, {right, q}, {right, s}, {c + r, s});

  const int n = bay.segments;
  const auto arc = [&](int k) {
    const double angle = kPi * k / n;
    return Vec2(c + r * std::cos(angle), s + r * std::sin(angle));
  };
  const Vec2 right_top(right, t);
  const Vec2 left_top(left, t);
  const Vec2 middle_top(c, t);
  outline.triangle(right_top, arc(0), {right, s});
  for (int k = 0; k < n / 2; ++k) outline.triangle(right_top, arc(k + 1), arc(k));
  outline.triangle(right_top, middle_top, arc(n / 2));
  outline.triangle(left_top, {left, s}, arc(n));
  for (int k = n; k > n / 2; --k) outline.triangle(left_top, arc(k), arc(k - 1));
  outline.triangle(left_top, arc(n / 2), middle_top);
}

BuiltinScene makeQuick() {
  MeshBuilder mesh;
  addRectilinearSolid(mesh, {box({0.5, -1.5, 0}, {3.5, 1.5, 3})}, {});
  addRevolved(mesh, {-2, 2}, {{0.75, 0}, {0.75, 3}}, 32);
  return {std::move(mesh).finish(), box({-6, -6, 0}, {6, 6, 5}), Pose4{Vec3(-4.5, -4.5, 1.5), 0.0}};
}

BuiltinScene makePlant() {
  MeshBuilder mesh;
  // Storage tanks with conical roofs.
  addRevolved(mesh, {-17, 8}, {{3, 0}, {3, 8}, {1.5, 9.2}}, 48);
  addRevolved(mesh, {-17, -2}, {{3, 0}, {3, 8}, {1.5, 9.2}}, 48);
  addRevolved(mesh, {-6, 10}, {{2.5, 0}, {2.5, 6}, {1.2, 7}}, 48);
  // Tapered stack, taller than the box.
  addRevolved(mesh, {19, 10}, {{1.5, 0}, {1.0, 16}}, 32);

  // Hall: 0.3 m walls, flat roof slab with a 0.2 m overhang, door and windows.
  const double wall_lo = 0.9;  // hole extents through the walls (beyond both faces)
  std::vector<Aabb> openings = {
      box({7, wall_lo, 0}, {9, 1.4, 3}),  // door
      box({3.5, wall_lo, 2.5}, {5, 1.4, 3.7}),
      box({11, wall_lo, 2.5}, {12.5, 1.4, 3.7}),
      box({3.5, 10.6, 2.5}, {5, 11.1, 3.7}),
      box({7.25, 10.6, 2.5}, {8.75, 11.1, 3.7}),
      box({11, 10.6, 2.5}, {12.5, 11.1, 3.7}),
      box({1.9, 4, 2.5}, {2.4, 5.5, 3.7}),
      box({1.9, 6.5, 2.5}, {2.4, 8, 3.7}),
      box({13.6, 4, 2.5}, {14.1, 5.5, 3.7}),
      box({13.6, 6.5, 2.5}, {14.1, 8, 3.7}),
      box({2.3, 1.3, 0}, {13.7, 10.7, 6}),  // the hall itself
  };
  addRectilinearSolid(mesh, {box({2, 1, 0}, {14, 11, 6}), box({1.8, 0.8, 6}, {14.2, 11.2, 6.4})},
                      openings);

  // Pipe rack: five portal frames tied by longitudinal beams at 4.7-5.0 m.
  std::vector<Aabb> rack = {box({-6.15, -9.65, 4.7}, {10.15, -9.35, 5.0}),
                            box({-6.15, -6.65, 4.7}, {10.15, -6.35, 5.0})};
  for (const double x : {-6.0, -2.0, 2.0, 6.0, 10.0}) {
    rack.push_back(box({x - 0.15, -9.65, 0}, {x + 0.15, -9.35, 4.7}));
    rack.push_back(box({x - 0.15, -6.65, 0}, {x + 0.15, -6.35, 4.7}));
    rack.push_back(box({x - 0.15, -9.65, 4.7}, {x + 0.15, -6.35, 5.0}));
  }
  addRectilinearSolid(mesh, rack, {});
  // Pipes resting on the beams, overhanging the end frames by 3 m.
  for (const double y : {-8.9, -8.0, -7.1}) {
    addLoft(mesh, {circle(Vec3(-9, y, 5.25), Vec3::UnitX(), 0.25, 24),
                   circle(Vec3(13, y, 5.25), Vec3::UnitX(), 0.25, 24)});
  }
  const Vec3 start(-23, -14, 2);
  return {std::move(mesh).finish(), box({-25, -16, 0}, {25, 16, 12}),
          Pose4{start, std::atan2(-start.y(), -start.x())}};
}

// Parts meet either along an edge or along whole matching faces (which the
// builder removes), so that no surface is hidden inside the structure.
BuiltinScene makeCathedral() {
  MeshBuilder mesh;
  const WallFrame facing_west{Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ()};   // w = -y
  const WallFrame along_nave{Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ()};    // w = +x
  const WallFrame facing_east{Vec3::Zero(), -Vec3::UnitX(), Vec3::UnitZ()};  // w = +y
  constexpr double kWallTop = 10.0;
  constexpr double kSill = 3.0;
  constexpr double kSpring = 6.5;
  constexpr double kNaveStart = -15.0;  // the towers' back, where the side walls begin

  // Towers flanking the nave's west end, set back at 13 m, spires to 21.5 m.
  for (const double side : {-1.0, 1.0}) {
    const double x_min = side < 0 ? -8.0 : 4.6;
    const double x_max = side < 0 ? -4.6 : 8.0;
    const Vec3 apex(0.5 * (x_min + x_max), -16.7, 21.5);
    addLoft(mesh, {square(x_min, -18.4, x_max, kNaveStart, 0),
                   square(x_min, -18.4, x_max, kNaveStart, 13),
                   square(x_min + 0.3, -18.1, x_max - 0.3, -15.3, 13),
                   square(x_min + 0.3, -18.1, x_max - 0.3, -15.3, 17),
                   {apex}});
  }
  // West front, standing 0.6 m proud of the towers, with an arched door.
  Outline front;
  addArchBay(front, ArchBay{-4.6, 4.6, 0, 3.0, 1.6, kWallTop, 24});
  addExtrusion(mesh, front, facing_west, 18.4, 19.0);

  // Nave side walls from the towers (y = -15) to the east end (y = 19): eight
  // window bays, buttressed piers between them, a plain end pier.
  constexpr double kEastEnd = 19.0;
  constexpr double kPier = 0.7;
  constexpr double kEndPier = 0.6;
  constexpr int kBays = 8;
  const double bay_length = (kEastEnd - kEndPier - kNaveStart - (kBays - 1) * kPier) / kBays;
  double east_y = 0;  // where the end piers and the east wall begin
  for (const double side : {-1.0, 1.0}) {
    const double inner = side * 4.0;
    const double outer = side * 4.6;
    const double w0 = std::min(inner, outer);
    const double w1 = std::max(inner, outer);
    const auto across = [side](double a, double b) {
      return std::pair{std::min(side * a, side * b), std::max(side * a, side * b)};
    };
    double y = kNaveStart;
    for (int bay = 0; bay < kBays; ++bay) {
      Outline window;
      addArchBay(window, ArchBay{y, y + bay_length, kSill, kSpring, 1.2, kWallTop, 16});
      addExtrusion(mesh, window, along_nave, w0, w1);
      y += bay_length;
      if (bay + 1 == kBays) break;
      // Stepped buttress, its steps at the window's sill and springing so the
      // pier's faces match the neighbouring bays' seams.
      const auto [lower_min, lower_max] = across(4.6, 6.0);
      const auto [upper_min, upper_max] = across(4.6, 5.3);
      addRectilinearSolid(mesh,
                          {box({w0, y, 0}, {w1, y + kPier, kWallTop}),
                           box({lower_min, y, 0}, {lower_max, y + kPier, kSill}),
                           box({upper_min, y, kSill}, {upper_max, y + kPier, kSpring})},
                          {});
      y += kPier;
    }
    east_y = y;
    addRectilinearSolid(mesh, {box({w0, y, 0}, {w1, kEastEnd, kWallTop})}, {},
                        {std::vector<double>{}, std::vector<double>{}, {kSill, kSpring}});
  }
  // East wall between the end piers, with a high arched window.
  Outline east;
  addArchBay(east, ArchBay{-4.0, 4.0, kSill, kSpring, 1.5, kWallTop, 16});
  addExtrusion(mesh, east, facing_east, east_y, kEastEnd);
  // Gable roof resting between the walls' tops.
  Outline gable;
  gable.triangle({-4.0, kWallTop}, {4.0, kWallTop}, {0, 13.5});
  addExtrusion(mesh, gable, facing_west, -east_y, 18.4);

  const Vec3 start(-9.5, -21.5, 1.5);
  return {std::move(mesh).finish(), box({-11, -23, 0}, {11, 23, 25}),
          Pose4{start, std::atan2(-start.y(), -start.x())}};
}

struct BuiltinEntry {
  const char* name;
  BuiltinScene (*make)();
};

constexpr BuiltinEntry kBuiltins[] = {
    {"cathedral", makeCathedral},
    {"plant", makePlant},
    {"quick", makeQuick},
};

}  // namespace

std::optional<BuiltinScene> makeBuiltinScene(const std::string& name) {
  for (const BuiltinEntry& entry : kBuiltins) {
    if (name == entry.name) return entry.make();
  }
  return std::nullopt;
}

std::vector<std::string> builtinSceneNames() {
  std::vector<std::string> names;
  for (const BuiltinEntry& entry : kBuiltins) names.emplace_back(entry.name);
  return names;
}

}  // namespace surfscout
