#include "surfscout/sdk/tour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace surfscout {
namespace {

/// The clusters of `problem`, a singleton per node for a plain TSP.
std::vector<std::vector<int>> clustersOf(const TourProblem& problem) {
  if (!problem.clusters.empty()) return problem.clusters;
  std::vector<std::vector<int>> singletons(problem.num_nodes);
  for (int v = 0; v < problem.num_nodes; ++v) singletons[v] = {v};
  return singletons;
}

std::vector<int> ownerOf(const std::vector<std::vector<int>>& clusters, int num_nodes) {
  std::vector<int> owner(num_nodes, -1);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int v : clusters[c]) owner[v] = static_cast<int>(c);
  }
  return owner;
}

std::string unitName(const TourProblem& problem) {
  return problem.clusters.empty() ? "node" : "cluster";
}

/// Why `order` is not a tour of the well-formed `problem`, or nullopt.
std::optional<std::string> tourError(const TourProblem& problem, const std::vector<int>& order) {
  const int n = problem.num_nodes;
  const auto clusters = clustersOf(problem);
  const auto owner = ownerOf(clusters, n);
  std::vector<int> visits(clusters.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int v = order[k];
    if (v < 0 || v >= n) {
      return "order[" + std::to_string(k) + "] = " + std::to_string(v) +
             " is not a node id in [0, " + std::to_string(n) + ")";
    }
    ++visits[owner[v]];
  }
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (visits[c] != 1) {
      return unitName(problem) + " " + std::to_string(c) + " is visited " +
             std::to_string(visits[c]) + " times, not once";
    }
  }
  if (problem.start && order.front() != *problem.start) {
    return "the tour starts at node " + std::to_string(order.front()) +
           ", not at the fixed start " + std::to_string(*problem.start);
  }
  if (problem.end && order.back() != *problem.end) {
    return "the tour ends at node " + std::to_string(order.back()) + ", not at the fixed end " +
           std::to_string(*problem.end);
  }
  return std::nullopt;
}

}  // namespace

double tourCost(const TourProblem& problem, const std::vector<int>& order) {
  double total = 0;
  for (std::size_t k = 1; k < order.size(); ++k) total += problem.cost(order[k - 1], order[k]);
  if (problem.closed && order.size() >= 2) total += problem.cost(order.back(), order.front());
  return total;
}

std::optional<std::string> checkProblem(const TourProblem& problem, int first_id,
                                        const std::string& cluster_word) {
  const int n = problem.num_nodes;
  if (n < 0) return "num_nodes = " + std::to_string(n) + " is negative";
  if (n > 0 && !problem.cost) return "no cost function";
  const auto inRange = [n](int v) { return v >= 0 && v < n; };
  const auto id = [first_id](auto v) {
    return std::to_string(static_cast<long long>(v) + first_id);
  };
  const std::string ids = " in [" + id(0) + ", " + id(n - 1) + "]";
  if (problem.start && !inRange(*problem.start)) {
    return "start = " + id(*problem.start) + " is not a node id" + ids;
  }
  if (problem.end && !inRange(*problem.end)) {
    return "end = " + id(*problem.end) + " is not a node id" + ids;
  }
  std::vector<int> owner(n, -1);
  for (std::size_t c = 0; c < problem.clusters.size(); ++c) {
    const std::string name = cluster_word + " " + id(c);
    if (problem.clusters[c].empty()) return name + " is empty";
    for (int v : problem.clusters[c]) {
      if (!inRange(v)) return name + " names node " + id(v) + ", not an id" + ids;
      if (owner[v] >= 0) {
        return "node " + id(v) + " is in " + cluster_word + " " + id(owner[v]) + " and in " + name +
               " (" + cluster_word + "s must be disjoint)";
      }
      owner[v] = static_cast<int>(c);
    }
  }
  if (!problem.clusters.empty()) {
    for (int v = 0; v < n; ++v) {
      if (owner[v] < 0) return "node " + id(v) + " is in no " + cluster_word;
    }
  } else {
    for (int v = 0; v < n; ++v) owner[v] = v;
  }
  if (problem.start && problem.end) {
    const int s = *problem.start;
    const int e = *problem.end;
    const std::size_t num_clusters =
        problem.clusters.empty() ? static_cast<std::size_t>(n) : problem.clusters.size();
    if (s == e && num_clusters != 1) {
      return "start and end are both node " + id(s) + ": only a one-" + unitName(problem) +
             " problem starts and ends at one node (a closed tour returns to its start by itself)";
    }
    if (s != e && owner[s] == owner[e]) {
      return "start " + id(s) + " and end " + id(e) + " are both in " + cluster_word + " " +
             id(owner[s]) + ", which is visited once";
    }
  }
  if (!problem.initial_order.empty()) {
    if (auto error = tourError(problem, problem.initial_order)) return "initial_order: " + *error;
  }
  return std::nullopt;
}

