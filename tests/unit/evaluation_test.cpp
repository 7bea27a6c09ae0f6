#include "surfscout/eval/evaluation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sim/scene.hpp"
#include "surfscout/testing/meshes.hpp"

namespace surfscout {
namespace {

using conformance::addCube;

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The parallelogram a, b, c, d as triangles abc and cda, whose sampling
// lattices (anchored at a along ab, at c along cd) line up when the sides are
// multiples of the spacing.
void addQuad(TriangleMesh& mesh, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (const Vec3& v : {a, b, c, d}) mesh.vertices.push_back(v.cast<float>());
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base + 2, base + 3, base);
}

std::vector<SurfacePoint> asReconstruction(const SurfaceGroundTruth& truth,
                                           double confidence = 1.0) {
  std::vector<SurfacePoint> points;
  for (const Eigen::Vector3f& p : truth.points_W) {
    points.push_back({p.cast<double>(), Vec3::UnitZ(), confidence});
  }
  return points;
}

SurfacePoint pointAt(const Vec3& p, double confidence) { return {p, Vec3::UnitZ(), confidence}; }

double nearestSampleDistance(const SurfaceGroundTruth& truth, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& q : truth.points_W)
    best = std::min(best, (q.cast<double>() - p).norm());
  return best;
}

const Aabb kLargeBox{Vec3::Constant(-10), Vec3::Constant(10)};

// ------------------------------------------------------------------ sampling

TEST(SampleSurface, WeightsSumToTheExactArea) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1.3f, 0, 0},   {0.2f, 0.9f, 0.5f},
                   {5, 5, 5}, {5.001f, 5, 5}, {5, 5.001f, 5}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}};  // the second is far smaller than a cell
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01);
  EXPECT_NEAR(truth.area_m2, mesh.area(), 1e-6 * mesh.area());
  EXPECT_NEAR(areaInBox(mesh, kLargeBox), mesh.area(), 1e-9);
  EXPECT_EQ(truth.points_W.size(), truth.weights_m2.size());
  EXPECT_TRUE(truth.observable.empty());
  EXPECT_TRUE(std::isnan(truth.observable_share));
  // About area / spacing^2 points, plus the cells the edges cross.
  const double interior = mesh.area() / 1e-4;
  EXPECT_GT(static_cast<double>(truth.points_W.size()), interior);
  EXPECT_LT(static_cast<double>(truth.points_W.size()), interior + 2.0 * 3.5 / 0.01);
}

TEST(SampleSurface, OnlyThePartInsideTheBoxCounts) {
  TriangleMesh mesh;
  addQuad(mesh, {0, 0, 0.5}, {2, 0, 0.5}, {2, 2, 0.5}, {0, 2, 0.5});
  const Aabb box{Vec3(-1, -1, 0), Vec3(1.25, 3, 1)};
  const SurfaceGroundTruth truth = sampleSurface(mesh, box, 0.02);
  EXPECT_NEAR(truth.area_m2, 2.5, 1e-5);
  EXPECT_NEAR(areaInBox(mesh, box), 2.5, 1e-9);
  for (const Eigen::Vector3f& p : truth.points_W) {
    ASSERT_LE(p.x(), 1.25f + 1e-6f);
  }
  // A face lying on the box's boundary is inside the closed box.
  const Aabb on_face{Vec3(0, 0, 0.5), Vec3(2, 2, 1)};
  EXPECT_NEAR(sampleSurface(mesh, on_face, 0.05).area_m2, 4.0, 1e-5);
  EXPECT_EQ(sampleSurface(mesh, Aabb{Vec3(3, 3, 0), Vec3(4, 4, 1)}, 0.05).points_W.size(), 0u);
}

TEST(SampleSurface, EverySurfacePointIsWithinSpacingTimesSqrt2OfASample) {
  TriangleMesh mesh;
  // A tilted square, cut into two triangles whose lattices do not line up.
  const Vec3 a(0, 0, 0), b(1, 0, 0.3), c(1, 1, 0.6), d(0, 1, 0.3);
  addQuad(mesh, a, b, c, d);
  const double spacing = 0.05;
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, spacing);
  double worst_cover = 0;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) {
      const Vec3 p = a + (i / 60.0) * (b - a) + (j / 60.0) * (d - a);
      worst_cover = std::max(worst_cover, nearestSampleDistance(truth, p));
    }
  }
  EXPECT_LE(worst_cover, spacing * std::numbers::sqrt2);
  double worst_neighbour = 0;
  for (const Eigen::Vector3f& p : truth.points_W) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& q : truth.points_W) {
      if (&p != &q) best = std::min(best, static_cast<double>((p - q).norm()));
    }
    worst_neighbour = std::max(worst_neighbour, best);
  }
  EXPECT_LE(worst_neighbour, spacing * std::numbers::sqrt2);
}

