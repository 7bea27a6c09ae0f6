// The nlopt_refined tour solver on hand-made refinement problems: views
// confined to boxes beside a straight corridor (known optimum), forbidden
// regions and blocked legs, random instances against its base, determinism,
// the budget, and what it does without refinement data.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

constexpr double kBudgetS = 10.0;
/// A region no position is in: the node may not move.
const Aabb kNowhere{Vec3::Constant(1), Vec3::Constant(-1)};

class NloptRefined : public testing::Test {
 protected:
  void SetUp() override {
    for (const char* library : {"libsurfscout_two_opt.so", "libsurfscout_gtsp_two_opt.so",
                                "libsurfscout_nlopt_refined.so"}) {
      const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / library;
      ASSERT_TRUE(host_.loadLibrary(path))
          << path << ": " << (host_.errors().empty() ? "" : host_.errors().back().reason);
    }
  }

  /// nlopt_refined with its defaults, `base` as its base solver.
  std::unique_ptr<TourSolver> make(const std::string& base = "gtsp_two_opt",
                                   std::uint64_t seed = 1) {
    PluginChoice choice =
        defaultChoice(host_.registry(), TourSolver::kInterfaceName, "nlopt_refined");
    auto params = std::make_shared<ParamSet>(*choice.params);
    params->values.at("base") = defaultChoice(host_.registry(), TourSolver::kInterfaceName, base);
    choice.params = params;
    auto solver = host_.registry().create<TourSolver>(choice);
    solver->setup(Rng(seed));
    return solver;
  }

  std::unique_ptr<TourSolver> plain(const std::string& name) {
    auto solver = host_.registry().create<TourSolver>(
        defaultChoice(host_.registry(), TourSolver::kInterfaceName, name));
    solver->setup(Rng(1));
    return solver;
  }

  PluginHost host_;
};

double distance(const Pose4& a, const Pose4& b) { return (b.p_W - a.p_W).norm(); }

/// Nodes at `positions`, Euclidean costs, each node movable inside its box
/// (kNowhere: it may not move); straight legs always flyable.
TourProblem boxes(const std::vector<Vec3>& positions, const std::vector<Aabb>& regions) {
  TourProblem problem;
  problem.num_nodes = static_cast<int>(positions.size());
  ViewRefinement refinement;
  for (const Vec3& p : positions) refinement.configurations.push_back(Pose4{p, 0.0});
  problem.cost = [configurations = refinement.configurations](int i, int j) {
    return distance(configurations[i], configurations[j]);
  };
  refinement.place = [regions](int node, const Vec3& p_W) -> std::optional<Pose4> {
    if (!regions[node].contains(p_W)) return std::nullopt;
    return Pose4{p_W, 0.0};
  };
  refinement.travel = distance;
  problem.refinement = std::move(refinement);
  return problem;
}

/// The refined tour's cost recomputed from the contract: cost() for legs whose
/// ends did not move, travel() for the others.
double refinedCost(const TourProblem& problem, const TourResult& result) {
  const ViewRefinement& r = *problem.refinement;
  const auto moved = [&](std::size_t k) {
    const Pose4& original = r.configurations[result.order[k]];
    return result.refined[k].p_W != original.p_W || result.refined[k].yaw_rad != original.yaw_rad;
  };
  const std::size_t m = result.order.size();
  double total = 0;
  const std::size_t legs = problem.closed ? (m >= 2 ? m : 0) : (m > 0 ? m - 1 : 0);
  for (std::size_t k = 0; k < legs; ++k) {
    const std::size_t next = (k + 1) % m;
    total += moved(k) || moved(next) ? r.travel(result.refined[k], result.refined[next])
                                     : problem.cost(result.order[k], result.order[next]);
  }
  return total;
}

