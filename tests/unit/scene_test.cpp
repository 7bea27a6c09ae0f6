#include "surfscout/sim/scene.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <sstream>

#include "scene_fixtures.hpp"
#include "surfscout/eval/ground_truth.hpp"

namespace surfscout {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string stlText() {
  std::ostringstream out;
  out << "solid cube\n";
  for (const auto& t : kCubeTriangles) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (const int i : t) {
      out << "vertex " << kCubeVertices[i][0] << " " << kCubeVertices[i][1] << " "
          << kCubeVertices[i][2] << "\n";
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid cube\n";
  return out.str();
}

std::string plyText() {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : kCubeVertices) out << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& t : kCubeTriangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return out.str();
}

// Box and start around a mesh file near the origin.
std::map<std::string, ParamValue> fileScene(const std::string& file) {
  return {{"mesh", file},
          {"box_min_m", std::vector<double>{-5, -5, 0}},
          {"box_max_m", std::vector<double>{5, 5, 5}},
          {"start", std::vector<double>{-4, -4, 1, 0}}};
}

TEST(SceneSpecs, DeclareEveryKeyWithADefaultAndADoc) {
  std::vector<std::string> names;
  const ParamSpecs specs = sceneParamSpecs();
  for (const ParamSpec& spec : specs.specs()) {
    names.push_back(spec.name);
    EXPECT_TRUE(spec.default_value.has_value()) << spec.name;
    EXPECT_FALSE(spec.doc.empty()) << spec.name;
  }
  EXPECT_THAT(names, ElementsAre("mesh", "scale", "position_m", "yaw_rad", "box_min_m", "box_max_m",
                                 "start", "up_axis"));
  EXPECT_THAT(builtinSceneNames(), ElementsAre("cathedral", "plant", "quick"));
}

class BuiltinSceneTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinSceneTest, IsDeterministicClean) {
  const Scene scene = buildScene(builtin(GetParam()));
  const Scene again = buildScene(builtin(GetParam()));
  EXPECT_EQ(scene.name, GetParam());
  ASSERT_EQ(scene.mesh_W.triangles.size(), again.mesh_W.triangles.size());
  ASSERT_EQ(scene.mesh_W.vertices.size(), again.mesh_W.vertices.size());
  EXPECT_TRUE(std::equal(scene.mesh_W.vertices.begin(), scene.mesh_W.vertices.end(),
                         again.mesh_W.vertices.begin()));
  EXPECT_TRUE(std::equal(scene.mesh_W.triangles.begin(), scene.mesh_W.triangles.end(),
                         again.mesh_W.triangles.begin()));
  EXPECT_LT(scene.mesh_W.triangles.size(), 50000u);
  EXPECT_EQ(scene.cleanup.degenerate_removed, 0u);
  EXPECT_EQ(scene.cleanup.duplicate_removed, 0u);
  EXPECT_EQ(scene.cleanup.input_triangles, scene.mesh_W.triangles.size());

  // Standing on the ground, inside the box horizontally.
  const Aabb bounds = scene.mesh_W.bounds();
  EXPECT_EQ(bounds.min.z(), 0.0);
  EXPECT_TRUE((bounds.min.head<2>().array() > scene.box_W.min.head<2>().array()).all());
  EXPECT_TRUE((bounds.max.head<2>().array() < scene.box_W.max.head<2>().array()).all());
  EXPECT_TRUE(scene.box_W.contains(scene.start.p_W));
}

// Every part is a closed, consistently oriented surface open only on the
// ground: each directed edge off the ground has its reverse. With that, the
// signed volume of each connected part (about a point on the ground, so the
// missing ground faces add nothing) is positive exactly when it faces outward.
TEST_P(BuiltinSceneTest, PartsAreClosedAndFaceOutward) {
  const TriangleMesh mesh = buildScene(builtin(GetParam())).mesh_W;
  const auto onGround = [&](int v) { return mesh.vertices[v].z() == 0.0f; };
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  std::size_t unmatched = 0;
  for (const auto& [edge, count] : directed) {
    if (onGround(edge.first) && onGround(edge.second)) continue;
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != count) ++unmatched;
  }
  EXPECT_EQ(unmatched, 0u);

  std::vector<int> part(mesh.vertices.size());
  std::iota(part.begin(), part.end(), 0);
  const auto find = [&](int v) {
    while (part[v] != v) v = part[v] = part[part[v]];
    return v;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    part[find(t[1])] = find(t[0]);
    part[find(t[2])] = find(t[0]);
  }
  std::map<int, double> volume;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cast<double>();
    const Vec3 b = mesh.vertices[t[1]].cast<double>();
    const Vec3 c = mesh.vertices[t[2]].cast<double>();
    volume[find(t[0])] += a.dot(b.cross(c)) / 6.0;
  }
  ASSERT_FALSE(volume.empty());
  for (const auto& [root, part_volume] : volume) {
    EXPECT_GT(part_volume, 0.0) << "part of vertex " << root << " at "
                                << mesh.vertices[root].transpose();
  }
}

