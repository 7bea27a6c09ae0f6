// Conformance of TourSolver plugins: the contract in interfaces/tour_solver.hpp.
// Solvers may be heuristics, so optimality is not checked here (the unit tests
// compare each solver with Held-Karp); validity, fixed ends, budgets, status,
// reported cost and determinism are. A solver that only does TSP answers a
// clustered problem with kInvalid; its GTSP cases are then skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

constexpr double kBudgetS = 10.0;

/// Uniform points in a 100 x 100 square with Euclidean costs.
TourProblem randomPoints(int n, std::uint64_t seed) {
  Rng rng(seed);
  auto points = std::make_shared<std::vector<std::pair<double, double>>>();
  for (int i = 0; i < n; ++i) points->emplace_back(rng.uniform(0, 100), rng.uniform(0, 100));
  TourProblem problem;
  problem.num_nodes = n;
  problem.cost = [points](int i, int j) {
    return std::hypot((*points)[i].first - (*points)[j].first,
                      (*points)[i].second - (*points)[j].second);
  };
  return problem;
}

/// `clusters` clusters of 1 to 4 nodes each, every cluster spatially spread.
TourProblem randomClusters(int clusters, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<int>> sets(clusters);
  int n = 0;
  for (auto& set : sets) {
    const int size = 1 + static_cast<int>(rng.index(4));
    for (int k = 0; k < size; ++k) set.push_back(n++);
  }
  TourProblem problem = randomPoints(n, seed + 1);
  problem.clusters = std::move(sets);
  return problem;
}

struct Variant {
  bool closed;
  bool fix_start;
  bool fix_end;
  std::string name() const {
    return std::string(closed ? "closed" : "open") + (fix_start ? "+start" : "") +
           (fix_end ? "+end" : "");
  }
};

std::vector<Variant> allVariants() {
  std::vector<Variant> variants;
  for (bool closed : {true, false}) {
    for (bool start : {false, true}) {
      for (bool end : {false, true}) variants.push_back({closed, start, end});
    }
  }
  return variants;
}

class TourSolverSuite : public testing::Test {
 public:
  TourSolverSuite(const Registry& registry, std::string name)
      : registry_(registry), name_(std::move(name)) {}

 protected:
  std::unique_ptr<TourSolver> make(std::uint64_t seed = 1) const {
    auto solver =
        registry_.create<TourSolver>(defaultChoice(registry_, TourSolver::kInterfaceName, name_));
    solver->setup(Rng(seed));
    return solver;
  }

  /// A valid tour, a status other than kInvalid and the exact reported cost.
  static void expectValid(const TourProblem& problem, const TourResult& result,
                          const std::string& what) {
    ASSERT_NE(result.status, TourStatus::kInvalid) << what << ": " << result.message;
    const auto error = checkTour(problem, result.order);
    ASSERT_FALSE(error) << what << ": " << *error;
    const double cost = tourCost(problem, result.order);
    EXPECT_NEAR(result.cost, cost, 1e-9 * (1 + cost)) << what << ": reported cost is not tourCost";
  }

  const Registry& registry_;
  std::string name_;
};

class ValidTourForEveryVariant : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    for (const Variant& v : allVariants()) {
      TourProblem problem = randomPoints(25, 11);
      problem.closed = v.closed;
      if (v.fix_start) problem.start = 7;
      if (v.fix_end) problem.end = 3;
      const TourResult result = solver->solve(problem, kBudgetS);
      expectValid(problem, result, v.name());
      EXPECT_NE(result.status, TourStatus::kTimeout) << v.name() << ": 25 nodes in 10 s";
    }
  }
};

class ValidClusterTourForEveryVariant : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    for (const Variant& v : allVariants()) {
      TourProblem problem = randomClusters(14, 5);
      problem.closed = v.closed;
      // Fixed nodes inside clusters of several nodes: their cluster must yield them.
      const auto multi = [&](int skip) {
        for (std::size_t c = 0; c < problem.clusters.size(); ++c) {
          if (problem.clusters[c].size() > 1 && static_cast<int>(c) != skip) {
            return static_cast<int>(c);
          }
        }
        return 0;
      };
      const int start_cluster = multi(-1);
      if (v.fix_start) problem.start = problem.clusters[start_cluster].back();
      if (v.fix_end) problem.end = problem.clusters[multi(start_cluster)].back();
      const TourResult result = solver->solve(problem, kBudgetS);
      if (result.status == TourStatus::kInvalid) {
        GTEST_SKIP() << name_ << " rejects clustered problems: " << result.message;
      }
      expectValid(problem, result, v.name());
    }
  }
};