/// Every refined configuration is one `place` accepts (or the original), the
/// fixed ends did not move, and the reported cost is the recomputed one.
void expectContract(const TourProblem& problem, const TourResult& result) {
  ASSERT_NE(result.status, TourStatus::kInvalid) << result.message;
  ASSERT_FALSE(checkTour(problem, result.order));
  ASSERT_EQ(result.refined.size(), result.order.size());
  const ViewRefinement& r = *problem.refinement;
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    const int node = result.order[k];
    const Pose4& q = result.refined[k];
    if (q.p_W == r.configurations[node].p_W) continue;
    EXPECT_FALSE(problem.start == node) << "the fixed start moved";
    EXPECT_FALSE(problem.end == node) << "the fixed end moved";
    const auto placed = r.place(node, q.p_W);
    ASSERT_TRUE(placed) << "node " << node << " moved to an infeasible position";
    EXPECT_EQ(placed->yaw_rad, q.yaw_rad);
  }
  EXPECT_NEAR(result.cost, refinedCost(problem, result), 1e-9 * (1 + result.cost));
}

TEST_F(NloptRefined, FindsTheShortestRouteThroughBoxesBesideACorridor) {
  // From (0,0,0) to (10,0,0) past three boxes at y in [2, 4]: the optimum
  // climbs to the far corner of the first box, runs along y = 2 and comes
  // down from the near corner of the last one.
  const std::vector<Vec3> positions{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(2.5, 3, 0), Vec3(5, 3, 0),
                                    Vec3(7.5, 3, 0)};
  const std::vector<Aabb> regions{kNowhere, kNowhere, Aabb{Vec3(1.5, 2, -1), Vec3(3.5, 4, 1)},
                                  Aabb{Vec3(4, 2, -1), Vec3(6, 4, 1)},
                                  Aabb{Vec3(6.5, 2, -1), Vec3(8.5, 4, 1)}};
  TourProblem problem = boxes(positions, regions);
  problem.start = 0;
  problem.end = 1;
  const TourResult base = plain("gtsp_two_opt")->solve(problem, kBudgetS);
  const TourResult result = make()->solve(problem, kBudgetS);
  expectContract(problem, result);
  EXPECT_EQ(result.order, base.order);
  EXPECT_EQ(result.order, (std::vector<int>{0, 2, 3, 4, 1}));
  EXPECT_EQ(result.status, TourStatus::kSolved) << result.message;
  const double optimum = 2 * std::hypot(3.5, 2.0) + 3.0;
  EXPECT_NEAR(result.cost, optimum, 0.02) << result.message;
  EXPECT_GE(result.cost, optimum - 1e-9);
  EXPECT_NEAR(result.refined[1].p_W.x(), 3.5, 0.05);
  EXPECT_NEAR(result.refined[3].p_W.x(), 6.5, 0.05);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(result.refined[k].p_W.y(), 2.0, 0.02);
  EXPECT_LT(result.cost, base.cost);
  EXPECT_THAT(result.message, HasSubstr("moved 3 of 5"));
}

TEST_F(NloptRefined, NeverEntersForbiddenPositionsNorBlockedLegs) {
  // One view above a corridor; positions below y = 2.5 are forbidden, and so
  // is any leg that crosses the wall x = 5 below y = 3.
  TourProblem problem = boxes({Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(5, 3.5, 0)},
                              {kNowhere, kNowhere, Aabb{Vec3(3, 0, -1), Vec3(7, 5, 1)}});
  const auto allowed = problem.refinement->place;
  problem.refinement->place = [allowed](int node, const Vec3& p_W) -> std::optional<Pose4> {
    if (p_W.y() < 2.5) return std::nullopt;
    return allowed(node, p_W);
  };
  problem.refinement->travel = [](const Pose4& a, const Pose4& b) {
    const double dx = b.p_W.x() - a.p_W.x();
    if (dx != 0) {
      const double t = (5.0 - a.p_W.x()) / dx;
      const double y = a.p_W.y() + t * (b.p_W.y() - a.p_W.y());
      if (t >= 0 && t <= 1 && y < 3.0) return std::numeric_limits<double>::infinity();
    }
    return distance(a, b);
  };
  problem.start = 0;
  problem.end = 1;
  const TourResult result = make()->solve(problem, kBudgetS);
  expectContract(problem, result);
  ASSERT_EQ(result.order, (std::vector<int>{0, 2, 1}));
  // The view cannot pass x = 5 below y = 3 on its legs, so it stays on the
  // wall line at y >= 3: the best is (5, 3), 2 * hypot(5, 3).
  EXPECT_TRUE(std::isfinite(result.cost));
  EXPECT_GE(result.refined[1].p_W.y(), 2.5);
  EXPECT_GE(result.cost, 2 * std::hypot(5.0, 3.0) - 1e-9);
  EXPECT_LT(result.cost, 2 * std::hypot(5.0, 3.5));
}