TEST(SampleSurface, PatchesPartitionThePointsInOrder) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Ones());
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01, 0.1);
  EXPECT_DOUBLE_EQ(truth.patch_size_m, 0.1);
  std::size_t next = 0;
  for (const SurfacePatch& patch : truth.patches) {
    ASSERT_EQ(patch.first_point, next);
    ASSERT_GT(patch.point_count, 0u);
    ASSERT_LE(patch.point_count, 100u);
    EXPECT_NEAR(patch.normal_W.norm(), 1.0f, 1e-6f);
    for (std::size_t k = patch.first_point; k < patch.first_point + patch.point_count; ++k) {
      ASSERT_LE((truth.points_W[k] - patch.center_W).norm(), 0.1f * std::numbers::sqrt2_v<float>);
    }
    next += patch.point_count;
  }
  EXPECT_EQ(next, truth.points_W.size());
  // 6 faces x 2 triangles; a 1 m face has 10 x 10 patch cells per triangle's lattice.
  EXPECT_GE(truth.patches.size(), 6u * 100u);
}

TEST(SampleSurface, RejectsBadArguments) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Ones());
  EXPECT_THROW(sampleSurface(mesh, kLargeBox, 0.0), std::invalid_argument);
  EXPECT_THROW(sampleSurface(mesh, kLargeBox, std::nan("")), std::invalid_argument);
  EXPECT_THROW(sampleSurface(mesh, kLargeBox, 0.01, -1.0), std::invalid_argument);
  EXPECT_THROW(sampleSurface(mesh, Aabb{Vec3::Ones(), Vec3::Zero()}, 0.01), std::invalid_argument);
}

// ------------------------------------------------------------------ coverage

TEST(SubsampleSurface, AnEvenSubsetEstimatesCoverageAndKeepsTheArea) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Ones());
  addCube(mesh, Vec3(2, 0, 0), Vec3(2.5, 0.5, 2));
  SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01);
  // Observable: everything above z = 0.7 (a third of the points or so).
  truth.observable.resize(truth.points_W.size());
  for (std::size_t k = 0; k < truth.points_W.size(); ++k)
    truth.observable[k] = truth.points_W[k].z() > 0.7f ? 1 : 0;
  const std::size_t max_points = truth.points_W.size() / 20;
  const SurfaceGroundTruth subset = subsampleSurface(truth, max_points);
  ASSERT_LE(subset.points_W.size(), max_points);
  EXPECT_GE(subset.points_W.size(), max_points * 9 / 10);
  ASSERT_EQ(subset.weights_m2.size(), subset.points_W.size());
  ASSERT_EQ(subset.observable.size(), subset.points_W.size());
  double weight = 0;
  for (float w : subset.weights_m2) weight += w;
  EXPECT_NEAR(weight, truth.area_m2, 1e-3 * truth.area_m2);

  // A reconstruction of the first cube only, with its top half: the subset's
  // estimates are within a point of the full figures.
  std::vector<SurfacePoint> reconstruction;
  for (const SurfacePoint& p : asReconstruction(sampleSurface(mesh, kLargeBox, 0.03))) {
    if (p.p_W.x() < 1.5 && p.p_W.z() > 0.5) reconstruction.push_back(p);
  }
  const CoverageResult full = evaluateCoverage(truth, reconstruction, 0.05);
  const CoverageResult estimate = evaluateCoverage(subset, reconstruction, 0.05);
  ASSERT_GT(full.surface_coverage, 0.1);
  EXPECT_NEAR(estimate.surface_coverage, full.surface_coverage, 0.01);
  EXPECT_NEAR(estimate.observable_coverage, full.observable_coverage, 0.01);
  EXPECT_EQ(estimate.gt_points, subset.points_W.size());

  const SurfaceGroundTruth again = subsampleSurface(truth, max_points);
  EXPECT_EQ(again.points_W, subset.points_W) << "the subset depends on nothing but its inputs";
  EXPECT_EQ(subsampleSurface(truth, truth.points_W.size()).points_W, truth.points_W);
  EXPECT_THROW(subsampleSurface(truth, 0), std::invalid_argument);
}

