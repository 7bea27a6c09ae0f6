#pragma once
// The data the gtsp_two_opt search works on (gtsp_two_opt.cpp): every problem
// variant recast as one cycle of slots (Frame), the cost matrix it reads, and
// a tour of that cycle (Tour).

#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/interfaces/tour_solver.hpp"

namespace surfscout::gtsp_two_opt {

struct Tour {
  std::vector<int> seq;  // token per slot
  std::vector<int> sel;  // chosen node per slot
  double cost = 0;       // cycle cost of `sel`
};

/// Every variant in one shape: a cycle of slots over tokens, the clusters plus
/// a dummy cluster (token m) holding a dummy node (node n) whose edges cost
/// nothing. The dummy turns an open path into a cycle; a closed tour with both
/// ends fixed becomes the open path from start to end (the return edge is a
/// constant). Slot 0 never moves (a cycle has no first slot; it holds the
/// dummy, the fixed start or end, or the smallest cluster) and a fixed start or
/// end sits in a pinned slot beside it, so every move only rearranges the free
/// slots [lo, hi]. A fixed start or end is the only candidate of its cluster.
class Frame {
 public:
  /// `weights`: cacheCosts(problem).
  Frame(const TourProblem& problem, std::vector<double> weights);

  double cost(int a, int b) const { return w_[static_cast<std::size_t>(a) * (n_ + 1) + b]; }
  /// The cheapest edge from a candidate of token a to one of token b.
  double gap(int a, int b) const {
    const std::vector<double>& table = gap_.empty() ? w_ : gap_;
    return table[static_cast<std::size_t>(a) * candidates_.size() + b];
  }
  const std::vector<int>& candidates(int token) const { return candidates_[token]; }
  int lo() const { return lo_; }
  int hi() const { return hi_; }
  int numFree() const { return hi_ - lo_ + 1; }
  /// Pinned prefix, free clusters in id order, pinned suffix.
  const std::vector<int>& initialSlots() const { return slots_; }

  /// The problem's node order for the chosen node per slot.
  std::vector<int> order(const std::vector<int>& nodes) const;
  /// The inverse of order(): a valid tour of the problem as slots (its cost is
  /// left to the search's cluster optimisation).
  Tour tour(const std::vector<int>& order) const;

 private:
  int n_;
  std::vector<double> w_;  // (n + 1)^2; the dummy's row and column are 0
  std::vector<std::vector<int>> candidates_;
  std::vector<int> owner_;  // token of each node; the dummy node's is the dummy token
  // token x token; empty for a TSP, whose tokens are its nodes and whose gaps
  // are therefore w_ itself (a second n^2 matrix would double the memory).
  std::vector<double> gap_;
  std::vector<int> slots_;
  int lo_ = 0;
  int hi_ = 0;
  bool rotate_end_last_ = false;  // closed, only the end fixed: slot 0 holds the end
};

/// The costs between nodes of different clusters as a matrix with a zero
/// dummy row and column (node n); a tour never joins two nodes of one cluster,
/// so those costs are never asked for. nullopt and `error` set when a cost is
/// negative or not finite.
std::optional<std::vector<double>> cacheCosts(const TourProblem& problem, std::string& error);

}  // namespace surfscout::gtsp_two_opt
