// Tour utilities: cost, validity, Held-Karp (against hand-made optima and brute
// force) and the TSPLIB / GTSP-LIB reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"
#include "surfscout/sdk/tsplib.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

using Points = std::vector<std::pair<double, double>>;

TourProblem euclidean(Points points) {
  TourProblem problem;
  problem.num_nodes = static_cast<int>(points.size());
  problem.cost = [points = std::move(points)](int i, int j) {
    return std::hypot(points[i].first - points[j].first, points[i].second - points[j].second);
  };
  return problem;
}

Points circle(int n) {
  Points points;
  for (int k = 0; k < n; ++k) {
    // Shuffled ids (7 is coprime with every n used), so the optimum is not the
    // identity order.
    const double angle = 2 * std::numbers::pi * ((k * 7) % n) / n;
    points.emplace_back(std::cos(angle), std::sin(angle));
  }
  return points;
}

double polygonPerimeter(int n) { return 2 * n * std::sin(std::numbers::pi / n); }

TEST(TourCost, SumsTheEdgesAndClosesOnlyClosedTours) {
  TourProblem problem = euclidean({{0, 0}, {3, 0}, {3, 4}});
  EXPECT_DOUBLE_EQ(tourCost(problem, {0, 1, 2}), 7.0);
  problem.closed = true;
  EXPECT_DOUBLE_EQ(tourCost(problem, {0, 1, 2}), 12.0);
  EXPECT_DOUBLE_EQ(tourCost(problem, {2}), 0.0);
  EXPECT_DOUBLE_EQ(tourCost(problem, {}), 0.0);
}

TEST(CheckProblem, NamesWhatIsWrong) {
  TourProblem problem = euclidean({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  EXPECT_FALSE(checkProblem(problem));
  problem.start = 4;
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("start = 4"));
  problem.start.reset();
  problem.clusters = {{0, 1}, {1, 2, 3}};
  EXPECT_THAT(checkProblem(problem).value_or(""),
              HasSubstr("node 1 is in cluster 0 and in cluster 1"));
  problem.clusters = {{0, 1}, {2}};
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("node 3 is in no cluster"));
  problem.clusters = {{0, 1}, {2, 3}, {}};
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("cluster 2 is empty"));
  problem.clusters = {{0, 1}, {2, 7}};
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("names node 7"));
  problem.clusters = {{0, 1}, {2, 3}};
  problem.start = 0;
  problem.end = 1;
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("both in cluster 0"));
  problem.end = 0;
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("start and end are both node 0"));
  problem.clusters = {{0, 1, 2, 3}};
  EXPECT_FALSE(checkProblem(problem)) << "one cluster: start == end is the one-node tour";
  TourProblem no_cost;
  no_cost.num_nodes = 2;
  EXPECT_THAT(checkProblem(no_cost).value_or(""), HasSubstr("no cost function"));
}