TEST(Coverage, AReconstructionSampledFromTheTruthScoresFull) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Ones());
  addCube(mesh, Vec3(2, 0, 0), Vec3(2.5, 0.5, 2));
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01);
  const SurfaceGroundTruth coarse = sampleSurface(mesh, kLargeBox, 0.02);
  const CoverageResult result = evaluateCoverage(truth, asReconstruction(coarse), 0.05);
  EXPECT_GE(result.surface_coverage, 0.999);
  EXPECT_EQ(result.gt_points, truth.points_W.size());
  EXPECT_EQ(result.observed_points, truth.points_W.size());
  EXPECT_EQ(result.reconstructed_points, coarse.points_W.size());
  EXPECT_DOUBLE_EQ(evaluateCoverage(truth, asReconstruction(truth)).surface_coverage, 1.0);
  // No observability computed: its figures are unknown, not zero.
  EXPECT_TRUE(std::isnan(result.observable_coverage));
  EXPECT_TRUE(std::isnan(result.observable_share));
}

TEST(Coverage, AMissingStructureLowersCoverageByItsAreaShare) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Ones());    // 6 m^2
  addCube(mesh, Vec3(3, 0, 0), Vec3(5, 2, 2));  // 24 m^2, dropped from the reconstruction
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01);
  std::vector<SurfacePoint> reconstruction;
  for (const SurfacePoint& p : asReconstruction(sampleSurface(mesh, kLargeBox, 0.03))) {
    if (p.p_W.x() < 2) reconstruction.push_back(p);
  }
  EXPECT_NEAR(evaluateCoverage(truth, reconstruction).surface_coverage, 6.0 / 30.0, 0.005);
}

TEST(Coverage, AMissingFaceLowersCoverageByItsShareLessTheBorderItsNeighboursCover) {
  TriangleMesh mesh;
  addCube(mesh, Vec3::Zero(), Vec3::Constant(2));  // faces of 4 m^2, 24 m^2 in all
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.01);
  std::vector<SurfacePoint> reconstruction;
  for (const SurfacePoint& p : asReconstruction(sampleSurface(mesh, kLargeBox, 0.02))) {
    if (p.p_W.z() < 2.0 - 1e-6) reconstruction.push_back(p);  // no top face
  }
  const double threshold = 0.05;
  const double coverage = evaluateCoverage(truth, reconstruction, threshold).surface_coverage;
  // The side faces' points reach at most `threshold` into the top face.
  const double border_m2 = 4 * 2.0 * threshold;
  EXPECT_LE(coverage, (24.0 - 4.0 + border_m2) / 24.0 + 1e-3);
  EXPECT_GE(coverage, (24.0 - 4.0) / 24.0);
  EXPECT_NEAR(coverage, 1.0 - 4.0 / 24.0, 0.005 + border_m2 / 24.0);
}

TEST(Coverage, PointsOutsideTheBoxCountForNothing) {
  TriangleMesh mesh;
  addQuad(mesh, {0, 0, 0.5}, {2, 0, 0.5}, {2, 2, 0.5}, {0, 2, 0.5});
  const Aabb box{Vec3(-1, -1, 0), Vec3(1, 3, 1)};
  const SurfaceGroundTruth truth = sampleSurface(mesh, box, 0.02);
  // The clipped-away half of the quad, reconstructed: none of it is within
  // the threshold of the truth, which stops at x = 1.
  std::vector<SurfacePoint> reconstruction;
  for (int i = 0; i <= 90; ++i) {
    for (int j = 0; j <= 200; ++j) {
      reconstruction.push_back(pointAt({1.06 + 0.01 * i, 0.01 * j, 0.5}, 0.3));
    }
  }
  reconstruction.push_back(pointAt({std::nan(""), 0, 0.5}, 0.3));
  const CoverageResult result = evaluateCoverage(truth, reconstruction);
  EXPECT_EQ(result.reconstructed_points, 0u);
  EXPECT_EQ(result.observed_points, 0u);
  EXPECT_EQ(result.surface_coverage, 0.0);
  EXPECT_TRUE(std::isnan(result.avg_confidence));
  EXPECT_THAT(result.confidence_histogram, ElementsAre(0, 0, 0, 0, 0, 0, 0, 0, 0, 0));
}

