#include "surfscout/eval/ground_truth.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "surfscout/testing/meshes.hpp"

namespace surfscout {
namespace {

using conformance::addCube;

using ::testing::HasSubstr;

const Aabb kBox{Vec3::Zero(), Vec3::Constant(3.0)};
constexpr double kRes = 0.25;  // 12 x 12 x 12 voxels
constexpr double kVoxel_m3 = kRes * kRes * kRes;

std::size_t voxels(double volume_m3) {
  return static_cast<std::size_t>(std::lround(volume_m3 / kVoxel_m3));
}

TEST(TriangleBoxOverlap, SeparatingAxesOfEveryKind) {
  const Aabb unit{Vec3::Zero(), Vec3::Ones()};
  // Through the box.
  EXPECT_TRUE(triangleIntersectsBox({-5, -5, 0.5}, {5, -5, 0.5}, {0, 5, 0.5}, unit));
  // Separated by a box face axis.
  EXPECT_FALSE(triangleIntersectsBox({2, 0, 0}, {3, 0, 0}, {2, 1, 1}, unit));
  // Beyond the corner (1, 1, 1): plane x + y + z = 3.1, bounding boxes overlapping.
  EXPECT_FALSE(triangleIntersectsBox({-1, -1, 5.1}, {4, -1, 0.1}, {-1, 4, 0.1}, unit));
  // Separated only by an edge cross-product axis: plane z = 0.5 cuts the box
  // and the bounding boxes overlap, but the triangle is x + y >= 2.1.
  EXPECT_FALSE(triangleIntersectsBox({2.1, 0, 0.5}, {0, 2.1, 0.5}, {2.1, 2.1, 0.5}, unit));
  // Touching at a corner, an edge or a face counts (closed box).
  EXPECT_TRUE(triangleIntersectsBox({2, 0, 0.5}, {0, 2, 0.5}, {2, 2, 0.5}, unit));
  EXPECT_TRUE(triangleIntersectsBox({1, -1, 2}, {1, 2, -1}, {3, 0, 0}, unit));
  EXPECT_TRUE(triangleIntersectsBox({1, 0, 0}, {1, 1, 0}, {1, 0, 1}, unit));
  // Wholly inside.
  EXPECT_TRUE(triangleIntersectsBox({0.2, 0.2, 0.2}, {0.4, 0.2, 0.2}, {0.2, 0.4, 0.3}, unit));
}

TEST(FreeSpace, CubeWithFacesAtVoxelCentresHasExactCounts) {
  TriangleMesh mesh;
  // Faces at the centres of voxel layers 4 and 7: the surface touches the
  // 4^3 block of voxels 4..7 except its 2^3 core.
  addCube(mesh, Vec3::Constant(1.125), Vec3::Constant(1.875));
  const FreeSpaceGroundTruth truth = computeFreeSpace(mesh, kBox, Vec3(0.1, 0.1, 0.1), kRes);
  EXPECT_EQ(truth.dims, Eigen::Vector3i(12, 12, 12));
  EXPECT_EQ(truth.free.size(), 1728u);
  EXPECT_EQ(truth.free_count, 1728u - 64u);
  EXPECT_EQ(voxels(truth.free_volume_m3), 1664u);
  EXPECT_EQ(voxels(truth.structure_volume_m3), 56u);
  EXPECT_EQ(voxels(truth.enclosed_volume_m3), 8u);
  EXPECT_DOUBLE_EQ(truth.free_volume_m3, 26.0);
  EXPECT_TRUE(truth.isFree(Vec3(0.5, 2.5, 1.5)));
  EXPECT_FALSE(truth.isFree(Vec3(1.5, 1.5, 1.5)));    // enclosed core
  EXPECT_FALSE(truth.isFree(Vec3(1.125, 1.5, 1.5)));  // structure
  EXPECT_FALSE(truth.isFree(Vec3(-0.1, 1.0, 1.0)));   // outside the grid
  EXPECT_FALSE(truth.isFree(Vec3(1.0, 1.0, 3.01)));
}

TEST(FreeSpace, FaceOnAVoxelBoundaryMarksBothSides) {
  TriangleMesh mesh;
  mesh.vertices = {{1, -1, -1}, {1, 10, -1}, {1, -1, 10}};
  mesh.triangles = {{0, 1, 2}};
  const FreeSpaceGroundTruth truth = computeFreeSpace(mesh, kBox, Vec3(0.1, 1.5, 1.5), kRes);
  // x = 1 separates layers 3 and 4; the plane cuts the box in two, the far
  // side (layers 5..11) is unreachable from the start.
  EXPECT_EQ(voxels(truth.structure_volume_m3), 2u * 144u);
  EXPECT_EQ(truth.free_count, 3u * 144u);
  EXPECT_EQ(voxels(truth.enclosed_volume_m3), 7u * 144u);
}

TEST(FreeSpace, HollowBoxInteriorIsEnclosedAndExcluded) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Constant(0.625), Vec3::Constant(2.375));  // shell: voxels 2..9
  const FreeSpaceGroundTruth outside = computeFreeSpace(mesh, kBox, Vec3(0.1, 0.1, 0.1), kRes);
  EXPECT_EQ(voxels(outside.structure_volume_m3), 8u * 8u * 8u - 6u * 6u * 6u);
  EXPECT_EQ(voxels(outside.enclosed_volume_m3), 216u);
  EXPECT_EQ(outside.free_count, 1728u - 512u);
  EXPECT_FALSE(outside.isFree(Vec3(1.5, 1.5, 1.5)));
  EXPECT_TRUE(outside.isFree(Vec3(0.1, 2.9, 2.9)));