std::optional<std::string> checkTour(const TourProblem& problem, const std::vector<int>& order) {
  if (auto error = checkProblem(problem)) return "invalid problem: " + *error;
  return tourError(problem, order);
}

namespace {

/// Held–Karp over the candidate nodes of a well-formed problem of 2 to
/// kMaxExactClusters clusters (a fixed start or end is the only candidate of
/// its cluster): dp[mask][a] is the cheapest path through the clusters of
/// `mask` ending at candidate a.
class HeldKarp {
 public:
  HeldKarp(const TourProblem& problem, const std::vector<std::vector<int>>& candidates)
      : problem_(problem), m_(static_cast<int>(candidates.size())) {
    for (int c = 0; c < m_; ++c) {
      for (int v : candidates[c]) {
        nodes_.push_back(v);
        cluster_of_.push_back(c);
      }
    }
    k_ = static_cast<int>(nodes_.size());
    w_.assign(static_cast<std::size_t>(k_) * k_, kInf);
    for (int a = 0; a < k_; ++a) {
      for (int b = 0; b < k_; ++b) {
        if (cluster_of_[a] != cluster_of_[b]) w_[a * k_ + b] = problem.cost(nodes_[a], nodes_[b]);
      }
    }
    full_ = (std::size_t{1} << m_) - 1;
    dp_.resize((full_ + 1) * k_);
    parent_.resize((full_ + 1) * k_);
    last_is_end_ = problem.end && !(problem.closed && !problem.start);
  }

  /// Closed tours are rooted in one cluster (a cycle has no first node); with
  /// only an end fixed, rooting at the end and rotating it last keeps the rule
  /// "the last node before the return is `end`". Open tours without a fixed
  /// start have no root.
  std::vector<int> roots(const std::vector<std::vector<int>>& candidates) const {
    std::vector<int> roots;
    if (problem_.start) {
      roots = {local(*problem_.start)};
    } else if (problem_.closed && problem_.end) {
      roots = {local(*problem_.end)};
    } else if (problem_.closed) {
      int smallest = 0;
      for (int c = 1; c < m_; ++c) {
        if (candidates[c].size() < candidates[smallest].size()) smallest = c;
      }
      for (int v : candidates[smallest]) roots.push_back(local(v));
    }
    return roots;
  }

  /// The best tour from `root` (any node when none), kept when it beats the
  /// best so far.
  void run(std::optional<int> root) {
    std::fill(dp_.begin(), dp_.end(), kInf);
    std::fill(parent_.begin(), parent_.end(), -1);
    for (int a = 0; a < k_; ++a) {
      if (!root || a == *root) dp_[bit(a) * k_ + a] = 0;
    }
    for (std::size_t mask = 1; mask <= full_; ++mask) relaxFrom(mask);
    for (int a = 0; a < k_; ++a) {
      if (last_is_end_ && nodes_[a] != *problem_.end) continue;
      const double total = dp_[full_ * k_ + a] + (problem_.closed ? w_[a * k_ + *root] : 0.0);
      if (total >= best_) continue;
      best_ = total;
      best_order_ = pathEndingAt(a);
    }
  }