// A surface on the box's boundary is reconstructed on both sides of it: the
// points just outside match, but are not part of the reconstruction's figures.
TEST(Coverage, PointsJustOutsideTheBoxMatchButAreNotCounted) {
  TriangleMesh mesh;
  addQuad(mesh, {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0});  // the ground
  const Aabb box{Vec3(0, 0, 0), Vec3(2, 2, 1)};
  const SurfaceGroundTruth truth = sampleSurface(mesh, box, 0.02);
  std::vector<SurfacePoint> below;
  for (const SurfacePoint& p : asReconstruction(sampleSurface(mesh, box, 0.03), 0.2)) {
    below.push_back(pointAt(p.p_W - Vec3(0, 0, 0.01), 0.2));
  }
  below.push_back(pointAt({1, 1, 0.5}, 0.8));  // the one point inside
  const CoverageResult result = evaluateCoverage(truth, below);
  EXPECT_DOUBLE_EQ(result.surface_coverage, 1.0);
  EXPECT_EQ(result.reconstructed_points, 1u);
  EXPECT_DOUBLE_EQ(result.avg_confidence, 0.8);
  EXPECT_THAT(result.confidence_histogram, ElementsAre(0, 0, 0, 0, 0, 0, 0, 0, 1, 0));
}

TEST(Coverage, HistogramAndAverageConfidenceAreExact) {
  TriangleMesh mesh;
  addQuad(mesh, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.05);
  // Confidences as a float PLY stores them: 0.7f is 0.69999998..., and still
  // belongs in [0.7, 0.8), as a TSDF weight of 7 out of 10 should.
  const std::vector<double> confidences{0.0, 0.05, 0.1, 0.7f, 0.3f, 0.95, 1.0, 1.0, 0.999};
  std::vector<SurfacePoint> reconstruction;
  for (const double c : confidences) reconstruction.push_back(pointAt({0.5, 0.5, 0}, c));
  reconstruction.push_back(pointAt({0.2, 0.2, 0}, std::nan("")));  // no confidence stored
  reconstruction.push_back(pointAt({50, 0, 0}, 0.5));              // outside the box
  const CoverageResult result = evaluateCoverage(truth, reconstruction);
  EXPECT_THAT(result.confidence_histogram, ElementsAre(2, 1, 0, 1, 0, 0, 0, 1, 0, 4));
  double sum = 0;
  for (const double c : confidences) sum += c;
  EXPECT_DOUBLE_EQ(result.avg_confidence, sum / 9.0);
  EXPECT_EQ(result.reconstructed_points, 10u);
}

TEST(Coverage, ObservedMeansWithinTheThreshold) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  mesh.triangles = {{0, 1, 2}};
  const SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.05);
  // Inside the triangle the samples are the cell centres (0.025 + 0.05 i, 0.025 + 0.05 j).
  ASSERT_NEAR(nearestSampleDistance(truth, {0.525, 0.525, 0}), 0.0, 1e-6);
  // 0.049 above the cell centre (0.525, 0.525) and sqrt(0.049^2 + 0.05^2) > 0.05 from all others.
  const CoverageResult one = evaluateCoverage(truth, {pointAt({0.525, 0.525, 0.049}, 1)});
  EXPECT_EQ(one.observed_points, 1u);
  EXPECT_DOUBLE_EQ(one.surface_coverage, 0.05 * 0.05 / 2.0);  // one cell of a 2 m^2 triangle
  EXPECT_EQ(evaluateCoverage(truth, {pointAt({0.525, 0.525, 0.051}, 1)}).observed_points, 0u);
  // A larger threshold reaches the four edge neighbours too.
  EXPECT_EQ(evaluateCoverage(truth, {pointAt({0.525, 0.525, 0.0}, 1)}, 0.051).observed_points, 5u);
}