  // Started inside, the flood fill stays inside.
  const FreeSpaceGroundTruth inside = computeFreeSpace(mesh, kBox, Vec3(1.5, 1.5, 1.5), kRes);
  EXPECT_EQ(inside.free_count, 216u);
  EXPECT_EQ(voxels(inside.enclosed_volume_m3), 1728u - 512u);
  EXPECT_TRUE(inside.isFree(Vec3(1.5, 1.5, 1.5)));
  EXPECT_FALSE(inside.isFree(Vec3(0.1, 0.1, 0.1)));
  // Only the fill from outside reaches the box's sides and top.
  EXPECT_TRUE(reachesBoxSidesOrTop(outside));
  EXPECT_FALSE(reachesBoxSidesOrTop(inside));
}

// A slab covering the whole top seals the space below it off from the top,
// but that space still reaches the sides; a room with walls all round and a
// roof reaches neither, and the floor does not count.
TEST(FreeSpace, ReachingTheBoxMeansTheSidesOrTheTopNotTheFloor) {
  TriangleMesh roof;
  addCube(roof, Vec3(0, 0, 2.6), Vec3(3, 3, 3));
  EXPECT_TRUE(reachesBoxSidesOrTop(computeFreeSpace(roof, kBox, Vec3(1.5, 1.5, 1), kRes)));
  TriangleMesh room;
  addCube(room, Vec3(0, 0, 2.6), Vec3(3, 3, 3));
  addCube(room, Vec3(0, 0, 0), Vec3(0.4, 3, 2.6));
  addCube(room, Vec3(2.6, 0, 0), Vec3(3, 3, 2.6));
  addCube(room, Vec3(0, 0, 0), Vec3(3, 0.4, 2.6));
  addCube(room, Vec3(0, 2.6, 0), Vec3(3, 3, 2.6));
  EXPECT_FALSE(reachesBoxSidesOrTop(computeFreeSpace(room, kBox, Vec3(1.5, 1.5, 1), kRes)));
}