TEST(CheckProblem, AnInitialOrderMustBeATourOfTheProblem) {
  TourProblem problem = euclidean({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  problem.initial_order = {3, 1, 0, 2};
  EXPECT_FALSE(checkProblem(problem));
  problem.initial_order = {3, 1, 0};
  EXPECT_THAT(checkProblem(problem).value_or(""),
              HasSubstr("initial_order: node 2 is visited 0 times"));
  problem.initial_order = {3, 1, 0, 2};
  problem.end = 3;
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("initial_order: the tour ends at"));
  problem.end.reset();
  problem.clusters = {{0, 1}, {2, 3}};
  problem.initial_order = {1, 3};
  EXPECT_FALSE(checkProblem(problem));
  problem.initial_order = {1, 0};
  EXPECT_THAT(checkProblem(problem).value_or(""), HasSubstr("cluster 0 is visited 2 times"));
}

TEST(CheckTour, AcceptsValidToursAndNamesTheViolation) {
  TourProblem problem = euclidean({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  EXPECT_FALSE(checkTour(problem, {2, 0, 3, 1}));
  EXPECT_THAT(checkTour(problem, {0, 1, 2}).value_or(""), HasSubstr("node 3 is visited 0 times"));
  EXPECT_THAT(checkTour(problem, {0, 1, 2, 2, 3}).value_or(""),
              HasSubstr("node 2 is visited 2 times"));
  EXPECT_THAT(checkTour(problem, {0, 1, 2, 4}).value_or(""), HasSubstr("order[3] = 4"));
  problem.start = 1;
  problem.end = 3;
  EXPECT_FALSE(checkTour(problem, {1, 0, 2, 3}));
  EXPECT_THAT(checkTour(problem, {0, 1, 2, 3}).value_or(""), HasSubstr("fixed start 1"));
  EXPECT_THAT(checkTour(problem, {1, 3, 2, 0}).value_or(""), HasSubstr("fixed end 3"));
  problem.start.reset();
  problem.end.reset();
  problem.clusters = {{0, 1}, {2}, {3}};
  EXPECT_FALSE(checkTour(problem, {3, 1, 2}));
  EXPECT_THAT(checkTour(problem, {0, 1, 2, 3}).value_or(""),
              HasSubstr("cluster 0 is visited 2 times"));
  EXPECT_THAT(checkTour(problem, {0, 3}).value_or(""), HasSubstr("cluster 1 is visited 0 times"));
  problem.clusters = {{0, 1}, {1, 2, 3}};
  EXPECT_THAT(checkTour(problem, {0, 2}).value_or(""), HasSubstr("invalid problem"));
  TourProblem empty;
  EXPECT_FALSE(checkTour(empty, {}));
}

TEST(SolveExactly, ClosedTourOnACircleIsThePolygon) {
  for (int n : {3, 5, 8, 11}) {
    TourProblem problem = euclidean(circle(n));
    problem.closed = true;
    const TourResult result = solveExactly(problem);
    ASSERT_EQ(result.status, TourStatus::kOptimal);
    EXPECT_FALSE(checkTour(problem, result.order));
    EXPECT_NEAR(result.cost, polygonPerimeter(n), 1e-9) << n << " points";
  }
}

TEST(SolveExactly, OpenPathsOnALineHonourFixedEnds) {
  // Points at x = 0, 4, 1, 3, 2: the path from 0 to 4 has length 4.
  TourProblem problem = euclidean({{0, 0}, {4, 0}, {1, 0}, {3, 0}, {2, 0}});
  TourResult free_ends = solveExactly(problem);
  EXPECT_NEAR(free_ends.cost, 4.0, 1e-12);
  problem.start = 4;  // from the middle: 2 to one end, then 4 back across
  TourResult from_middle = solveExactly(problem);
  EXPECT_NEAR(from_middle.cost, 6.0, 1e-12);
  EXPECT_EQ(from_middle.order.front(), 4);
  problem.end = 2;  // from x = 2 to x = 1: 2 -> 3 -> 4 -> 0 -> 1 = 1 + 1 + 4 + 1
  TourResult both = solveExactly(problem);
  EXPECT_NEAR(both.cost, 7.0, 1e-12);
  EXPECT_FALSE(checkTour(problem, both.order));
  problem.closed = true;  // closing 1 -> 2 adds 1
  EXPECT_NEAR(solveExactly(problem).cost, 8.0, 1e-12);
  problem.start.reset();  // closed, last before the return is x = 1: the polygon 8
  TourResult end_only = solveExactly(problem);
  EXPECT_NEAR(end_only.cost, 8.0, 1e-12);
  EXPECT_EQ(end_only.order.back(), 2);
}

TEST(SolveExactly, GtspPicksTheCheapNodeOfEachCluster) {
  // Clusters {A, A'}, {B, B'}, {C, C'}, {D, D'}: the selection on the x axis
  // (0, 1, 2, 3) costs 6 closed; any far node makes the tour at least 14.
  TourProblem problem =
      euclidean({{0, 0}, {10, 0}, {1, 0}, {5, 5}, {2, 0}, {0, 9}, {3, 0}, {20, 20}});
  problem.clusters = {{1, 0}, {3, 2}, {5, 4}, {7, 6}};
  problem.closed = true;
  const TourResult result = solveExactly(problem);
  ASSERT_EQ(result.status, TourStatus::kOptimal);
  EXPECT_FALSE(checkTour(problem, result.order));
  EXPECT_NEAR(result.cost, 6.0, 1e-12);
  // Forcing the far node of cluster 0 as the start: 10 -> 3 -> 0 ... best is
  // 10,0 -> 3,0 -> 2,0 -> 1,0 -> back = 7 + 1 + 1 + 9 = 18.
  problem.start = 1;
  EXPECT_NEAR(solveExactly(problem).cost, 18.0, 1e-12);
}

/// Brute force over every order and every node choice.
double bruteForce(const TourProblem& problem) {
  std::vector<std::vector<int>> clusters = problem.clusters;
  if (clusters.empty()) {
    for (int v = 0; v < problem.num_nodes; ++v) clusters.push_back({v});
  }
  std::vector<int> perm(clusters.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = static_cast<int>(k);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<std::size_t> pick(perm.size(), 0);
    while (true) {
      std::vector<int> order;
      for (std::size_t k = 0; k < perm.size(); ++k) order.push_back(clusters[perm[k]][pick[k]]);
      if (!checkTour(problem, order)) best = std::min(best, tourCost(problem, order));
      std::size_t k = 0;
      while (k < pick.size() && ++pick[k] == clusters[perm[k]].size()) pick[k++] = 0;
      if (k == pick.size()) break;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(SolveExactly, MatchesBruteForceOnEveryVariant) {
  Rng rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const int clusters = 2 + static_cast<int>(rng.index(5));
    const bool gtsp = trial % 2 == 1;
    Points points;
    std::vector<std::vector<int>> sets(clusters);
    for (int c = 0; c < clusters; ++c) {
      const int size = gtsp ? 1 + static_cast<int>(rng.index(3)) : 1;
      for (int k = 0; k < size; ++k) {
        sets[c].push_back(static_cast<int>(points.size()));
        points.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10));
      }
    }
    TourProblem problem = euclidean(points);
    if (gtsp) problem.clusters = sets;
    problem.closed = rng.index(2) == 0;
    if (rng.index(2) == 0) problem.start = sets[0].back();
    if (rng.index(2) == 0) problem.end = sets[clusters - 1].front();
    const TourResult result = solveExactly(problem);
    ASSERT_EQ(result.status, TourStatus::kOptimal) << result.message;
    ASSERT_FALSE(checkTour(problem, result.order)) << *checkTour(problem, result.order);
    EXPECT_NEAR(result.cost, bruteForce(problem), 1e-9) << "trial " << trial;
  }
}

TEST(SolveExactly, RejectsTooManyClustersAndReportsInvalidProblems) {
  TourProblem big = euclidean(circle(kMaxExactClusters + 1));
  EXPECT_THROW(solveExactly(big), std::invalid_argument);
  TourProblem bad = euclidean(circle(4));
  bad.end = 9;
  const TourResult result = solveExactly(bad);
  EXPECT_EQ(result.status, TourStatus::kInvalid);
  EXPECT_THAT(result.message, HasSubstr("end = 9"));
  TourProblem empty;
  EXPECT_EQ(solveExactly(empty).status, TourStatus::kOptimal);
}

class TsplibReader : public testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    // ctest runs each test in its own process, in parallel: keep their files apart.
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    std::string unique = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
    std::replace(unique.begin(), unique.end(), '/', '_');
    const auto path = std::filesystem::path(testing::TempDir()) / unique;
    std::ofstream(path) << text;
    return path;
  }

  /// The message readTsplib throws for `text`.
  std::string error(const std::string& text) {
    const auto path = write("bad.tsp", text);
    try {
      readTsplib(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(TsplibReader, Euc2dRoundsToTheNearestInteger) {
  const auto path = write("round.tsp",
                          "NAME: round\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                          "NODE_COORD_SECTION\n1 0 0\n2 1 1\n4 0 2.5\n3 1.5 1.5\nEOF\n");
  const TsplibInstance instance = readTsplib(path);
  EXPECT_EQ(instance.name, "round");
  ASSERT_EQ(instance.problem.num_nodes, 4);
  EXPECT_TRUE(instance.problem.closed);
  EXPECT_TRUE(instance.problem.clusters.empty());
  EXPECT_EQ(instance.problem.cost(0, 1), 1.0);  // sqrt(2) = 1.41
  EXPECT_EQ(instance.problem.cost(0, 2), 2.0);  // 2.12
  EXPECT_EQ(instance.problem.cost(0, 3), 3.0);  // 2.5 rounds up
  EXPECT_EQ(instance.problem.cost(3, 0), 3.0);
  EXPECT_FALSE(instance.reported_optimum);
}

struct MatrixCase {
  const char* format;
  const char* data;
};

class TsplibMatrixFormats : public TsplibReader, public testing::WithParamInterface<MatrixCase> {};

// Every format encodes the symmetric matrix with w(i, j) = 10 i + 10 j (1-based).
TEST_P(TsplibMatrixFormats, ReadsTheSymmetricMatrix) {
  const auto path = write("m.tsp", std::string("TYPE: TSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: "
                                               "EXPLICIT\nEDGE_WEIGHT_FORMAT: ") +
                                       GetParam().format + "\nEDGE_WEIGHT_SECTION\n" +
                                       GetParam().data + "\nEOF\n");
  const TsplibInstance instance = readTsplib(path);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double expected = i == j ? 0 : 10 * (i + 1) + 10 * (j + 1);
      EXPECT_EQ(instance.problem.cost(i, j), expected) << GetParam().format << " " << i << "," << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, TsplibMatrixFormats,
                         testing::Values(MatrixCase{"FULL_MATRIX", "0 30 40\n30 0 50\n40 50 0"},
                                         MatrixCase{"UPPER_ROW", "30 40\n50"},
                                         MatrixCase{"LOWER_ROW", "30\n40 50"},
                                         MatrixCase{"UPPER_DIAG_ROW", "0 30 40 0\n50 0"},
                                         MatrixCase{"LOWER_DIAG_ROW", "0\n30 0\n40 50 0"}),
                         [](const auto& info) { return std::string(info.param.format); });

TEST_F(TsplibReader, ReadsGtspSetsAndTheOptimumKey) {
  const auto path = write("sets.gtsp",
                          "NAME : tiny\nTYPE : GTSP (hand-made)\nCOMMENT : a\nCOMMENT : b\n"
                          "DIMENSION : 4\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                          "OPTIMUM : 12\nNODE_COORD_SECTION\n1 0 0\n2 1 0\n3 5 0\n4 6 0\n"
                          "DISPLAY_DATA_SECTION\n1 0 0\n2 1 0\n3 5 0\n4 6 0\n"
                          "GTSP_SET_SECTION\n2 3\n 4 -1\n1 2 1 -1\nEOF\n");
  const TsplibInstance instance = readTsplib(path);
  EXPECT_EQ(instance.problem.clusters, (std::vector<std::vector<int>>{{1, 0}, {2, 3}}));
  ASSERT_TRUE(instance.reported_optimum);
  EXPECT_EQ(*instance.reported_optimum, 12.0);
}

TEST_F(TsplibReader, MalformedFilesNameTheLineAndTheRule) {
  const std::string head = "TYPE: TSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EUC_2D\n";
  EXPECT_THAT(error("TYPE: TSP\nEDGE_WEIGHT_TYPE: GEO\n"),
              HasSubstr("bad.tsp:2: EDGE_WEIGHT_TYPE GEO is not supported"));
  EXPECT_THAT(error("TYPE: ATSP\n"), HasSubstr(":1: TYPE ATSP is not supported"));
  EXPECT_THAT(error(head + "NODE_COORD_SECTION\n1 0 0\n2 x 1\n"),
              HasSubstr(":6: 'x' in NODE_COORD_SECTION is not a number"));
  EXPECT_THAT(error(head + "NODE_COORD_SECTION\n1 0 0\n"), HasSubstr("ends before"));
  EXPECT_THAT(error(head + "NODE_COORD_SECTION\n1 0 0\n3 1 1\n"),
              HasSubstr(":6: '3' in NODE_COORD_SECTION is not a node id in [1, 2]"));
  EXPECT_THAT(error(head + "NODE_COORD_SECTION\n1 0 0\n1 1 1\n"),
              HasSubstr(":6: node 1 given twice"));
  EXPECT_THAT(error(head + "NODE_COORD_SECTION\n1 0 0\n2 1 1 7\n"),
              HasSubstr(":6: unexpected text after the NODE_COORD_SECTION data"));
  EXPECT_THAT(error(head + "DIMENSION: 3\n"), HasSubstr(":4: DIMENSION given twice"));
  EXPECT_THAT(error(head + "SHAPE: round\n"), HasSubstr(":4: unknown keyword 'SHAPE'"));
  EXPECT_THAT(error(head), HasSubstr("no NODE_COORD_SECTION"));
  EXPECT_THAT(error("TYPE: TSP\nNODE_COORD_SECTION\n"),
              HasSubstr(":2: NODE_COORD_SECTION before DIMENSION"));
  EXPECT_THAT(error("DIMENSION: 0\n"),
              HasSubstr(":1: DIMENSION = '0': expected an integer in [1, 20000]"));
  // Refused before the n^2 matrix is allocated, not by std::bad_alloc.
  EXPECT_THAT(error("DIMENSION: 2000000000\n"),
              HasSubstr(":1: DIMENSION = '2000000000': expected an integer in [1, 20000]"));
  EXPECT_THAT(error("DIMENSION: 99999999999\n"),
              HasSubstr(":1: DIMENSION = '99999999999': expected an integer in [1, 20000]"));
  EXPECT_THAT(
      error("TYPE: TSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_SECTION\n1\n"),
      HasSubstr(":4: EDGE_WEIGHT_SECTION needs EDGE_WEIGHT_FORMAT"));
  EXPECT_THAT(error("DIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\n"
                    "EDGE_WEIGHT_SECTION\n-3\n"),
              HasSubstr(":5: weight"));
  const std::string gtsp =
      "TYPE: GTSP\nDIMENSION: 2\nGTSP_SETS: 2\nEDGE_WEIGHT_TYPE: EUC_2D\n"
      "NODE_COORD_SECTION\n1 0 0\n2 1 1\nGTSP_SET_SECTION\n";
  EXPECT_THAT(error(gtsp + "1 1 -1\n1 2 -1\n"), HasSubstr(":10: set 1 given twice"));
  EXPECT_THAT(error(gtsp + "1 1 -1\n2 1 -1\n"),
              HasSubstr(":8: node 1 is in set 1 and in set 2 (sets must be disjoint)"));
  EXPECT_THAT(error(gtsp + "1 1 -1\n2 3 -1\n"), HasSubstr(":10: '3' in GTSP_SET_SECTION"));
  EXPECT_THAT(error(gtsp + "1 1 -1\n2 2\n"), HasSubstr("ends before a node id or the -1"));
  EXPECT_THAT(error("TYPE: GTSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EUC_2D\n"
                    "NODE_COORD_SECTION\n1 0 0\n2 1 1\n"),
              HasSubstr("TYPE GTSP without GTSP_SETS"));
}

// Headers as GTSP-LIB instances are distributed (GLNS.jl's say TYPE: TSP or
// AGTSP with GTSP_SETS; spaces around ':' vary; a trailing EOF or none).
TEST_F(TsplibReader, ReadsThePublishedVariantsOfTheFormat) {
  const std::string body =
      "DIMENSION: 4\nGTSP_SETS: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: "
      "FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1 5 6\n1 0 4 5\n5 4 0 1\n6 5 1 0\n"
      "GTSP_SET_SECTION:\n1 1 2 -1\n2 3 4 -1\n";
  for (const std::string type : {"TYPE: TSP", "TYPE : GTSP", "TYPE:AGTSP", "TYPE: TSP (GTSP)"}) {
    for (const std::string end : {"EOF\n", ""}) {
      const auto path = write("variant.gtsp", "NAME: 4x\n" + type + "\nCOMMENT: x\n" + body + end);
      const TsplibInstance instance = readTsplib(path);
      EXPECT_EQ(instance.problem.clusters.size(), 2u) << type;
      EXPECT_EQ(instance.problem.cost(0, 3), 6.0) << type;
    }
  }
  EXPECT_THAT(
      error("NAME: a\nTYPE: AGTSP\nDIMENSION: 2\nGTSP_SETS: 2\nEDGE_WEIGHT_TYPE: "
            "EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1\n2 0\n"
            "GTSP_SET_SECTION\n1 1 -1\n2 2 -1\n"),
      HasSubstr("from node 1 to 2 is 1 and back 2: asymmetric instances are not supported"));
}

TEST_F(TsplibReader, AnInstanceOverTheMemoryBudgetIsRefusedAtItsDimension) {
  ::setenv(kMemoryBudgetVariable, "1", 1);  // 1 MiB: 2 x 300^2 doubles are 1.4 MiB
  const std::string message = error("TYPE: TSP\nDIMENSION: 300\n");
  ::unsetenv(kMemoryBudgetVariable);
  EXPECT_THAT(message, HasSubstr("bad.tsp:2: DIMENSION 300 would need about 1.37 MiB"));
  EXPECT_THAT(message, HasSubstr("more than the memory budget of 1 MiB"));
}

TEST_F(TsplibReader, ADeviceIsReadOnlyUpToALimit) {
  try {
    readTsplib("/dev/zero");
    ADD_FAILURE() << "no error";
  } catch (const TsplibError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/zero: goes on past the limit of 256 MiB"));
  }
}

TEST_F(TsplibReader, UnreadableFileIsAnError) {
  try {
    readTsplib("/nonexistent/file.tsp");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/file.tsp: file does not exist"));
  }
}

const std::filesystem::path kGtspLib = std::filesystem::path(SURFSCOUT_SHARED_DIR) / "gtsplib";

TEST(GtspLib, Reads39rat195) {
  if (!std::filesystem::exists(kGtspLib / "39rat195.gtsp")) {
    GTEST_SKIP() << kGtspLib << " is absent (the shared GTSP-LIB instances)";
  }
  const TsplibInstance instance = readTsplib(kGtspLib / "39rat195.gtsp");
  EXPECT_EQ(instance.name, "39rat195");
  EXPECT_EQ(instance.problem.num_nodes, 195);
  EXPECT_EQ(instance.problem.clusters.size(), 39u);
  EXPECT_EQ(instance.problem.clusters[0], (std::vector<int>{181, 193, 194}));
  ASSERT_TRUE(instance.reported_optimum);
  EXPECT_EQ(*instance.reported_optimum, 854.0);
  // Nodes 1 (3, 12) and 2 (17, 12): 14 exactly.
  EXPECT_EQ(instance.problem.cost(0, 1), 14.0);
}

TEST(GtspLib, Reads107si535) {
  if (!std::filesystem::exists(kGtspLib / "107si535.gtsp")) {
    GTEST_SKIP() << kGtspLib << " is absent (the shared GTSP-LIB instances)";
  }
  const TsplibInstance instance = readTsplib(kGtspLib / "107si535.gtsp");
  EXPECT_EQ(instance.problem.num_nodes, 535);
  EXPECT_EQ(instance.problem.clusters.size(), 107u);
  ASSERT_TRUE(instance.reported_optimum);
  EXPECT_EQ(*instance.reported_optimum, 13502.0);
  // The first row of the upper triangle: 0 280 305 ...
  EXPECT_EQ(instance.problem.cost(0, 1), 280.0);
  EXPECT_EQ(instance.problem.cost(2, 0), 305.0);
  for (int i = 0; i < 535; i += 17) {
    for (int j = 0; j < 535; j += 13)
      EXPECT_EQ(instance.problem.cost(i, j), instance.problem.cost(j, i));
  }
}

}  // namespace
}  // namespace surfscout