class TinyProblems : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    for (bool closed : {true, false}) {
      TourProblem empty = randomPoints(0, 1);
      empty.closed = closed;
      const TourResult none = solver->solve(empty, kBudgetS);
      ASSERT_NE(none.status, TourStatus::kInvalid) << none.message;
      EXPECT_TRUE(none.order.empty());
      EXPECT_EQ(none.cost, 0.0);
      for (int n : {1, 2}) {
        for (int fixed = 0; fixed < 4; ++fixed) {
          TourProblem problem = randomPoints(n, 2);
          problem.closed = closed;
          if (fixed & 1) problem.start = n - 1;
          if (fixed & 2) problem.end = 0;
          const std::string what = std::to_string(n) + " nodes, " +
                                   Variant{closed, bool(fixed & 1), bool(fixed & 2)}.name();
          expectValid(problem, solver->solve(problem, kBudgetS), what);
        }
      }
    }
  }
};

class TinyBudgetStillGivesAValidTour : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    for (const Variant& v : {Variant{true, false, false}, Variant{false, true, true}}) {
      TourProblem problem = randomPoints(300, 3);
      problem.closed = v.closed;
      if (v.fix_start) problem.start = 10;
      if (v.fix_end) problem.end = 20;
      const TourResult result = solver->solve(problem, 1e-6);
      expectValid(problem, result, v.name());
      EXPECT_TRUE(result.status == TourStatus::kTimeout || result.status == TourStatus::kSolved)
          << v.name() << ": " << toString(result.status);
    }
  }
};

class SameSeedSameTour : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    TourProblem problem = randomPoints(80, 4);
    problem.closed = true;
    const TourResult a = make(42)->solve(problem, kBudgetS);
    const TourResult b = make(42)->solve(problem, kBudgetS);
    ASSERT_EQ(a.status, TourStatus::kSolved) << a.message;
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.cost, b.cost);
  }
};

class AsymmetricCostsAreReportedExactly : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    Rng rng(9);
    auto matrix = std::make_shared<std::vector<double>>();
    const int n = 20;
    for (int k = 0; k < n * n; ++k) matrix->push_back(rng.uniform(1, 50));
    auto solver = make();
    for (const Variant& v : {Variant{true, false, false}, Variant{false, true, false}}) {
      TourProblem problem;
      problem.num_nodes = n;
      problem.cost = [matrix, n](int i, int j) { return (*matrix)[i * n + j]; };
      problem.closed = v.closed;
      if (v.fix_start) problem.start = 4;
      expectValid(problem, solver->solve(problem, kBudgetS), v.name());
    }
  }
};

/// A cost to compare with: the greedy tour from the start (or node 0).
double nearestNeighbourCost(const TourProblem& problem) {
  std::vector<int> order{problem.start.value_or(0)};
  std::vector<bool> used(problem.num_nodes, false);
  used[order[0]] = true;
  while (static_cast<int>(order.size()) < problem.num_nodes) {
    int best = -1;
    for (int v = 0; v < problem.num_nodes; ++v) {
      if (!used[v] &&
          (best < 0 || problem.cost(order.back(), v) < problem.cost(order.back(), best))) {
        best = v;
      }
    }
    used[best] = true;
    order.push_back(best);
  }
  return tourCost(problem, order);
}

class NeverWorseThanNearestNeighbour : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    for (const Variant& v : {Variant{true, false, false}, Variant{false, true, false}}) {
      TourProblem problem = randomPoints(100, 6);
      problem.closed = v.closed;
      if (v.fix_start) problem.start = 0;
      const TourResult result = solver->solve(problem, kBudgetS);
      expectValid(problem, result, v.name());
      EXPECT_LE(result.cost, nearestNeighbourCost(problem) + 1e-9) << v.name();
    }
  }
};