TEST(Coverage, RejectsBadInput) {
  TriangleMesh mesh;
  addQuad(mesh, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  SurfaceGroundTruth truth = sampleSurface(mesh, kLargeBox, 0.05);
  try {
    evaluateCoverage(truth, {pointAt({0.5, 0.5, 0}, 0.5), pointAt({0.5, 0.5, 0}, 1.5)});
    FAIL() << "a confidence of 1.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("point 1 has confidence 1.5, outside [0, 1]"));
  }
  EXPECT_THROW(evaluateCoverage(truth, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(evaluateCoverage(truth, {}, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  truth.observable.assign(3, 1);
  EXPECT_THROW(evaluateCoverage(truth, {}), std::invalid_argument);
}

// Ground-truth spacing barely matters once it is well below the threshold: a
// reconstruction with holes and 5 mm noise (so that its points keep no fixed
// phase with any lattice), scored against truths sampled ever finer.
TEST(Coverage, IsInsensitiveToTheSpacingBelowTwoCentimetres) {
  ParamSet params;
  params.owner = "scene";
  const ParamSpecs specs = sceneParamSpecs();
  for (const ParamSpec& spec : specs.specs()) params.values[spec.name] = *spec.default_value;
  const Scene scene = buildScene(params);  // builtin:quick
  Rng rng(7);
  std::vector<SurfacePoint> reconstruction;
  for (SurfacePoint p : asReconstruction(sampleSurface(scene.mesh_W, scene.box_W, 0.03))) {
    const Eigen::Vector3i cell = (p.p_W / 0.4).array().floor().cast<int>();
    if ((cell.sum() & 1) != 0) continue;  // holes in a 0.4 m checkerboard
    p.p_W += 0.005 * Vec3(rng.normal(), rng.normal(), rng.normal());
    reconstruction.push_back(p);
  }
  std::vector<double> coverage;
  for (const double spacing : {0.005, 0.01, 0.02, 0.05}) {
    const SurfaceGroundTruth truth = sampleSurface(scene.mesh_W, scene.box_W, spacing);
    coverage.push_back(evaluateCoverage(truth, reconstruction).surface_coverage);
    std::cout << "spacing " << spacing << " m: " << truth.points_W.size() << " points, coverage "
              << coverage.back() << "\n";
  }
  EXPECT_GT(coverage[0], 0.5);
  EXPECT_LT(coverage[0], 0.8);
  EXPECT_NEAR(coverage[1], coverage[0], 0.001);
  EXPECT_NEAR(coverage[2], coverage[0], 0.002);
  EXPECT_NEAR(coverage[3], coverage[0], 0.02);
}

// ------------------------------------------------------------- observability

const Aabb kRoom{Vec3::Zero(), Vec3(4, 4, 3)};

SurfaceGroundTruth observed(const TriangleMesh& mesh, const Aabb& box, double resolution_m,
                            ViewElevations elevations = kLevelCameraElevations) {
  SurfaceGroundTruth truth = sampleSurface(mesh, box, 0.02);
  const FreeSpaceGroundTruth free_space =
      computeFreeSpace(mesh, box, box.max - Vec3::Constant(0.3), resolution_m);
  computeObservability(truth, mesh, free_space, 8.0, 0.3, elevations);
  return truth;
}

bool isObservable(const SurfaceGroundTruth& truth, const SurfacePatch& patch) {
  return truth.observable[patch.first_point] != 0;
}

TEST(Observability, ACubeOnTheGroundHidesOnlyItsBottom) {
  TriangleMesh mesh;
  addCube(mesh, Vec3(1.5, 1.5, 0), Vec3(2.5, 2.5, 1));
  const SurfaceGroundTruth truth = observed(mesh, kRoom, 0.1);
  ASSERT_EQ(truth.observable.size(), truth.points_W.size());
  EXPECT_NEAR(truth.observable_share, 5.0 / 6.0, 0.005);
  for (const SurfacePatch& patch : truth.patches) {
    const bool bottom = patch.center_W.z() < 1e-4f;
    ASSERT_EQ(isObservable(truth, patch), !bottom) << patch.center_W.transpose();
  }
  // Every point of a patch shares its verdict.
  for (const SurfacePatch& patch : truth.patches) {
    for (std::size_t k = patch.first_point; k < patch.first_point + patch.point_count; ++k) {
      ASSERT_EQ(truth.observable[k], truth.observable[patch.first_point]);
    }
  }
  const CoverageResult result = evaluateCoverage(truth, asReconstruction(truth));
  EXPECT_NEAR(result.observable_share, 5.0 / 6.0, 0.005);
  EXPECT_DOUBLE_EQ(result.observable_coverage, 1.0);
}

TEST(Observability, TheInsideOfAClosedHollowBoxIsHidden) {
  TriangleMesh mesh;
  addCube(mesh, Vec3(1, 1, 0), Vec3(3, 3, 2));
  addCube(mesh, Vec3(1.2, 1.2, 0.2), Vec3(2.8, 2.8, 1.8), /*inward=*/true);
  const SurfaceGroundTruth truth = observed(mesh, kRoom, 0.1);
  const Aabb inner{Vec3(1.1, 1.1, 0.1), Vec3(2.9, 2.9, 1.9)};
  std::size_t inner_patches = 0;
  for (const SurfacePatch& patch : truth.patches) {
    const Vec3 c = patch.center_W.cast<double>();
    if (inner.contains(c)) {
      ++inner_patches;
      ASSERT_FALSE(isObservable(truth, patch)) << c.transpose();
    } else {
      ASSERT_EQ(isObservable(truth, patch), c.z() > 1e-4) << c.transpose();
    }
  }
  EXPECT_GT(inner_patches, 1000u);
  const double outer_visible = 4 * 4.0 + 4.0;  // four sides and the top
  EXPECT_NEAR(truth.observable_share, outer_visible / (24.0 + 6 * 1.6 * 1.6), 0.005);
}

// The slab is thinner than a voxel, so the voxels alone would let its
// underside see the free space above it: the mesh test must block that.
TEST(Observability, ASlabOnTheGroundHidesItsUndersideThroughTheMesh) {
  TriangleMesh mesh;
  addCube(mesh, Vec3(1, 1, 0), Vec3(3, 3, 0.05));
  const SurfaceGroundTruth truth = observed(mesh, kRoom, 0.3);
  for (const SurfacePatch& patch : truth.patches) {
    const bool underside = patch.center_W.z() < 1e-4f;
    const bool top = patch.center_W.z() > 0.05f - 1e-4f;
    if (underside || top) {
      ASSERT_EQ(isObservable(truth, patch), top) << patch.center_W.transpose();
    }
  }
  EXPECT_NEAR(truth.observable_share, (4.0 + 8 * 0.05) / (8.0 + 8 * 0.05), 0.005);
}

// The floor of a narrow well open at the top: a camera that cannot look down
// more than 30 degrees never sees it; one looking straight down would.
TEST(Observability, TheElevationLimitHidesTheFloorOfANarrowWell) {
  TriangleMesh mesh;
  addQuad(mesh, {1.6, 1.6, 0}, {2.4, 1.6, 0}, {2.4, 2.4, 0}, {1.6, 2.4, 0});
  addCube(mesh, Vec3(1.4, 1.4, 0), Vec3(2.6, 1.6, 3));
  addCube(mesh, Vec3(1.4, 2.4, 0), Vec3(2.6, 2.6, 3));
  addCube(mesh, Vec3(1.4, 1.6, 0), Vec3(1.6, 2.4, 3));
  addCube(mesh, Vec3(2.4, 1.6, 0), Vec3(2.6, 2.4, 3));
  const Aabb box{Vec3::Zero(), Vec3(4, 4, 6)};
  const auto floor_centre_visible = [&](ViewElevations elevations) {
    const SurfaceGroundTruth truth = observed(mesh, box, 0.3, elevations);
    for (const SurfacePatch& patch : truth.patches) {
      if (patch.center_W.z() < 1e-4f &&
          (patch.center_W - Eigen::Vector3f(2, 2, 0)).norm() < 0.15f) {
        return isObservable(truth, patch);
      }
    }
    ADD_FAILURE() << "no patch at the floor's centre";
    return false;
  };
  EXPECT_FALSE(floor_centre_visible(kLevelCameraElevations));
  EXPECT_TRUE(floor_centre_visible({-0.5 * std::numbers::pi, 0.5 * std::numbers::pi}));
}

// A camera with its optical axis `pitch_down_rad` below the body's x axis,
// image rows level (x right, y down, z forward).
SensorModel cameraPitchedDown(double pitch_down_rad,
                              double fov_vertical_rad = std::numbers::pi / 3) {
  SensorModel sensor;
  sensor.fov_horizontal_rad = std::numbers::pi / 2;
  sensor.fov_vertical_rad = fov_vertical_rad;
  sensor.min_range_m = 0.3;
  sensor.max_range_m = 8;
  const Vec3 z_B(std::cos(pitch_down_rad), 0, -std::sin(pitch_down_rad));
  const Vec3 x_B(0, -1, 0);
  sensor.T_B_C.linear() << x_B, z_B.cross(x_B), z_B;
  return sensor;
}

TEST(ViewElevations, FollowTheCameraTiltAndStopAtTheVertical) {
  constexpr double kPi = std::numbers::pi;
  const ViewElevations level = viewElevations(cameraPitchedDown(0));
  EXPECT_NEAR(level.min_rad, kLevelCameraElevations.min_rad, 1e-12);
  EXPECT_NEAR(level.max_rad, kLevelCameraElevations.max_rad, 1e-12);
  // A camera tilted down sees the ground steeper: the directions back up to
  // it rise by the tilt.
  const ViewElevations rotors = viewElevations(cameraPitchedDown(0.1));
  EXPECT_NEAR(rotors.min_rad, 0.1 - kPi / 6, 1e-12);
  EXPECT_NEAR(rotors.max_rad, 0.1 + kPi / 6, 1e-12);
  const ViewElevations nadir = viewElevations(cameraPitchedDown(kPi / 2));
  EXPECT_NEAR(nadir.min_rad, kPi / 3, 1e-12);
  EXPECT_NEAR(nadir.max_rad, kPi / 2, 1e-12);
  EXPECT_THROW(viewElevations(cameraPitchedDown(0, 0)), std::invalid_argument);
  EXPECT_THROW(viewElevations(cameraPitchedDown(0, kPi)), std::invalid_argument);
}

// A table top in mid-air: a level camera sees its underside from below, one
// pitched 45 degrees down never looks up and cannot. Both see the top.
TEST(Observability, ACameraPitchedDownCannotSeeTheUndersideOfATable) {
  TriangleMesh mesh;
  addCube(mesh, Vec3(1, 1, 1.5), Vec3(3, 3, 1.7));
  for (const double pitch_down_rad : {0.0, std::numbers::pi / 4}) {
    const SurfaceGroundTruth truth =
        observed(mesh, kRoom, 0.1, viewElevations(cameraPitchedDown(pitch_down_rad)));
    std::size_t undersides = 0;
    std::size_t tops = 0;
    for (const SurfacePatch& patch : truth.patches) {
      if (std::abs(patch.center_W.z() - 1.5f) < 1e-4f) {
        ++undersides;
        ASSERT_EQ(isObservable(truth, patch), pitch_down_rad == 0.0) << patch.center_W.transpose();
      } else if (std::abs(patch.center_W.z() - 1.7f) < 1e-4f) {
        ++tops;
        ASSERT_TRUE(isObservable(truth, patch)) << patch.center_W.transpose();
      }
    }
    EXPECT_GT(undersides, 10u);
    EXPECT_GT(tops, 10u);
  }
}

TEST(Observability, RejectsBadArguments) {
  TriangleMesh mesh;
  addCube(mesh, Vec3(1.5, 1.5, 0), Vec3(2.5, 2.5, 1));
  SurfaceGroundTruth truth = sampleSurface(mesh, kRoom, 0.05);
  const FreeSpaceGroundTruth free_space = computeFreeSpace(mesh, kRoom, Vec3(0.5, 0.5, 2), 0.3);
  EXPECT_THROW(computeObservability(truth, mesh, free_space, 0.3, 0.3), std::invalid_argument);
  EXPECT_THROW(computeObservability(truth, mesh, free_space, 8, -1), std::invalid_argument);
  EXPECT_THROW(computeObservability(truth, mesh, free_space, 8, 0.3, {0.2, 0.2}),
               std::invalid_argument);
  EXPECT_THROW(computeObservability(truth, mesh, free_space, 8, 0.3, {-2.0, 0.5}),
               std::invalid_argument);
  EXPECT_THROW(computeObservability(truth, mesh, FreeSpaceGroundTruth{}, 8, 0.3),
               std::invalid_argument);
}

}  // namespace
}  // namespace surfscout
