// The two tour solver plugins, loaded as the run loop loads them: quality
// against Held-Karp and known optima, and what they add to the conformance
// suite (TSP-only rejection, kTimeout, repeated solves).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/sdk/tsplib.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

constexpr double kBudgetS = 10.0;

class TourSolvers : public testing::Test {
 protected:
  void SetUp() override {
    for (const char* library : {"libsurfscout_two_opt.so", "libsurfscout_gtsp_two_opt.so"}) {
      const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / library;
      ASSERT_TRUE(host_.loadLibrary(path))
          << path << ": " << (host_.errors().empty() ? "" : host_.errors().back().reason);
    }
  }

  std::unique_ptr<TourSolver> make(const std::string& name, std::uint64_t seed = 1,
                                   long long max_restarts = -1) {
    PluginChoice choice = defaultChoice(host_.registry(), TourSolver::kInterfaceName, name);
    if (max_restarts >= 0) {
      auto params = std::make_shared<ParamSet>(*choice.params);
      params->values.at("max_restarts") = max_restarts;
      choice.params = params;
    }
    auto solver = host_.registry().create<TourSolver>(choice);
    solver->setup(Rng(seed));
    return solver;
  }

  PluginHost host_;
};

TourProblem euclidean(std::vector<std::pair<double, double>> points) {
  TourProblem problem;
  problem.num_nodes = static_cast<int>(points.size());
  problem.cost = [points = std::move(points)](int i, int j) {
    return std::hypot(points[i].first - points[j].first, points[i].second - points[j].second);
  };
  return problem;
}

/// n points on the unit circle with shuffled ids (n coprime with 7).
TourProblem circle(int n) {
  std::vector<std::pair<double, double>> points;
  for (int k = 0; k < n; ++k) {
    const double angle = 2 * std::numbers::pi * ((k * 7) % n) / n;
    points.emplace_back(std::cos(angle), std::sin(angle));
  }
  return euclidean(points);
}

/// Random points, random clusters (or none), a random variant; asymmetric
/// costs add a random detour in [0, 40] to each directed edge.
TourProblem randomProblem(Rng& rng, int clusters, bool gtsp, bool asymmetric = false) {
  std::vector<std::pair<double, double>> points;
  std::vector<std::vector<int>> sets(clusters);
  for (auto& set : sets) {
    const int size = gtsp ? 1 + static_cast<int>(rng.index(4)) : 1;
    for (int k = 0; k < size; ++k) {
      set.push_back(static_cast<int>(points.size()));
      points.emplace_back(rng.uniform(0, 100), rng.uniform(0, 100));
    }
  }
  TourProblem problem = euclidean(points);
  if (asymmetric) {
    const int n = problem.num_nodes;
    auto detour = std::make_shared<std::vector<double>>();
    for (int k = 0; k < n * n; ++k) detour->push_back(rng.uniform(0, 40));
    problem.cost = [base = problem.cost, detour, n](int i, int j) {
      return base(i, j) + (*detour)[i * n + j];
    };
  }
  if (gtsp) problem.clusters = sets;
  problem.closed = rng.index(2) == 0;
  if (rng.index(2) == 0) problem.start = sets[0].back();
  if (rng.index(2) == 0) problem.end = sets[1].front();
  return problem;
}

void expectNearExact(TourSolver& solver, const TourProblem& problem, int trial) {
  const TourResult exact = solveExactly(problem);
  const TourResult result = solver.solve(problem, kBudgetS);
  ASSERT_NE(result.status, TourStatus::kInvalid) << result.message;
  ASSERT_FALSE(checkTour(problem, result.order)) << *checkTour(problem, result.order);
  EXPECT_LE(result.cost, 1.01 * exact.cost + 1e-9) << "trial " << trial;
}

TEST_F(TourSolvers, GtspTwoOptIsWithinOnePercentOfHeldKarp) {
  auto solver = make("gtsp_two_opt");
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const int clusters = 4 + static_cast<int>(rng.index(7));
    expectNearExact(*solver, randomProblem(rng, clusters, true, trial % 2 == 1), trial);
  }
}

