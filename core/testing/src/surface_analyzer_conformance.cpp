// Conformance suite for SurfaceAnalyzer plugins. The plugin is built with its
// default parameters and analyses synthetic surface points: a sphere
// of radius 2 m (outward normals, 3 cm spacing, the density of a 0.03125 m
// TSDF) whose cap around +z was never observed (no points: a hole) and whose
// cap around -x was seen a little (confidence 0.3); everything else has
// confidence 1. The checks assume what the contract implies for any sensible
// analyzer: the tentative surface closes the hole, Conf is averaged over a
// neighbourhood smaller than kMaxNeighbourhood_m, and P_surf's threshold
// separates 0.3 from 1 (Table I: 0.4). The cases that only read the sphere's
// analysis share one (see Plugin::sphere()).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

// Off the round numbers so that the sphere does not line up with a grid
// anchored at the origin.
const Vec3 kCentre_W(0.37, -0.21, 0.13);
constexpr double kRadius_m = 2.0;
constexpr double kSpacing_m = 0.03;
constexpr double kModelVoxel_m = 0.03125;
constexpr double kHoleHalfAngle_rad = 25.0 * std::numbers::pi / 180.0;
constexpr double kPatchHalfAngle_rad = 30.0 * std::numbers::pi / 180.0;
constexpr double kPatchConfidence = 0.3;
/// Samples this far (along the sphere) inside the hole or the patch must not
/// see a point of the other kind.
constexpr double kMaxNeighbourhood_m = 0.5;
const Vec3 kHoleAxis = Vec3::UnitZ();
const Vec3 kPatchAxis = -Vec3::UnitX();

Aabb sphereRegion() {
  return Aabb{kCentre_W - Vec3::Constant(kRadius_m + 1), kCentre_W + Vec3::Constant(kRadius_m + 1)};
}

/// Angle between the direction of p_W from the centre and `axis`.
double angleTo(const Vec3& p_W, const Vec3& axis) {
  return std::acos(std::clamp((p_W - kCentre_W).normalized().dot(axis), -1.0, 1.0));
}

/// The sphere's surface points (Fibonacci lattice, about kSpacing_m apart).
std::vector<SurfacePoint> sphereWithHole() {
  const double area = 4 * std::numbers::pi * kRadius_m * kRadius_m;
  const int n = static_cast<int>(area / (kSpacing_m * kSpacing_m));
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  std::vector<SurfacePoint> points;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n;
    const double r = std::sqrt(1 - z * z);
    const Vec3 normal(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Vec3 p_W = kCentre_W + kRadius_m * normal;
    if (angleTo(p_W, kHoleAxis) < kHoleHalfAngle_rad) continue;
    const double confidence = angleTo(p_W, kPatchAxis) < kPatchHalfAngle_rad ? kPatchConfidence : 1;
    points.push_back({p_W, normal, confidence});
  }
  return points;
}

SurfaceAnalysis analyzeSphere(SurfaceAnalyzer& analyzer, const Aabb& region_W = sphereRegion()) {
  return analyzer.analyze(sphereWithHole(), region_W, kModelVoxel_m);
}

/// What a case works with: the plugin under test.
class Plugin {
 public:
  Plugin(const Registry& registry, std::string name)
      : registry_(registry), name_(std::move(name)) {}

  /// A new instance with default parameters, set up unless told otherwise.
  std::unique_ptr<SurfaceAnalyzer> make(bool set_up = true) const {
    auto analyzer = registry_.create<SurfaceAnalyzer>(
        defaultChoice(registry_, SurfaceAnalyzer::kInterfaceName, name_));
    if (set_up) analyzer->setup();
    return analyzer;
  }

  /// The analysis of the sphere over sphereRegion() by a fresh instance,
  /// computed once per plugin and shared by the cases that only read it (a
  /// reconstruction takes seconds); the determinism cases check that
  /// recomputing it gives the same.
  const SurfaceAnalysis& sphere() const {
    static std::map<std::string, SurfaceAnalysis> cache;
    auto it = cache.find(name_);
    if (it == cache.end()) it = cache.emplace(name_, analyzeSphere(*make())).first;
    return it->second;
  }

 private:
  const Registry& registry_;  // not owned; outlives the test run
  std::string name_;
};

using Body = void (*)(const Plugin&);

void samplesLieOnTheSphere(const Plugin& plugin) {
  const SurfaceAnalysis& analysis = plugin.sphere();
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  ASSERT_FALSE(analysis.tentative.empty());
  std::size_t near = 0, outward = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    const Vec3 radial = sample.p_W - kCentre_W;
    if (std::abs(radial.norm() - kRadius_m) < 0.1) ++near;
    EXPECT_NEAR(sample.normal_W.norm(), 1.0, 1e-6) << "normals must be unit vectors";
    if (sample.normal_W.dot(radial.normalized()) > 0.5) ++outward;
  }
  const auto n = static_cast<double>(analysis.tentative.size());
  EXPECT_GE(near, 0.95 * n) << "of " << n << " samples, only " << near
                            << " lie within 0.1 m of the sphere";
  EXPECT_GE(outward, 0.95 * n) << "of " << n << " samples, only " << outward
                               << " have normals pointing out of the sphere";
}