TEST(FreeSpace, ColumnSearchFindsExactlyTheVoxelsOfABruteForceSearch) {
  const std::vector<std::array<Vec3, 3>> triangles = {
      {Vec3(0.31, 0.17, 0.23), Vec3(2.71, 0.93, 1.37), Vec3(1.13, 2.83, 2.61)},
      {Vec3(0.5, 0.5, 2.9), Vec3(2.5, 0.6, 0.1), Vec3(0.7, 2.4, 0.3)},
      {Vec3(-1.0, 1.5, 1.52), Vec3(4.0, 1.51, 1.5), Vec3(1.5, 1.49, 4.0)},
      {Vec3(1.0, 1.0, 1.0), Vec3(1.1, 1.05, 1.02), Vec3(1.02, 1.1, 1.08)},  // inside one voxel
  };
  for (const auto& [a, b, c] : triangles) {
    TriangleMesh mesh;
    for (const Vec3& p : {a, b, c}) mesh.vertices.push_back(p.cast<float>());
    mesh.triangles = {{0, 1, 2}};
    std::size_t expected = 0;
    for (int k = 0; k < 12; ++k) {
      for (int j = 0; j < 12; ++j) {
        for (int i = 0; i < 12; ++i) {
          const Vec3 lo = Vec3(i, j, k) * kRes;
          expected += triangleIntersectsBox(
              mesh.vertices[0].cast<double>(), mesh.vertices[1].cast<double>(),
              mesh.vertices[2].cast<double>(), Aabb{lo, lo + Vec3::Constant(kRes)});
        }
      }
    }
    ASSERT_GT(expected, 0u);
    const FreeSpaceGroundTruth truth = computeFreeSpace(mesh, kBox, Vec3(2.9, 0.05, 0.05), kRes);
    EXPECT_EQ(voxels(truth.structure_volume_m3), expected) << a.transpose();
  }
}

TEST(FreeSpace, GridHoldsTheWholeVoxelsOfTheBox) {
  const FreeSpaceGroundTruth truth = computeFreeSpace(
      TriangleMesh{}, Aabb{Vec3(-1, -1, 0), Vec3(0.0, 0.2, 0.9)}, Vec3(-0.5, 0, 0.5), 0.3);
  // x: 1.0 m is 3 whole voxels and a 0.1 m strip, which is left out.
  EXPECT_EQ(truth.dims, Eigen::Vector3i(3, 4, 3));
  EXPECT_EQ(truth.free_count, 36u);
  EXPECT_EQ(truth.voxelOf(Vec3(-0.99, 0.19, 0.89)), Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(truth.voxelOf(Vec3(-5, 1e9, std::nan(""))), Eigen::Vector3i(-1, 4, -1));
  EXPECT_TRUE(truth.centerOf({1, 2, 0}).isApprox(Vec3(-0.55, -0.25, 0.15)));
  // The start on the box's max face, or in the strip left out, belongs to the
  // last layer.
  EXPECT_NO_THROW(computeFreeSpace(TriangleMesh{}, kBox, Vec3(3, 3, 3), kRes));
  EXPECT_EQ(computeFreeSpace(TriangleMesh{}, Aabb{Vec3(-1, -1, 0), Vec3(0.0, 0.2, 0.9)},
                             Vec3(-0.05, 0, 0.5), 0.3)
                .free_count,
            36u);
}

/// A rectangle in the plane x = x_m.
void addQuadX(TriangleMesh& mesh, double x_m, double y0, double y1, double z0, double z1) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (const auto& [y, z] : {std::pair{y0, z0}, {y1, z0}, {y1, z1}, {y0, z1}})
    mesh.vertices.emplace_back(static_cast<float>(x_m), static_cast<float>(y),
                               static_cast<float>(z));
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base, base + 2, base + 3);
}