TEST_F(NloptRefined, NothingFeasibleLeavesTheBaseTour) {
  TourProblem problem =
      boxes({Vec3(0, 0, 0), Vec3(4, 3, 0), Vec3(8, 0, 0)}, {kNowhere, kNowhere, kNowhere});
  problem.closed = true;
  const TourResult base = plain("gtsp_two_opt")->solve(problem, kBudgetS);
  const TourResult result = make()->solve(problem, kBudgetS);
  expectContract(problem, result);
  EXPECT_EQ(result.order, base.order);
  EXPECT_EQ(result.cost, base.cost);
  EXPECT_EQ(result.status, base.status);
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    EXPECT_EQ(result.refined[k].p_W, problem.refinement->configurations[result.order[k]].p_W);
  }
}

/// Clusters of 1-3 views at random points in a 30 x 30 x 5 m box, each free
/// to move in a random box of up to 3 m around it except inside five spheres;
/// travel is blocked through the spheres. cost() is the straight length, or
/// 1.5 times it for blocked pairs (standing in for a detour).
TourProblem randomViews(Rng& rng, int clusters) {
  std::vector<Vec3> positions;
  std::vector<Aabb> regions;
  std::vector<std::vector<int>> sets(clusters);
  std::vector<std::pair<Vec3, double>> spheres;
  for (int s = 0; s < 5; ++s) {
    const double x = rng.uniform(0, 30);
    const double y = rng.uniform(0, 30);
    const double z = rng.uniform(0, 5);
    const double radius = rng.uniform(1, 3);
    spheres.emplace_back(Vec3(x, y, z), radius);
  }
  const auto outside = [spheres](const Vec3& p) {
    for (const auto& [c, radius] : spheres) {
      if ((p - c).norm() < radius) return false;
    }
    return true;
  };
  while (positions.size() < static_cast<std::size_t>(clusters) * 2) {
    const double x = rng.uniform(0, 30);
    const double y = rng.uniform(0, 30);
    const double z = rng.uniform(0, 5);
    const Vec3 p(x, y, z);
    if (!outside(p)) continue;
    const double half = rng.uniform(0.2, 1.5);
    const auto cluster = static_cast<std::size_t>(rng.index(clusters));
    if (sets[cluster].size() == 3) continue;
    sets[cluster].push_back(static_cast<int>(positions.size()));
    positions.push_back(p);
    regions.push_back(Aabb{p - Vec3::Constant(half), p + Vec3::Constant(half)});
  }
  std::erase_if(sets, [](const std::vector<int>& set) { return set.empty(); });
  TourProblem problem = boxes(positions, regions);
  const auto blocked = [spheres](const Pose4& a, const Pose4& b) {
    for (const auto& [c, radius] : spheres) {
      const Vec3 ab = b.p_W - a.p_W;
      const double t =
          std::clamp((c - a.p_W).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      if ((a.p_W + t * ab - c).norm() < radius) return true;
    }
    return false;
  };
  const auto place = problem.refinement->place;
  problem.refinement->place = [place, outside](int node, const Vec3& p_W) -> std::optional<Pose4> {
    if (!outside(p_W)) return std::nullopt;
    return place(node, p_W);
  };
  problem.refinement->travel = [blocked](const Pose4& a, const Pose4& b) {
    return blocked(a, b) ? std::numeric_limits<double>::infinity() : distance(a, b);
  };
  problem.cost = [configurations = problem.refinement->configurations, blocked](int i, int j) {
    const Pose4& a = configurations[i];
    const Pose4& b = configurations[j];
    return (blocked(a, b) ? 1.5 : 1.0) * distance(a, b);
  };
  problem.clusters = sets;
  problem.closed = rng.index(2) == 0;
  if (rng.index(2) == 0) problem.start = problem.clusters[0].front();
  if (rng.index(2) == 0) problem.end = problem.clusters[1].front();
  return problem;
}

TEST_F(NloptRefined, NeverLongerThanItsBaseOnRandomInstances) {
  Rng rng(7);
  auto solver = make();
  auto base = plain("gtsp_two_opt");
  int shorter = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const TourProblem problem = randomViews(rng, 6 + static_cast<int>(rng.index(10)));
    const TourResult plain_result = base->solve(problem, kBudgetS);
    const TourResult result = solver->solve(problem, kBudgetS);
    expectContract(problem, result);
    EXPECT_EQ(result.order, plain_result.order) << "trial " << trial;
    EXPECT_LE(result.cost, plain_result.cost) << "trial " << trial;
    shorter += result.cost < 0.99 * plain_result.cost;
  }
  EXPECT_GE(shorter, 10) << "refinement should shorten almost every tour by 1% or more";
}