void holeIsLowConfidence(const Plugin& plugin) {
  const SurfaceAnalysis& analysis = plugin.sphere();
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  const double inner_rad = kHoleHalfAngle_rad - kMaxNeighbourhood_m / kRadius_m;
  std::size_t in_hole = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    if (angleTo(sample.p_W, kHoleAxis) >= inner_rad) continue;
    ++in_hole;
    EXPECT_EQ(sample.confidence, 0.0) << "sample in the unobserved cap at "
                                      << sample.p_W.transpose() << " has no surface point near it";
  }
  EXPECT_GT(in_hole, 0u) << "the tentative surface does not close the unobserved cap";
  const std::size_t low_in_hole = static_cast<std::size_t>(
      std::count_if(analysis.low_confidence.begin(), analysis.low_confidence.end(),
                    [&](const SurfacePoint& p) { return angleTo(p.p_W, kHoleAxis) < inner_rad; }));
  EXPECT_EQ(low_in_hole, in_hole) << "every sample of the unobserved cap belongs to P_surf";
}

void seenSurfaceIsConfident(const Plugin& plugin) {
  const SurfaceAnalysis& analysis = plugin.sphere();
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  const double margin_rad = kMaxNeighbourhood_m / kRadius_m;
  const auto farFromBoth = [&](const Vec3& p_W) {
    return angleTo(p_W, kHoleAxis) > kHoleHalfAngle_rad + margin_rad &&
           angleTo(p_W, kPatchAxis) > kPatchHalfAngle_rad + margin_rad;
  };
  std::size_t far = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    if (!farFromBoth(sample.p_W)) continue;
    ++far;
    EXPECT_GT(sample.confidence, 0.99)
        << "sample at " << sample.p_W.transpose() << " is surrounded by points of confidence 1";
  }
  EXPECT_GT(far, analysis.tentative.size() / 2);
  for (const SurfacePoint& sample : analysis.low_confidence) {
    EXPECT_FALSE(farFromBoth(sample.p_W))
        << "sample at " << sample.p_W.transpose() << " of confidence " << sample.confidence
        << " is in P_surf although every point near it has confidence 1";
  }
}

void weaklySeenPatchIsLowConfidence(const Plugin& plugin) {
  const SurfaceAnalysis& analysis = plugin.sphere();
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  const double inner_rad = kPatchHalfAngle_rad - kMaxNeighbourhood_m / kRadius_m;
  std::size_t in_patch = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    if (angleTo(sample.p_W, kPatchAxis) >= inner_rad) continue;
    ++in_patch;
    EXPECT_NEAR(sample.confidence, kPatchConfidence, 1e-9)
        << "sample at " << sample.p_W.transpose() << " is surrounded by points of confidence "
        << kPatchConfidence;
  }
  EXPECT_GT(in_patch, 0u);
  const std::size_t low_in_patch = static_cast<std::size_t>(
      std::count_if(analysis.low_confidence.begin(), analysis.low_confidence.end(),
                    [&](const SurfacePoint& p) { return angleTo(p.p_W, kPatchAxis) < inner_rad; }));
  EXPECT_EQ(low_in_patch, in_patch) << "confidence 0.3 is below theta_low-conf";
}

/// Confidences in [0, 1]; P_surf is the tentative samples below one threshold.
void lowConfidenceIsAThresholdOfTentative(const Plugin& plugin) {
  const SurfaceAnalysis& analysis = plugin.sphere();
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  for (const SurfacePoint& sample : analysis.tentative) {
    EXPECT_GE(sample.confidence, 0.0);
    EXPECT_LE(sample.confidence, 1.0);
  }
  const auto same = [](const SurfacePoint& a, const SurfacePoint& b) {
    return a.p_W == b.p_W && a.normal_W == b.normal_W && a.confidence == b.confidence;
  };
  double max_low = -1;
  for (const SurfacePoint& low : analysis.low_confidence) {
    EXPECT_TRUE(std::any_of(analysis.tentative.begin(), analysis.tentative.end(),
                            [&](const SurfacePoint& t) { return same(t, low); }))
        << "P_surf point at " << low.p_W.transpose() << " is not a tentative sample";
    max_low = std::max(max_low, low.confidence);
  }
  for (const SurfacePoint& sample : analysis.tentative) {
    const bool listed = std::any_of(analysis.low_confidence.begin(), analysis.low_confidence.end(),
                                    [&](const SurfacePoint& low) { return same(sample, low); });
    if (!listed) {
      EXPECT_GT(sample.confidence, max_low)
          << "sample of confidence " << sample.confidence
          << " is not in P_surf although a sample of confidence " << max_low << " is";
    }
  }
}