TEST(FreeSpace, SpaceBehindAGapNarrowerThanThePassageIsInaccessible) {
  // A wall through voxel layer x = 6 with a 2 x 2 voxel (0.5 m) hole.
  TriangleMesh mesh;
  addQuadX(mesh, 1.625, -1, 1.24, -1, 4);
  addQuadX(mesh, 1.625, 1.76, 4, -1, 4);
  addQuadX(mesh, 1.625, 1.24, 1.76, -1, 1.24);
  addQuadX(mesh, 1.625, 1.24, 1.76, 1.76, 4);
  const Vec3 start(0.5, 0.5, 0.5);
  const FreeSpaceGroundTruth plain = computeFreeSpace(mesh, kBox, start, kRes);
  EXPECT_EQ(plain.free_count, 1728u - 144u + 4u);
  EXPECT_EQ(plain.inaccessible_volume_m3, 0.0);
  // 0.9 m needs 3 x 3 x 3 clear voxels: the hole is too small. Layers 7-11
  // lie behind it; the hole itself is within two steps of the fitting voxels.
  const FreeSpaceGroundTruth robot = computeFreeSpace(mesh, kBox, start, kRes, 0.9);
  EXPECT_EQ(robot.free_count, plain.free_count - 5u * 144u);
  EXPECT_EQ(voxels(robot.inaccessible_volume_m3), 5u * 144u);
  EXPECT_EQ(robot.enclosed_volume_m3, plain.enclosed_volume_m3);
  EXPECT_FALSE(robot.isFree(Vec3(2.5, 0.5, 0.5)));
  EXPECT_TRUE(robot.isFree(Vec3(1.625, 1.4, 1.4)));  // in the hole
  // A 0.6 m passage fits through it.
  EXPECT_EQ(computeFreeSpace(mesh, kBox, start, kRes, 0.6).free_count, plain.free_count);
  EXPECT_THROW(computeFreeSpace(mesh, kBox, start, kRes, -1.0), GroundTruthError);
  EXPECT_THROW(computeFreeSpace(mesh, kBox, start, kRes, 10.0), GroundTruthError);  // fits nowhere
}

TEST(FreeSpace, CountMappedFreeAsksThePredicateAboutFreeVoxelCentres) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Constant(1.125), Vec3::Constant(1.875));
  const FreeSpaceGroundTruth truth = computeFreeSpace(mesh, kBox, Vec3(0.1, 0.1, 0.1), kRes);
  EXPECT_EQ(countMappedFree(truth, [](const Vec3&) { return true; }), truth.free_count);
  EXPECT_EQ(countMappedFree(truth, [](const Vec3&) { return false; }), 0u);
  // Layers 0..3 along x are entirely free.
  EXPECT_EQ(countMappedFree(truth, [](const Vec3& p) { return p.x() < 1.0; }), 4u * 144u);
  // Structure and enclosed voxels are never asked about.
  EXPECT_EQ(
      countMappedFree(
          truth, [](const Vec3& p) { return (p.array() > 1.0).all() && (p.array() < 2.0).all(); }),
      0u);
}

TEST(FreeSpace, RejectsBadInputsWithContext) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Constant(1.125), Vec3::Constant(1.875));
  try {
    computeFreeSpace(mesh, kBox, Vec3(1.2, 1.5, 1.5), kRes);
    FAIL() << "start in a structure voxel accepted";
  } catch (const GroundTruthError& e) {
    EXPECT_THAT(e.what(), HasSubstr("start (1.2, 1.5, 1.5) is inside the structure"));
  }
  EXPECT_THROW(computeFreeSpace(mesh, kBox, Vec3(-0.1, 1, 1), kRes), GroundTruthError);
  EXPECT_THROW(computeFreeSpace(mesh, kBox, Vec3(0.1, 0.1, 0.1), 0.0), GroundTruthError);
  EXPECT_THROW(computeFreeSpace(mesh, Aabb{Vec3::Zero(), Vec3(1, 0, 1)}, Vec3::Zero(), kRes),
               GroundTruthError);
  EXPECT_THROW(computeFreeSpace(mesh, Aabb{Vec3::Zero(), Vec3::Constant(1e4)}, Vec3::Zero(), 0.01),
               GroundTruthError);
}

}  // namespace
}  // namespace surfscout
