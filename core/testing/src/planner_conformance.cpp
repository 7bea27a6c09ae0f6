// Conformance of Planner plugins: the contract in interfaces/planner.hpp, on a
// GridMap double with known-free, unknown and occupied parts.
#include <gtest/gtest.h>
#include <malloc.h>

#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/testing/checker_double.hpp"
#include "surfscout/testing/grid_map_double.hpp"
#include "surfscout/testing/sensor_model_double.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

const Aabb kBox{Vec3(-6, -6, 0), Vec3(6, 6, 3.6)};

class PlannerSuite : public testing::Test {
 public:
  PlannerSuite(const Registry& registry, std::string name)
      : registry_(registry), name_(std::move(name)) {}

 protected:
  void SetUp() override {
    map_.setup(kBox);
    checker_ = std::make_unique<PredicateChecker>(kBox, [this](const Vec3& p) {
      // A sphere of 0.35 m around the position, in known-free cells only.
      for (const Vec3& d : {Vec3(0, 0, 0), Vec3(0.35, 0, 0), Vec3(-0.35, 0, 0), Vec3(0, 0.35, 0),
                            Vec3(0, -0.35, 0), Vec3(0, 0, 0.35), Vec3(0, 0, -0.35)}) {
        if (map_.state(p + d) != CellState::kFree) return false;
      }
      return true;
    });
    start_.p_W = Vec3(-4, -4, 1.5);
  }

  /// The west half is known free with an occupied pillar; the east half unknown.
  void mapHalf() {
    map_.fill(Aabb{Vec3(-6, -6, 0), Vec3(0, 6, 3.6)}, CellState::kFree);
    map_.fill(Aabb{Vec3(-2.5, -0.5, 0), Vec3(-1.5, 0.5, 3.6)}, CellState::kOccupied);
  }

  std::unique_ptr<Planner> make(std::uint64_t seed) {
    auto planner = registry_.create<Planner>(defaultChoice(registry_, "planner", name_));
    PlannerContext context;
    context.registry = &registry_;
    context.map = &map_;
    context.checker = checker_.get();
    context.sensor = forwardDepthCamera();
    context.box_W = kBox;
    context.rng = Rng(seed);
    planner->setup(context);
    return planner;
  }

  void expectExecutable(const Pose4& from, const PlanResult& plan) {
    Pose4 q = from;
    for (const Pose4& wp : plan.waypoints) {
      EXPECT_TRUE(kBox.contains(wp.p_W));
      EXPECT_TRUE(checker_->isSegmentFree(q, wp, UnknownPolicy::kBlocked))
          << "segment to (" << wp.p_W.transpose() << ") is not free in the map";
      q = wp;
    }
  }

  const Registry& registry_;
  std::string name_;
  GridMap map_{0.3};
  std::unique_ptr<PredicateChecker> checker_;
  Pose4 start_;
};

class PlanBeforeSetupThrows : public PlannerSuite {
 public:
  using PlannerSuite::PlannerSuite;
  void TestBody() override {
    auto planner = registry_.create<Planner>(defaultChoice(registry_, "planner", name_));
    EXPECT_THROW(planner->plan(start_), LifecycleError);
  }
};

class PathsAreFreeInTheMap : public PlannerSuite {
 public:
  using PlannerSuite::PlannerSuite;
  void TestBody() override {
    mapHalf();
    auto planner = make(3);
    Pose4 q = start_;
    for (int i = 0; i < 5; ++i) {
      const PlanResult plan = planner->plan(q);
      if (plan.status != PlanStatus::kPath) {
        EXPECT_FALSE(plan.message.empty()) << "a non-path status must say why";
        break;
      }
      ASSERT_FALSE(plan.waypoints.empty()) << "kPath with no waypoints";
      expectExecutable(q, plan);
      q = plan.waypoints.back();
    }
  }
};

class SameSeedSamePlan : public PlannerSuite {
 public:
  using PlannerSuite::PlannerSuite;
  void TestBody() override {
    mapHalf();
    const PlanResult a = make(11)->plan(start_);
    const PlanResult b = make(11)->plan(start_);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
    for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
      EXPECT_EQ(a.waypoints[i].p_W, b.waypoints[i].p_W);
      EXPECT_EQ(a.waypoints[i].yaw_rad, b.waypoints[i].yaw_rad);
    }
  }
};

class FullyKnownMapEndsInDone : public PlannerSuite {
 public:
  using PlannerSuite::PlannerSuite;
  void TestBody() override {
    map_.fill(kBox, CellState::kFree);
    auto planner = make(5);
    Pose4 q = start_;
    for (int i = 0; i < 200; ++i) {
      const PlanResult plan = planner->plan(q);
      if (plan.status == PlanStatus::kDone) {
        EXPECT_FALSE(plan.message.empty()) << "kDone must give its reason";
        return;
      }
      if (plan.status == PlanStatus::kPath) {
        expectExecutable(q, plan);
        q = plan.waypoints.back();
      }
    }
    FAIL() << "no kDone after 200 plans although nothing is unknown";
  }
};

/// Plans from one pose on one map hold the planner's memory steady: what a
/// long mission's thousand replans would otherwise accumulate (a soak test
/// in miniature; heap bytes in use, from glibc's allocator).
class RepeatedPlansHoldTheirMemory : public PlannerSuite {
 public:
  using PlannerSuite::PlannerSuite;
  void TestBody() override {
    if (::mallinfo2().arena == 0)
      GTEST_SKIP() << "no glibc heap statistics (a sanitizer's allocator)";
    mapHalf();
    auto planner = make(7);
    constexpr int kWarmUp = 5;
    constexpr int kPlans = 20;
    // A planner may keep a log line or a statistic per plan, not a map or a tree.
    constexpr double kAllowedBytesPerPlan = 16 * 1024;
    for (int i = 0; i < kWarmUp; ++i) planner->plan(start_);
    const double before = static_cast<double>(::mallinfo2().uordblks);
    for (int i = 0; i < kPlans; ++i) planner->plan(start_);
    const double growth = static_cast<double>(::mallinfo2().uordblks) - before;
    EXPECT_LE(growth, kPlans * kAllowedBytesPerPlan)
        << "the heap grew by " << growth / kPlans << " bytes per plan over " << kPlans
        << " plans from one pose on an unchanging map";
  }
};

template <class T>
void add(const Registry& registry, const std::string& name, const char* test) {
  const std::string suite = "PlannerConformance/" + name;
  testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                        [&registry, name]() -> testing::Test* { return new T(registry, name); });
}

}  // namespace

void registerPlannerSuite(const Registry& registry, const PluginInfo& info) {
  add<PlanBeforeSetupThrows>(registry, info.name, "PlanBeforeSetupThrows");
  add<PathsAreFreeInTheMap>(registry, info.name, "PathsAreFreeInTheMap");
  add<SameSeedSamePlan>(registry, info.name, "SameSeedSamePlan");
  add<FullyKnownMapEndsInDone>(registry, info.name, "FullyKnownMapEndsInDone");
  add<RepeatedPlansHoldTheirMemory>(registry, info.name, "RepeatedPlansHoldTheirMemory");
}

}  // namespace surfscout::conformance