/// Each ill-formed problem is kInvalid with a message saying what is wrong
/// (an empty `says`: any message).
class InvalidProblemsAreReported : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    TourProblem out_of_range = randomPoints(5, 7);
    out_of_range.start = 5;
    TourProblem overlapping = randomPoints(5, 7);
    overlapping.clusters = {{0, 1}, {1, 2, 3, 4}};
    TourProblem uncovered = randomPoints(5, 7);
    uncovered.clusters = {{0, 1}, {2, 3}};
    TourProblem repeated = randomPoints(6, 7);
    repeated.initial_order = {0, 1, 2, 3, 4, 4};
    TourProblem wrong_start = randomPoints(6, 7);
    wrong_start.start = 5;
    wrong_start.initial_order = {0, 1, 2, 3, 4, 5};
    const std::vector<std::pair<const TourProblem*, std::string>> cases = {
        {&out_of_range, ""},
        {&overlapping, ""},
        {&uncovered, ""},
        {&repeated, "initial_order"},
        {&wrong_start, "initial_order"}};
    for (const auto& [problem, says] : cases) {
      const TourResult result = solver->solve(*problem, kBudgetS);
      EXPECT_EQ(result.status, TourStatus::kInvalid);
      EXPECT_FALSE(result.message.empty());
      EXPECT_NE(result.message.find(says), std::string::npos) << result.message;
    }
  }
};

/// The contract of initial_order: the result never costs more, whatever the
/// budget. From a tour far better than a construction, with no budget left, a
/// solver that ignored it would return a worse one.
class WarmStartIsNeverBeaten : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver = make();
    std::vector<std::pair<std::string, TourProblem>> cases;
    for (const Variant& v : allVariants()) {
      TourProblem points = randomPoints(300, 13);
      TourProblem clustered = randomClusters(60, 8);
      for (TourProblem* problem : {&points, &clustered}) {
        problem->closed = v.closed;
        const bool tsp = problem->clusters.empty();
        if (v.fix_start) problem->start = tsp ? 10 : problem->clusters[0].front();
        if (v.fix_end) problem->end = tsp ? 20 : problem->clusters[1].front();
      }
      cases.emplace_back(v.name(), std::move(points));
      cases.emplace_back("clusters, " + v.name(), std::move(clustered));
    }
    for (auto& [name, problem] : cases) {
      const TourResult good = solver->solve(problem, kBudgetS);
      // A TSP-only solver's refusal is ValidClusterTourForEveryVariant's to report.
      if (!problem.clusters.empty() && good.status == TourStatus::kInvalid) continue;
      expectValid(problem, good, name);
      problem.initial_order = good.order;
      for (double budget_s : {0.0, kBudgetS}) {
        const std::string what = name + ", budget " + std::to_string(budget_s) + " s";
        const TourResult result = solver->solve(problem, budget_s);
        expectValid(problem, result, what);
        // Kicks may drift along plateaus by improvementTolerance each.
        EXPECT_LE(result.cost, good.cost + 1e-7 * (1 + good.cost)) << what;
      }
    }
  }
};

class LifecycleIsEnforced : public TourSolverSuite {
 public:
  using TourSolverSuite::TourSolverSuite;
  void TestBody() override {
    auto solver =
        registry_.create<TourSolver>(defaultChoice(registry_, TourSolver::kInterfaceName, name_));
    EXPECT_THROW(solver->solve(randomPoints(5, 1), kBudgetS), LifecycleError);
    solver->setup(Rng(1));
    EXPECT_THROW(solver->setup(Rng(1)), LifecycleError);
  }
};

template <class T>
void add(const Registry& registry, const std::string& name, const char* test) {
  const std::string suite = "TourSolverConformance/" + name;
  testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                        [&registry, name]() -> testing::Test* { return new T(registry, name); });
}

}  // namespace

void registerTourSolverSuite(const Registry& registry, const PluginInfo& info) {
  add<ValidTourForEveryVariant>(registry, info.name, "ValidTourForEveryVariant");
  add<ValidClusterTourForEveryVariant>(registry, info.name, "ValidClusterTourForEveryVariant");
  add<TinyProblems>(registry, info.name, "TinyProblems");
  add<TinyBudgetStillGivesAValidTour>(registry, info.name, "TinyBudgetStillGivesAValidTour");
  add<SameSeedSameTour>(registry, info.name, "SameSeedSameTour");
  add<AsymmetricCostsAreReportedExactly>(registry, info.name, "AsymmetricCostsAreReportedExactly");
  add<NeverWorseThanNearestNeighbour>(registry, info.name, "NeverWorseThanNearestNeighbour");
  add<InvalidProblemsAreReported>(registry, info.name, "InvalidProblemsAreReported");
  add<WarmStartIsNeverBeaten>(registry, info.name, "WarmStartIsNeverBeaten");
  add<LifecycleIsEnforced>(registry, info.name, "LifecycleIsEnforced");
}

}  // namespace surfscout::conformance