// Parts touch only along edges or along whole faces, which the builder
// removes: a point just in front of any face is outside every solid, so the
// whole surface can be observed. Inside-ness by ray parity (rays go up, so the
// missing ground faces never matter).
TEST_P(BuiltinSceneTest, NoFaceIsHiddenInsideTheStructure) {
  const TriangleMesh mesh = buildScene(builtin(GetParam())).mesh_W;
  const Vec3 up = Vec3(0.0123, 0.0371, 1.0).normalized();
  const auto inside = [&](const Vec3& origin) {
    int crossings = 0;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Vec3 a = mesh.vertices[t[0]].cast<double>();
      const Vec3 e1 = mesh.vertices[t[1]].cast<double>() - a;
      const Vec3 e2 = mesh.vertices[t[2]].cast<double>() - a;
      const Vec3 p = up.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-12) continue;
      const Vec3 s = origin - a;
      const double u = s.dot(p) / det;
      const Vec3 q = s.cross(e1);
      const double v = up.dot(q) / det;
      if (u >= 0 && v >= 0 && u + v <= 1 && e2.dot(q) / det > 0) ++crossings;
    }
    return crossings % 2 == 1;
  };
  std::size_t hidden = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cast<double>();
    const Vec3 b = mesh.vertices[t[1]].cast<double>();
    const Vec3 c = mesh.vertices[t[2]].cast<double>();
    const Vec3 in_front = (a + b + c) / 3.0 + 1e-3 * (b - a).cross(c - a).normalized();
    if (inside(in_front)) ++hidden;
  }
  EXPECT_EQ(hidden, 0u);
}