void samplesStayInTheRegion(const Plugin& plugin) {
  // Cuts the sphere 1.2 m from its centre along +x; the points beyond are input too.
  Aabb region_W = sphereRegion();
  region_W.max.x() = kCentre_W.x() + 1.2;
  const SurfaceAnalysis analysis = analyzeSphere(*plugin.make(), region_W);
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  std::size_t near_cut = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    EXPECT_TRUE(region_W.contains(sample.p_W)) << sample.p_W.transpose() << " is outside";
    if (sample.p_W.x() > kCentre_W.x() + 0.9) ++near_cut;
  }
  EXPECT_GT(near_cut, 0u) << "the surface up to the region's side is missing";
}

void tooFewPointsIsReported(const Plugin& plugin) {
  auto analyzer = plugin.make();
  const SurfaceAnalysis empty = analyzer->analyze({}, sphereRegion(), kModelVoxel_m);
  EXPECT_EQ(empty.status, SurfaceAnalysis::Status::kTooFewPoints) << empty.message;
  EXPECT_FALSE(empty.message.empty());
  EXPECT_TRUE(empty.tentative.empty());
  EXPECT_TRUE(empty.low_confidence.empty());

  // The whole sphere is input, but only ten points lie inside the region.
  std::vector<SurfacePoint> points = sphereWithHole();
  const Aabb far_W{Vec3(20, 20, 20), Vec3(21, 21, 21)};
  for (int i = 0; i < 10; ++i)
    points.push_back({Vec3(20.5, 20.5, 20.1 + 0.08 * i), Vec3::UnitX(), 1});
  const SurfaceAnalysis few = analyzer->analyze(points, far_W, kModelVoxel_m);
  EXPECT_EQ(few.status, SurfaceAnalysis::Status::kTooFewPoints) << few.message;
  EXPECT_TRUE(few.tentative.empty());
}

void expectSameAnalysis(const SurfaceAnalysis& a, const SurfaceAnalysis& b) {
  ASSERT_EQ(a.tentative.size(), b.tentative.size());
  ASSERT_EQ(a.low_confidence.size(), b.low_confidence.size());
  for (std::size_t i = 0; i < a.tentative.size(); ++i) {
    EXPECT_EQ(a.tentative[i].p_W, b.tentative[i].p_W) << "sample " << i;
    EXPECT_EQ(a.tentative[i].normal_W, b.tentative[i].normal_W) << "sample " << i;
    EXPECT_EQ(a.tentative[i].confidence, b.tentative[i].confidence) << "sample " << i;
  }
}

/// The same instance twice, then a second instance: no state carried over
/// from a call, none hidden between instances.
void sameInputSameOutput(const Plugin& plugin) {
  auto analyzer = plugin.make();
  const SurfaceAnalysis first = analyzeSphere(*analyzer);
  ASSERT_EQ(first.status, SurfaceAnalysis::Status::kOk) << first.message;
  expectSameAnalysis(first, analyzeSphere(*analyzer));
  expectSameAnalysis(first, plugin.sphere());
}

void callsOutOfOrderThrow(const Plugin& plugin) {
  auto analyzer = plugin.make(false);
  EXPECT_THROW(analyzer->analyze(sphereWithHole(), sphereRegion(), kModelVoxel_m), LifecycleError);
  analyzer->setup();
  EXPECT_THROW(analyzer->setup(), LifecycleError);
}

class SurfaceAnalyzerCase : public testing::Test {
 public:
  SurfaceAnalyzerCase(const Registry& registry, std::string plugin, Body body)
      : plugin_(registry, std::move(plugin)), body_(body) {}
  void TestBody() override { body_(plugin_); }

 private:
  Plugin plugin_;
  Body body_;
};

}  // namespace

void registerSurfaceAnalyzerSuite(const Registry& registry, const PluginInfo& info) {
  const std::string suite = "SurfaceAnalyzerConformance/" + info.name;
  const std::pair<const char*, Body> cases[] = {
      {"SamplesLieOnTheSphere", &samplesLieOnTheSphere},
      {"HoleIsLowConfidence", &holeIsLowConfidence},
      {"SeenSurfaceIsConfident", &seenSurfaceIsConfident},
      {"WeaklySeenPatchIsLowConfidence", &weaklySeenPatchIsLowConfidence},
      {"LowConfidenceIsAThresholdOfTentative", &lowConfidenceIsAThresholdOfTentative},
      {"SamplesStayInTheRegion", &samplesStayInTheRegion},
      {"TooFewPointsIsReported", &tooFewPointsIsReported},
      {"SameInputSameOutput", &sameInputSameOutput},
      {"CallsOutOfOrderThrow", &callsOutOfOrderThrow},
  };
  for (const auto& [test, body] : cases) {
    testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                          [&registry, plugin = info.name, body = body]() -> testing::Test* {
                            return new SurfaceAnalyzerCase(registry, plugin, body);
                          });
  }
}

}  // namespace surfscout::conformance
