// TsdfVolume::mesh: the zero level set as a triangle mesh by marching
// tetrahedra over the cubes between observed voxel centres.
#include "tsdf_volume.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tsdf_volume_internal.hpp"

namespace surfscout::tsdf {
namespace {

/// The edge of the voxel lattice between two voxels, as the key of the mesh
/// vertex on it.
struct Edge {
  BlockIndex a, b;  // a < b
  friend bool operator==(const Edge&, const Edge&) = default;
};

struct EdgeHash {
  std::size_t operator()(const Edge& e) const {
    const BlockIndexHash h;
    return h(e.a) * 31u + h(e.b);
  }
};

/// The six tetrahedra of the Kuhn triangulation of a cube, by corner number
/// (bit 0 = +x, bit 1 = +y, bit 2 = +z): each follows one monotone path from
/// corner 0 to corner 7. Neighbouring cubes split their shared face along the
/// same diagonal, so the surface has no cracks.
constexpr int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                   {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

/// A cube corner: an observed voxel, its centre in W.
struct Corner {
  BlockIndex g;
  Vec3 p_W;
  float distance;
  float weight;
};

/// Appends the triangles of cube after cube to one mesh, each vertex once (the
/// cubes and tetrahedra meeting on a lattice edge share its vertex), with each
/// vertex's confidence beside it.
class MeshBuilder {
 public:
  /// Borrows `mesh` and `confidences`, which must outlive this.
  MeshBuilder(double max_weight, TriangleMesh& mesh, std::vector<double>& confidences)
      : max_weight_(max_weight), mesh_(mesh), confidences_(confidences) {}

  /// The level set inside the cube of these corners (by corner number), none
  /// of them unobserved, tetrahedron by tetrahedron.
  void addCube(const std::array<Corner, 8>& corners) {
    for (const auto& tet : kTetrahedra) addTetrahedron(corners, tet);
  }

 private:
  void addTetrahedron(const std::array<Corner, 8>& corners, const int (&tet)[4]) {
    std::array<const Corner*, 4> neg{}, pos{};
    int n_neg = 0, n_pos = 0;
    for (int c : tet) {
      if (corners[c].distance < 0) {
        neg[n_neg++] = &corners[c];
      } else {
        pos[n_pos++] = &corners[c];
      }
    }
    if (n_neg == 0 || n_pos == 0) return;
    Vec3 towards_free = Vec3::Zero();
    for (int i = 0; i < n_pos; ++i) towards_free += pos[i]->p_W / n_pos;
    for (int i = 0; i < n_neg; ++i) towards_free -= neg[i]->p_W / n_neg;
    if (n_neg == 2) {
      // The level set cuts a quad; its corners in cyclic order.
      const int q0 = vertexOn(*neg[0], *pos[0]);
      const int q1 = vertexOn(*neg[0], *pos[1]);
      const int q2 = vertexOn(*neg[1], *pos[1]);
      const int q3 = vertexOn(*neg[1], *pos[0]);
      addTriangle(q0, q1, q2, towards_free);
      addTriangle(q0, q2, q3, towards_free);
    } else {
      // One corner alone on its side: a triangle around it.
      const Corner& odd = n_neg == 1 ? *neg[0] : *pos[0];
      const auto& others = n_neg == 1 ? pos : neg;
      addTriangle(vertexOn(odd, *others[0]), vertexOn(odd, *others[1]), vertexOn(odd, *others[2]),
                  towards_free);
    }
  }

  /// The index of the vertex where the level set crosses edge (a, b), added
  /// on first use.
  int vertexOn(const Corner& a, const Corner& b) {
    const Edge edge = a.g < b.g ? Edge{a.g, b.g} : Edge{b.g, a.g};
    const auto [it, inserted] =
        vertex_of_.try_emplace(edge, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      const double t = double{a.distance} / (double{a.distance} - double{b.distance});
      mesh_.vertices.push_back((a.p_W + t * (b.p_W - a.p_W)).cast<float>());
      const double weight = a.weight + t * (b.weight - a.weight);
      confidences_.push_back(std::clamp(weight / max_weight_, 0.0, 1.0));
    }
    return it->second;
  }

  // Counter-clockwise seen from the free side: the right-hand normal points
  // from the negative (inside) corners towards the positive ones.
  void addTriangle(int i0, int i1, int i2, const Vec3& towards_free) {
    const Vec3 p0 = mesh_.vertices[i0].cast<double>();
    const Vec3 n =
        (mesh_.vertices[i1].cast<double>() - p0).cross(mesh_.vertices[i2].cast<double>() - p0);
    if (n.dot(towards_free) < 0) std::swap(i1, i2);
    mesh_.triangles.emplace_back(i0, i1, i2);
  }

  double max_weight_;
  TriangleMesh& mesh_;
  std::vector<double>& confidences_;
  std::unordered_map<Edge, int, EdgeHash> vertex_of_;
};

}  // namespace

TriangleMesh TsdfVolume::mesh(const Aabb& region_W, std::vector<double>& confidences) const {
  TriangleMesh mesh;
  confidences.clear();
  const double s = config_.voxel_size_m;
  const auto tau = static_cast<float>(config_.truncation_m);
  MeshBuilder builder(config_.max_weight, mesh, confidences);
  for (const BlockIndex& b : blocksNear(region_W)) {
    for (int z = 0; z < kBlockSide; ++z) {
      for (int y = 0; y < kBlockSide; ++y) {
        for (int x = 0; x < kBlockSide; ++x) {
          const BlockIndex g{kBlockSide * b.x + x, kBlockSide * b.y + y, kBlockSide * b.z + z};
          const Vec3 cube_center_W = (Vec3(g.x, g.y, g.z) + Vec3::Constant(1.0)) * s;
          if (!region_W.contains(cube_center_W)) continue;
          std::array<Corner, 8> corners;
          bool complete = true;
          int negatives = 0;
          for (int c = 0; c < 8 && complete; ++c) {
            const BlockIndex gc{g.x + (c & 1), g.y + ((c >> 1) & 1), g.z + ((c >> 2) & 1)};
            const Voxel* v = voxel(gc);
            complete = v && observed(*v, tau);
            if (!complete) break;
            corners[c] = Corner{gc, (Vec3(gc.x, gc.y, gc.z) + Vec3::Constant(0.5)) * s, v->distance,
                                v->weight};
            negatives += v->distance < 0;
          }
          if (!complete || negatives == 0 || negatives == 8) continue;
          builder.addCube(corners);
        }
      }
    }
  }
  return mesh;
}

}  // namespace surfscout::tsdf
