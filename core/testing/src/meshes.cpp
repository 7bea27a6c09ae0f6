#include "surfscout/testing/meshes.hpp"

namespace surfscout::conformance {

void addCube(TriangleMesh& mesh, const Vec3& min, const Vec3& max, bool inward) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.emplace_back((k & 1) ? max.x() : min.x(), (k & 2) ? max.y() : min.y(),
                               (k & 4) ? max.z() : min.z());
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    if (inward) {
      mesh.triangles.emplace_back(base + f[0], base + f[2], base + f[1]);
      mesh.triangles.emplace_back(base + f[0], base + f[3], base + f[2]);
    } else {
      mesh.triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
      mesh.triangles.emplace_back(base + f[0], base + f[2], base + f[3]);
    }
  }
}

}  // namespace surfscout::conformance
