#pragma once
// Tour utilities shared by the tour solvers, their tests and the tools: the
// cost and validity of a tour, an exact solver for small problems (the
// reference the heuristics are measured against) and the solvers' budget
// (TSPLIB / GTSP-LIB files: tsplib.hpp). All functions are pure and thread safe; each call of
// `problem.cost` must be safe from the calling thread.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/interfaces/tour_solver.hpp"

namespace surfscout {

/// Sum of cost(order[k], order[k + 1]); a closed tour of two or more nodes adds
/// the return edge cost(order.back(), order.front()). Does not validate `order`.
double tourCost(const TourProblem& problem, const std::vector<int>& order);

/// Why `problem` is ill-formed (negative size, no cost function, clusters that
/// are empty, overlap, name unknown nodes or miss some, start or end out of
/// range, start and end in one cluster, an initial_order that is not a tour),
/// or nullopt when it is well formed.
/// start == end is only satisfiable by a one-cluster problem. Messages count
/// nodes and clusters from `first_id` and call a cluster `cluster_word`, so
/// that a file's reader can speak the file's terms (TSPLIB: from 1, "set").
std::optional<std::string> checkProblem(const TourProblem& problem, int first_id = 0,
                                        const std::string& cluster_word = "cluster");

/// Why `order` is not a valid tour of `problem` (ill-formed problem, unknown
/// node id, a cluster visited zero or several times, a TSP order that is not a
/// permutation, fixed start or end not respected), or nullopt when valid.
std::optional<std::string> checkTour(const TourProblem& problem, const std::vector<int>& order);

/// Largest number of clusters (TSP: nodes) solveExactly accepts.
inline constexpr int kMaxExactClusters = 12;

/// Held–Karp dynamic programme over (visited clusters, last node): the optimal
/// tour of any variant (open or closed, fixed start and end, TSP or GTSP) with
/// status kOptimal, or kInvalid with checkProblem's message. O(2^m n^2) time
/// and O(2^m n) memory for m clusters over n nodes. Throws
/// std::invalid_argument when m > kMaxExactClusters.
TourResult solveExactly(const TourProblem& problem);

/// Improvements smaller than this (relative to `total`) are rounding noise;
/// local searches that ignore them are guaranteed to terminate.
double improvementTolerance(double total);

/// A solve's wall-clock budget. NaN and negative budgets are spent already;
/// huge ones are capped so the deadline cannot overflow. Once expired() has
/// said true it stays true, so a search sees one consistent answer.
class TourBudget {
 public:
  explicit TourBudget(double budget_s);
  bool expired();
  bool hasExpired() const { return expired_; }

 private:
  std::chrono::steady_clock::time_point deadline_;
  bool expired_ = false;
};

}  // namespace surfscout