TEST_F(NloptRefined, SameSeedSameResult) {
  Rng rng(8);
  const TourProblem problem = randomViews(rng, 12);
  const TourResult a = make("gtsp_two_opt", 5)->solve(problem, kBudgetS);
  const TourResult b = make("gtsp_two_opt", 5)->solve(problem, kBudgetS);
  ASSERT_NE(a.status, TourStatus::kInvalid) << a.message;
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.cost, b.cost);
  ASSERT_EQ(a.refined.size(), b.refined.size());
  for (std::size_t k = 0; k < a.refined.size(); ++k) {
    EXPECT_EQ(a.refined[k].p_W, b.refined[k].p_W);
    EXPECT_EQ(a.refined[k].yaw_rad, b.refined[k].yaw_rad);
  }
  EXPECT_EQ(a.message, b.message);
}

TEST_F(NloptRefined, HonoursTheBudgetWithTheBestSoFar) {
  Rng rng(9);
  TourProblem problem = randomViews(rng, 15);
  const auto place = problem.refinement->place;
  problem.refinement->place = [place](int node, const Vec3& p_W) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // a slow visibility check
    return place(node, p_W);
  };
  const TourResult base = plain("gtsp_two_opt")->solve(problem, kBudgetS);
  const auto start = std::chrono::steady_clock::now();
  const TourResult result = make()->solve(problem, 0.1);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.status, TourStatus::kTimeout) << result.message;
  EXPECT_THAT(result.message, HasSubstr("budget"));
  EXPECT_LT(elapsed_s, 0.25);  // one evaluation late at most, plus a loaded machine's jitter
  expectContract(problem, result);
  EXPECT_LE(result.cost, base.cost);
}

TEST_F(NloptRefined, WithoutRefinementDataItIsItsBase) {
  Rng rng(10);
  TourProblem problem = randomViews(rng, 10);
  problem.refinement.reset();
  const TourResult base = plain("gtsp_two_opt")->solve(problem, kBudgetS);
  const TourResult result = make()->solve(problem, kBudgetS);
  EXPECT_EQ(result.status, base.status);
  EXPECT_EQ(result.order, base.order);
  EXPECT_EQ(result.cost, base.cost);
  EXPECT_TRUE(result.refined.empty());
  EXPECT_THAT(result.message, HasSubstr("no refinement data"));
}

TEST_F(NloptRefined, BuildsTheBaseItIsGiven) {
  Rng rng(11);
  TourProblem problem = randomViews(rng, 8);  // clustered: two_opt refuses it
  const TourResult refused = make("two_opt")->solve(problem, kBudgetS);
  EXPECT_EQ(refused.status, TourStatus::kInvalid);
  EXPECT_THAT(refused.message, HasSubstr("two_opt: two_opt solves TSP"));
  problem.clusters.clear();
  expectContract(problem, make("two_opt")->solve(problem, kBudgetS));
}

TEST_F(NloptRefined, IllFormedRefinementIsInvalid) {
  TourProblem problem = boxes({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {kNowhere, kNowhere});
  problem.refinement->configurations.pop_back();
  const TourResult short_list = make()->solve(problem, kBudgetS);
  EXPECT_EQ(short_list.status, TourStatus::kInvalid);
  EXPECT_THAT(short_list.message, HasSubstr("1 entries for 2 nodes"));
  problem.refinement->configurations.push_back(Pose4{});
  problem.refinement->travel = nullptr;
  EXPECT_EQ(make()->solve(problem, kBudgetS).status, TourStatus::kInvalid);
}

}  // namespace
}  // namespace surfscout