  std::vector<int>& bestOrder() { return best_order_; }

 private:
  std::size_t bit(int a) const { return std::size_t{1} << cluster_of_[a]; }
  int local(int node) const {
    return static_cast<int>(std::find(nodes_.begin(), nodes_.end(), node) - nodes_.begin());
  }

  void relaxFrom(std::size_t mask) {
    for (int a = 0; a < k_; ++a) {
      const double d = dp_[mask * k_ + a];
      if (!(mask & bit(a)) || d == kInf) continue;
      for (int b = 0; b < k_; ++b) {
        if (mask & bit(b)) continue;
        const std::size_t next = (mask | bit(b)) * k_ + b;
        if (d + w_[a * k_ + b] < dp_[next]) {
          dp_[next] = d + w_[a * k_ + b];
          parent_[next] = a;
        }
      }
    }
  }

  std::vector<int> pathEndingAt(int a) const {
    std::vector<int> order;
    std::size_t mask = full_;
    for (int at = a; at >= 0;) {
      order.push_back(nodes_[at]);
      const int previous = parent_[mask * k_ + at];
      mask ^= bit(at);
      at = previous;
    }
    std::reverse(order.begin(), order.end());
    return order;
  }

  const TourProblem& problem_;
  int m_;
  int k_ = 0;
  std::vector<int> nodes_;       // the candidate nodes, the states
  std::vector<int> cluster_of_;  // per candidate
  std::vector<double> w_;        // k x k costs, kInf within a cluster
  std::size_t full_ = 0;
  std::vector<double> dp_;
  std::vector<int> parent_;
  bool last_is_end_ = false;
  double best_ = kInf;
  std::vector<int> best_order_;
};

}  // namespace

TourResult solveExactly(const TourProblem& problem) {
  TourResult result;
  if (auto error = checkProblem(problem)) {
    result.status = TourStatus::kInvalid;
    result.message = *error;
    return result;
  }
  auto candidates = clustersOf(problem);
  const int m = static_cast<int>(candidates.size());
  if (m > kMaxExactClusters) {
    throw std::invalid_argument("solveExactly: " + std::to_string(m) + " clusters, at most " +
                                std::to_string(kMaxExactClusters) +
                                " (the time grows as 2^clusters)");
  }
  result.status = TourStatus::kOptimal;
  if (m == 0) return result;

  // A fixed start or end is the only node its cluster may contribute.
  const auto owner = ownerOf(candidates, problem.num_nodes);
  if (problem.start) candidates[owner[*problem.start]] = {*problem.start};
  if (problem.end) candidates[owner[*problem.end]] = {*problem.end};
  if (m == 1) {
    result.order = {candidates.front().front()};
    result.cost = tourCost(problem, result.order);
    return result;
  }
  HeldKarp held_karp(problem, candidates);
  const std::vector<int> roots = held_karp.roots(candidates);
  if (roots.empty()) {
    held_karp.run(std::nullopt);
  } else {
    for (int root : roots) held_karp.run(root);
  }
  std::vector<int>& best_order = held_karp.bestOrder();
  if (problem.closed && problem.end && !problem.start) {
    std::rotate(best_order.begin(), best_order.begin() + 1, best_order.end());
  }
  result.order = std::move(best_order);
  result.cost = tourCost(problem, result.order);
  return result;
}

double improvementTolerance(double total) { return 1e-10 * (1.0 + std::abs(total)); }

TourBudget::TourBudget(double budget_s)
    : deadline_(std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(budget_s > 0 ? std::min(budget_s, 1e6) : 0.0))) {}

bool TourBudget::expired() {
  if (!expired_ && std::chrono::steady_clock::now() >= deadline_) expired_ = true;
  return expired_;
}

}  // namespace surfscout