TEST_F(TourSolvers, BothAreWithinOnePercentOfHeldKarpOnTsp) {
  Rng rng(22);
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    auto solver = make(name);
    for (int trial = 0; trial < 20; ++trial) {
      const int nodes = 4 + static_cast<int>(rng.index(9));
      expectNearExact(*solver, randomProblem(rng, nodes, false, trial % 2 == 1), trial);
    }
  }
}

TEST_F(TourSolvers, BothFindThePolygonOnACircle) {
  const int n = 40;
  const double side = 2 * std::sin(std::numbers::pi / n);
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    auto solver = make(name);
    TourProblem problem = circle(n);
    problem.closed = true;
    const TourResult closed = solver->solve(problem, kBudgetS);
    EXPECT_EQ(closed.status, TourStatus::kSolved) << closed.message;
    EXPECT_NEAR(closed.cost, n * side, 1e-9) << name;
    // Every edge is at least a side long: n - 1 sides is optimal for a path.
    problem.closed = false;
    EXPECT_NEAR(solver->solve(problem, kBudgetS).cost, (n - 1) * side, 1e-9) << name;
  }
}

TEST_F(TourSolvers, TwoOptRejectsClusters) {
  TourProblem problem = circle(6);
  problem.clusters = {{0, 1}, {2}, {3}, {4, 5}};
  const TourResult result = make("two_opt")->solve(problem, kBudgetS);
  EXPECT_EQ(result.status, TourStatus::kInvalid);
  EXPECT_THAT(result.message, HasSubstr("use gtsp_two_opt for clusters"));
  problem.clusters = {{0}, {1}, {2}, {3}, {4}, {5}};
  EXPECT_EQ(make("two_opt")->solve(problem, kBudgetS).status, TourStatus::kSolved)
      << "singleton clusters are a TSP";
}

TEST_F(TourSolvers, SmallProblemsAreSolvedOptimally) {
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    TourProblem problem = circle(4);
    problem.closed = true;
    const TourResult result = make(name)->solve(problem, kBudgetS);
    EXPECT_EQ(result.status, TourStatus::kOptimal) << name;
    EXPECT_NEAR(result.cost, 4 * std::sqrt(2.0), 1e-12) << name;
  }
}

TEST_F(TourSolvers, TinyBudgetTimesOutWithTheConstructedTour) {
  Rng rng(5);
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    TourProblem problem = randomProblem(rng, 300, false);
    const TourResult result = make(name)->solve(problem, 1e-6);
    EXPECT_EQ(result.status, TourStatus::kTimeout) << name;
    EXPECT_THAT(result.message, HasSubstr("budget")) << name;
    EXPECT_FALSE(checkTour(problem, result.order)) << name;
  }
}

TEST_F(TourSolvers, RepeatedSolvesGiveTheSameTourAndRestartsHelp) {
  Rng rng(6);
  TourProblem problem = randomProblem(rng, 60, false);
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    auto solver = make(name, 3);
    const TourResult first = solver->solve(problem, kBudgetS);
    EXPECT_EQ(solver->solve(problem, kBudgetS).order, first.order) << name;
    const TourResult descent_only = make(name, 3, 0)->solve(problem, kBudgetS);
    EXPECT_EQ(descent_only.status, TourStatus::kSolved) << name;
    EXPECT_LE(first.cost, descent_only.cost) << name;
  }
}

const std::filesystem::path kGtspLib = std::filesystem::path(SURFSCOUT_SHARED_DIR) / "gtsplib";

TEST_F(TourSolvers, GtspTwoOptIsWithinTwoPercentOnGtspLib) {
  if (!std::filesystem::exists(kGtspLib)) {
    GTEST_SKIP() << kGtspLib << " is absent (the shared GTSP-LIB instances)";
  }
  for (const char* file : {"39rat195.gtsp", "107si535.gtsp"}) {
    const TsplibInstance instance = readTsplib(kGtspLib / file);
    const TourResult result = make("gtsp_two_opt")->solve(instance.problem, kBudgetS);
    ASSERT_EQ(result.status, TourStatus::kSolved) << result.message;
    ASSERT_FALSE(checkTour(instance.problem, result.order));
    EXPECT_GE(result.cost, *instance.reported_optimum) << file << ": below the optimum";
    EXPECT_LE(result.cost, 1.02 * *instance.reported_optimum) << file;
  }
}

}  // namespace
}  // namespace surfscout