TEST_P(BuiltinSceneTest, StartHasRoomAndFreeSpaceIsReachable) {
  const Scene scene = buildScene(builtin(GetParam()));
  const FreeSpaceGroundTruth truth =
      computeFreeSpace(scene.mesh_W, scene.box_W, scene.start.p_W, 0.3);
  EXPECT_GT(truth.free_volume_m3, 0.5 * scene.box_W.volume());
  EXPECT_GT(truth.structure_volume_m3, 0.0);
  EXPECT_LT(truth.free_volume_m3 + truth.structure_volume_m3 + truth.enclosed_volume_m3,
            1.1 * scene.box_W.volume());
  // No voxel within 2 m of the start touches the structure.
  for (double dx = -2; dx <= 2; dx += 0.25) {
    for (double dy = -2; dy <= 2; dy += 0.25) {
      for (double dz = -1.5; dz <= 2; dz += 0.25) {
        const Vec3 p = scene.start.p_W + Vec3(dx, dy, dz);
        if (Vec3(dx, dy, dz).norm() > 1.7 || !scene.box_W.contains(p)) continue;
        EXPECT_TRUE(truth.isFree(p)) << p.transpose();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Builtins, BuiltinSceneTest,
                         ::testing::Values("cathedral", "plant", "quick"));

TEST(BuiltinScenes, MatchThePaperBoxesAndKeepMargins) {
  const Scene cathedral = buildScene(builtin("cathedral"));
  EXPECT_TRUE(cathedral.box_W.size().isApprox(Vec3(22, 46, 25)));
  const Aabb bounds = cathedral.mesh_W.bounds();
  EXPECT_TRUE((bounds.min.head<2>().array() >= cathedral.box_W.min.head<2>().array() + 2.5).all());
  EXPECT_TRUE((bounds.max.head<2>().array() <= cathedral.box_W.max.head<2>().array() - 2.5).all());
  EXPECT_LT(bounds.max.z(), cathedral.box_W.max.z());

  const Scene plant = buildScene(builtin("plant"));
  EXPECT_TRUE(plant.box_W.size().isApprox(Vec3(50, 32, 12)));
  const Scene quick = buildScene(builtin("quick"));
  EXPECT_TRUE(quick.box_W.min.isApprox(Vec3(-6, -6, 0)));
  EXPECT_TRUE(quick.box_W.max.isApprox(Vec3(6, 6, 5)));
  EXPECT_TRUE(quick.start.p_W.isApprox(Vec3(-4.5, -4.5, 1.5)));
}

TEST(BuiltinScenes, ScaleYawAndPositionApplyToTheMeshOnly) {
  const Aabb original = buildScene(builtin("quick")).mesh_W.bounds();
  const Scene moved = buildScene(sceneParams({{"mesh", std::string("builtin:quick")},
                                              {"scale", 2.0},
                                              {"yaw_rad", 0.5 * std::numbers::pi},
                                              {"position_m", std::vector<double>{1, 2, 0}},
                                              {"box_min_m", std::vector<double>{-20, -20, 0}},
                                              {"box_max_m", std::vector<double>{20, 20, 10}},
                                              {"start", std::vector<double>{-15, -15, 1.5, 0.3}}}));
  const Aabb bounds = moved.mesh_W.bounds();
  // Yaw by +90 degrees maps (x, y) to (-y, x).
  EXPECT_NEAR(bounds.min.x(), 1 - 2 * original.max.y(), 1e-5);
  EXPECT_NEAR(bounds.max.x(), 1 - 2 * original.min.y(), 1e-5);
  EXPECT_NEAR(bounds.min.y(), 2 + 2 * original.min.x(), 1e-5);
  EXPECT_NEAR(bounds.max.y(), 2 + 2 * original.max.x(), 1e-5);
  EXPECT_NEAR(bounds.max.z(), 2 * original.max.z(), 1e-5);
  EXPECT_TRUE(moved.box_W.max.isApprox(Vec3(20, 20, 10)));
  EXPECT_DOUBLE_EQ(moved.start.yaw_rad, 0.3);
}

class MeshFileTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshFileTest, LoadsScalesAndPositions) {
  const TempDir dir;
  const std::string& format = GetParam();
  const std::string text = format == "obj"   ? objText(kCubeVertices, kCubeTriangles)
                           : format == "stl" ? stlText()
                                             : plyText();
  auto params = fileScene(dir.write("cube." + format, text));
  params["scale"] = 2.0;
  params["position_m"] = std::vector<double>{1, 0, 0.5};
  const Scene scene = buildScene(sceneParams(params));
  EXPECT_EQ(scene.name, "cube");
  EXPECT_EQ(scene.mesh_W.triangles.size(), 12u);
  EXPECT_EQ(scene.mesh_W.vertices.size(), 8u);
  EXPECT_NEAR(scene.mesh_W.area(), 24.0, 1e-9);
  const Aabb bounds = scene.mesh_W.bounds();
  EXPECT_TRUE(bounds.min.isApprox(Vec3(1, 0, 0.5)));
  EXPECT_TRUE(bounds.max.isApprox(Vec3(3, 2, 2.5)));
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshFileTest, ::testing::Values("obj", "stl", "ply"));

TEST(MeshFile, CleanupRemovesDuplicatesInEitherWindingAndDegenerates) {
  const TempDir dir;
  auto vertices = kCubeVertices;
  vertices.push_back({0.5, 0, 0});  // on the edge 0-1
  auto triangles = kCubeTriangles;
  triangles.push_back({3, 2, 0});  // triangle 0 reversed: a coincident back face
  triangles.push_back({3, 1, 0});  // triangle 1 again, rotated
  triangles.push_back({0, 8, 1});  // zero area
  const Scene scene =
      buildScene(sceneParams(fileScene(dir.write("dirty.obj", objText(vertices, triangles)))));
  EXPECT_EQ(scene.cleanup.input_triangles, 15u);
  EXPECT_EQ(scene.cleanup.duplicate_removed, 2u);
  EXPECT_EQ(scene.cleanup.degenerate_removed, 1u);
  EXPECT_EQ(scene.mesh_W.triangles.size(), 12u);
  EXPECT_EQ(scene.mesh_W.vertices.size(), 8u);  // the unused edge point is gone
}

TEST(MeshFile, YUpDataIsTurnedZUp) {
  const TempDir dir;
  auto vertices = kCubeVertices;
  for (auto& v : vertices) v[1] *= 3;  // tall along the file's y
  auto params = fileScene(dir.write("tall.obj", objText(vertices, kCubeTriangles)));
  params["up_axis"] = std::string("y");
  const Aabb bounds = buildScene(sceneParams(params)).mesh_W.bounds();
  EXPECT_TRUE(bounds.min.isApprox(Vec3(0, -1, 0)));
  EXPECT_TRUE(bounds.max.isApprox(Vec3(1, 0, 3)));
}

TEST(SceneErrors, NameTheFileAndTheRule) {
  const TempDir dir;
  const std::string cube = dir.write("cube.obj", objText(kCubeVertices, kCubeTriangles));
  const auto with = [&](std::map<std::string, ParamValue> params,
                        const std::map<std::string, ParamValue>& changes) {
    for (const auto& [key, value] : changes) params[key] = value;
    return sceneParams(params);
  };

  const std::string missing =
      (std::filesystem::temp_directory_path() / "no_such_mesh.dae").string();
  EXPECT_THAT(sceneError(sceneParams(fileScene(missing))),
              AllOf(HasSubstr("scene.mesh = '" + missing + "'"), HasSubstr("does not exist")));
  EXPECT_THAT(sceneError(sceneParams(fileScene(dir.write("empty.obj", "")))),
              AllOf(HasSubstr("empty.obj"), HasSubstr("cannot read the mesh")));
  EXPECT_THAT(sceneError(sceneParams(fileScene(dir.write("mesh.xyz", "hello\n")))),
              AllOf(HasSubstr("mesh.xyz"), HasSubstr("cannot read the mesh")));
  EXPECT_THAT(sceneError(sceneParams(
                  fileScene(dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")))),
              AllOf(HasSubstr("nan.obj"), HasSubstr("vertex 2 of mesh 0 is not finite")));
  EXPECT_THAT(sceneError(sceneParams(fileScene(
                  dir.write("inf.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                            "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                            "vertex_indices\nend_header\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n")))),
              AllOf(HasSubstr("inf.ply"), HasSubstr("not finite")));
  // Assimp's PLY loader passes a face's indices through unchecked.
  EXPECT_THAT(sceneError(sceneParams(fileScene(
                  dir.write("index.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                            "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                            "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")))),
              AllOf(HasSubstr("index.ply"),
                    HasSubstr("face 0 of mesh 0 uses vertex 7, but the mesh has 3 vertices")));
  EXPECT_THAT(
      sceneError(sceneParams(fileScene(dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n")))),
      AllOf(HasSubstr("lines.obj"), HasSubstr("no triangles")));
  // Assimp reports a PLY without faces as "no output meshes".
  EXPECT_THAT(sceneError(sceneParams(fileScene(
                  dir.write("nofaces.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                            "float y\nproperty float z\nelement face 0\nproperty list uchar int "
                            "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n")))),
              AllOf(HasSubstr("nofaces.ply"), HasSubstr("the mesh has no triangles")));
  EXPECT_THAT(sceneError(sceneParams(
                  fileScene(dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")))),
              AllOf(HasSubstr("flat.obj"), HasSubstr("zero total area")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"box_min_m", std::vector<double>{10, 10, 0}},
                                                {"box_max_m", std::vector<double>{20, 20, 5}},
                                                {"start", std::vector<double>{15, 15, 1, 0}}})),
              AllOf(HasSubstr("cube.obj"), HasSubstr("no triangle of the mesh")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{-6, 0, 1, 0}}})),
              AllOf(HasSubstr("scene.start = [-6, 0, 1, 0]"), HasSubstr("outside the box")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{0.5, 0.5, 0.3, 0}}})),
              AllOf(HasSubstr("cube.obj"), HasSubstr("inside the structure")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{1.2, 0.5, 0.5, 0}}})),
              HasSubstr("closer than 0.5 m to it (clearance 0.2"));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"box_max_m", std::vector<double>{5, -5, 5}}})),
              AllOf(HasSubstr("scene.box_max_m"), HasSubstr("must exceed box_min_m")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"box_min_m", std::vector<double>{}},
                                                {"box_max_m", std::vector<double>{}}})),
              AllOf(HasSubstr("scene.box_min_m"), HasSubstr("required for a mesh file")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{}}})),
              AllOf(HasSubstr("scene.start"), HasSubstr("required for a mesh file")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"box_max_m", std::vector<double>{}}})),
              HasSubstr("must be given together"));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"box_min_m", std::vector<double>{1, 2}}})),
              AllOf(HasSubstr("scene.box_min_m = [1, 2]"), HasSubstr("needs 3 values")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{1, 2, 3}}})),
              AllOf(HasSubstr("scene.start = [1, 2, 3]"), HasSubstr("needs 4 values")));
  EXPECT_THAT(sceneError(builtin("nowhere")),
              AllOf(HasSubstr("builtin:nowhere"),
                    HasSubstr("unknown builtin scene (known: builtin:cathedral, builtin:plant, "
                              "builtin:quick)")));
  EXPECT_THAT(sceneError(sceneParams({{"mesh", std::string("")}})),
              AllOf(HasSubstr("scene.mesh = ''"), HasSubstr("empty: name a mesh file")));
  EXPECT_THAT(sceneError(with(fileScene(cube), {{"start", std::vector<double>{-4, 0, 1, 1e300}}})),
              AllOf(HasSubstr("scene.start = [-4, 0, 1, 1e+300]"),
                    HasSubstr("yaw (4th value) must be in [-2 pi, 2 pi] rad")));
  // A 400-byte PLY claiming 2e8 vertices is refused before assimp reserves for them.
  EXPECT_THAT(sceneError(sceneParams(fileScene(dir.write(
                  "claims.ply",
                  "ply\nformat ascii 1.0\nelement vertex 200000000\nproperty float x\nproperty "
                  "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                  "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")))),
              AllOf(HasSubstr("claims.ply"), HasSubstr("declares 200000000 vertex rows")));
  EXPECT_THAT(sceneError(sceneParams(
                  {{"mesh", std::string("builtin:quick")}, {"up_axis", std::string("y")}})),
              AllOf(HasSubstr("scene.up_axis"), HasSubstr("builtin scenes are z-up")));
}

std::filesystem::path powerplantFile() {
  return std::filesystem::path(SURFSCOUT_SHARED_DIR) / "scenes/powerplant/powerplant.dae";
}

// The paper's Scenario 2 setting: the Gazebo powerplant at half scale.
ParamSet powerplantParams() {
  return sceneParams({{"mesh", powerplantFile().string()},
                      {"scale", 0.5},
                      {"box_min_m", std::vector<double>{-26.3, -14.6, 0}},
                      {"box_max_m", std::vector<double>{23.7, 17.4, 12}},
                      {"start", std::vector<double>{-25.5, -13.8, 2.0, 0}}});
}

TEST(Powerplant, HonoursTheColladaUnitAndZUp) {
  if (!std::filesystem::exists(powerplantFile())) {
    GTEST_SKIP() << "shared scene meshes not found at " << powerplantFile();
  }
  const Scene scene = buildScene(powerplantParams());
  EXPECT_EQ(scene.name, "powerplant");
  const Aabb bounds = scene.mesh_W.bounds();
  EXPECT_NEAR(bounds.min.x(), -26.3, 0.05);
  EXPECT_NEAR(bounds.max.x(), 23.3, 0.05);
  EXPECT_NEAR(bounds.min.y(), -14.6, 0.05);
  EXPECT_NEAR(bounds.max.y(), 17.8, 0.05);
  EXPECT_NEAR(bounds.min.z(), 0.0, 0.05);
  EXPECT_NEAR(bounds.max.z(), 24.0, 0.05);
  EXPECT_GT(scene.cleanup.duplicate_removed, 0u);
  EXPECT_EQ(scene.mesh_W.triangles.size(), scene.cleanup.input_triangles -
                                               scene.cleanup.duplicate_removed -
                                               scene.cleanup.degenerate_removed);
}

TEST(Powerplant, GroundTruthAtMapResolution) {
  if (!std::filesystem::exists(powerplantFile())) {
    GTEST_SKIP() << "shared scene meshes not found at " << powerplantFile();
  }
  const Scene scene = buildScene(powerplantParams());
  const auto begin = std::chrono::steady_clock::now();
  const FreeSpaceGroundTruth truth =
      computeFreeSpace(scene.mesh_W, scene.box_W, scene.start.p_W, 0.3);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::cout << "powerplant ground truth: " << truth.free.size() << " voxels, "
            << truth.free_volume_m3 << " m^3 free, " << truth.structure_volume_m3
            << " m^3 structure, " << truth.enclosed_volume_m3 << " m^3 enclosed, " << seconds
            << " s\n";
  EXPECT_GT(truth.free_volume_m3, 0.5 * scene.box_W.volume());
  EXPECT_GT(truth.structure_volume_m3, 0.0);
}

}  // namespace
}  // namespace surfscout
