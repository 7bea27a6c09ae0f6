// `two_opt`: TSP tours (open or closed, optional fixed start and end) by
// nearest-neighbour construction, a 2-opt and Or-opt descent, then iterated
// local search: a double-bridge kick of the best tour followed by the descent,
// `max_restarts` times or until the wall-clock budget runs out. Work is bounded
// by the restart count, not by time, so a solve that does not time out is
// reproducible from the seed. A problem's initial tour replaces the
// construction and gets `warm_start_restarts` kicks. Costs may be asymmetric: every move is
// evaluated with the exact cost of the edges it reverses.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

/// At most this many movable nodes: every order is tried (kOptimal).
constexpr int kMaxFreeForEnumeration = 3;
/// Or-opt moves segments of 1 to this many nodes.
constexpr int kMaxSegment = 3;
/// Fewer free slots are kicked by a random order instead of a double bridge.
constexpr int kMinFreeForDoubleBridge = 12;

/// Every variant in one shape: a cycle of slots over tokens, the nodes plus a
/// dummy (token n) whose edges cost nothing. The dummy turns an open path into
/// a cycle; a closed tour with both ends fixed becomes the open path from start
/// to end (the return edge is a constant). Slot 0 never moves (a cycle has no
/// first slot) and a fixed start or end sits in a pinned slot beside it, so
/// every move only rearranges the free slots [lo, hi].
class Frame {
 public:
  Frame(const TourProblem& problem, std::vector<double> weights)
      : n_(problem.num_nodes), w_(std::move(weights)) {
    const int dummy = n_;
    // -1: not fixed. start == end only happens in a one-node problem, where the
    // start says it all.
    const int start = problem.start.value_or(-1);
    const int end = problem.end.value_or(-1) == start ? -1 : problem.end.value_or(-1);
    std::vector<int> prefix;
    std::vector<int> suffix;
    if (!problem.closed || (start >= 0 && end >= 0)) {
      prefix.push_back(dummy);
      if (start >= 0) prefix.push_back(start);
      if (end >= 0) suffix.push_back(end);
    } else {
      prefix.push_back(start >= 0 ? start : end >= 0 ? end : 0);
      rotate_end_last_ = start < 0 && end >= 0;
    }
    std::vector<bool> pinned(n_ + 1, false);
    for (int t : prefix) pinned[t] = true;
    for (int t : suffix) pinned[t] = true;
    slots_ = prefix;
    for (int v = 0; v < n_; ++v) {
      if (!pinned[v]) slots_.push_back(v);
    }
    slots_.insert(slots_.end(), suffix.begin(), suffix.end());
    lo_ = static_cast<int>(prefix.size());
    hi_ = static_cast<int>(slots_.size() - suffix.size()) - 1;
  }

  double cost(int a, int b) const { return w_[static_cast<std::size_t>(a) * (n_ + 1) + b]; }
  int lo() const { return lo_; }
  int hi() const { return hi_; }
  int numFree() const { return hi_ - lo_ + 1; }
  /// Pinned prefix, free nodes in id order, pinned suffix.
  const std::vector<int>& initialSlots() const { return slots_; }

  double cycleCost(const std::vector<int>& x) const {
    double total = cost(x.back(), x.front());
    for (std::size_t k = 1; k < x.size(); ++k) total += cost(x[k - 1], x[k]);
    return total;
  }

  /// The inverse of order(): a valid tour of the problem as slots.
  std::vector<int> slots(std::vector<int> order) const {
    if (slots_.front() == n_) {
      order.insert(order.begin(), n_);  // the dummy closes an open path
    } else {
      // A cycle begins anywhere: at the root (a fixed end is the root and
      // order() rotates it back to last).
      std::rotate(order.begin(), std::find(order.begin(), order.end(), slots_.front()),
                  order.end());
    }
    return order;
  }

  std::vector<int> order(const std::vector<int>& x) const {
    std::vector<int> out;
    for (int t : x) {
      if (t != n_) out.push_back(t);
    }
    if (rotate_end_last_) std::rotate(out.begin(), out.begin() + 1, out.end());
    return out;
  }

 private:
  int n_;
  std::vector<double> w_;  // (n + 1)^2, the dummy's row and column are 0
  std::vector<int> slots_;
  int lo_ = 0;
  int hi_ = 0;
  bool rotate_end_last_ = false;  // closed, only the end fixed: slot 0 holds the end
};

class Search {
 public:
  Search(const Frame& frame, TourBudget& budget) : f_(frame), budget_(budget) {}

  std::vector<int> nearestNeighbour() const {
    const std::vector<int>& initial = f_.initialSlots();
    std::vector<int> x(initial.begin(), initial.begin() + f_.lo());
    std::vector<int> pool(initial.begin() + f_.lo(), initial.begin() + f_.hi() + 1);
    while (!pool.empty()) {
      const int from = x.back();
      auto best = std::min_element(pool.begin(), pool.end(), [&](int a, int b) {
        return f_.cost(from, a) < f_.cost(from, b);
      });
      x.push_back(*best);
      pool.erase(best);
    }
    x.insert(x.end(), initial.begin() + f_.hi() + 1, initial.end());
    return x;
  }

  /// Exact for few free slots: every arrangement of them.
  std::vector<int> enumerate() const {
    std::vector<int> x = f_.initialSlots();
    std::vector<int> best = x;
    double best_cost = f_.cycleCost(x);
    while (std::next_permutation(x.begin() + f_.lo(), x.begin() + f_.hi() + 1)) {
      const double total = f_.cycleCost(x);
      if (total < best_cost) {
        best_cost = total;
        best = x;
      }
    }
    return best;
  }

  /// 2-opt and Or-opt until neither improves (or the budget runs out).
  void descend(std::vector<int>& x) {
    double total = f_.cycleCost(x);
    bool improved = true;
    while (improved && !budget_.expired()) {
      improved = twoOpt(x, total);
      improved = orOpt(x, total) || improved;
    }
  }

  /// Double bridge on the free slots (A B C D -> A C B D); below
  /// kMinFreeForDoubleBridge free slots, where the few double bridges lead
  /// back to the same local optima, a random order of them.
  void kick(std::vector<int>& x, Rng& rng) const {
    const int count = f_.numFree();
    const auto first = x.begin() + f_.lo();
    if (count < kMinFreeForDoubleBridge) {
      for (int k = count - 1; k > 0; --k) std::swap(first[k], first[rng.index(k + 1)]);
      return;
    }
    int cuts[3];
    do {
      for (int& c : cuts) c = 1 + static_cast<int>(rng.index(count - 1));
      std::sort(cuts, cuts + 3);
    } while (cuts[0] == cuts[1] || cuts[1] == cuts[2]);
    std::rotate(first + cuts[0], first + cuts[1], first + cuts[2]);
  }

 private:
  int next(const std::vector<int>& x, int slot) const {
    return slot + 1 == static_cast<int>(x.size()) ? 0 : slot + 1;
  }

  /// Reverses x[i..j]: edges (x[i-1], x[i]) and (x[j], x[j+1]) are replaced and
  /// the segment's own edges change direction.
  bool twoOpt(std::vector<int>& x, double& total) {
    bool any = false;
    bool improved = true;
    while (improved) {
      improved = false;
      for (int i = f_.lo(); i < f_.hi(); ++i) {
        if (budget_.expired()) return any;
        const int a = x[i - 1];
        double forward = 0;
        double backward = 0;
        for (int j = i + 1; j <= f_.hi(); ++j) {
          forward += f_.cost(x[j - 1], x[j]);
          backward += f_.cost(x[j], x[j - 1]);
          const int b = x[i];
          const int c = x[j];
          const int d = x[next(x, j)];
          const double delta =
              f_.cost(a, c) + f_.cost(b, d) - f_.cost(a, b) - f_.cost(c, d) + backward - forward;
          if (delta < -improvementTolerance(total)) {
            std::reverse(x.begin() + i, x.begin() + j + 1);
            total += delta;
            improved = any = true;
            // Rescan from i: the segment sums refer to the old order.
            forward = backward = 0;
            j = i;
          }
        }
      }
    }
    return any;
  }

  /// Moves x[i..i+k-1] (k <= kMaxSegment), either way round, between two other
  /// neighbours.
  bool orOpt(std::vector<int>& x, double& total) {
    bool any = false;
    for (int k = 1; k <= kMaxSegment; ++k) {
      for (int i = f_.lo(); i + k - 1 <= f_.hi(); ++i) {
        if (budget_.expired()) return any;
        const int first = x[i];
        const int last = x[i + k - 1];
        const int p = x[i - 1];
        const int q = x[next(x, i + k - 1)];
        double forward = 0;
        double backward = 0;
        for (int t = i; t < i + k - 1; ++t) {
          forward += f_.cost(x[t], x[t + 1]);
          backward += f_.cost(x[t + 1], x[t]);
        }
        const double removal = f_.cost(p, first) + forward + f_.cost(last, q) - f_.cost(p, q);
        if (removal <= improvementTolerance(total)) continue;
        for (int at = f_.lo() - 1; at <= f_.hi(); ++at) {
          if (at >= i - 1 && at <= i + k - 1) continue;
          const int a = x[at];
          const int b = x[next(x, at)];
          const double keep = f_.cost(a, first) + forward + f_.cost(last, b);
          const double flip = f_.cost(a, last) + backward + f_.cost(first, b);
          const double delta = std::min(keep, flip) - f_.cost(a, b) - removal;
          if (delta >= -improvementTolerance(total)) continue;
          std::vector<int> segment(x.begin() + i, x.begin() + i + k);
          if (flip < keep) std::reverse(segment.begin(), segment.end());
          x.erase(x.begin() + i, x.begin() + i + k);
          const int insert_at = at < i ? at + 1 : at + 1 - k;
          x.insert(x.begin() + insert_at, segment.begin(), segment.end());
          total += delta;
          any = true;
          break;
        }
      }
    }
    return any;
  }

  const Frame& f_;
  TourBudget& budget_;
};

/// The costs as a matrix with a zero dummy row and column (node n); nullopt
/// and `error` set when a cost is negative or not finite.
std::optional<std::vector<double>> cacheCosts(const TourProblem& problem, std::string& error) {
  const int n = problem.num_nodes;
  std::vector<double> w(static_cast<std::size_t>(n + 1) * (n + 1), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const double c = problem.cost(i, j);
      if (!std::isfinite(c) || c < 0) {
        error = "cost(" + std::to_string(i) + ", " + std::to_string(j) +
                ") = " + std::to_string(c) + ": costs must be finite and >= 0";
        return std::nullopt;
      }
      w[static_cast<std::size_t>(i) * (n + 1) + j] = c;
    }
  }
  return w;
}

class TwoOptSolver final : public TourSolver {
 public:
  explicit TwoOptSolver(const ParamSet& params)
      : lifecycle_("two_opt"),
        max_restarts_(params.getInt("max_restarts")),
        warm_start_restarts_(params.getInt("warm_start_restarts")),
        rng_(0) {}

  void setup(const Rng& rng) override {
    lifecycle_.requireNotSetUp("setup");
    rng_ = rng;
    lifecycle_.markSetUp();
  }

  TourResult solve(const TourProblem& problem, double budget_s) override {
    lifecycle_.requireSetUp("solve");
    TourBudget budget(budget_s);
    TourResult result;
    if (auto error = checkProblem(problem)) return invalid(*error);
    for (const auto& cluster : problem.clusters) {
      if (cluster.size() > 1) return invalid("two_opt solves TSP; use gtsp_two_opt for clusters");
    }
    if (problem.num_nodes == 0) {
      result.status = TourStatus::kOptimal;
      return result;
    }
    std::string error;
    auto weights = cacheCosts(problem, error);
    if (!weights) return invalid(error);
    const Frame frame(problem, std::move(*weights));
    Search search(frame, budget);

    std::vector<int> best;
    if (frame.numFree() <= kMaxFreeForEnumeration) {
      best = search.enumerate();
      result.status = TourStatus::kOptimal;
    } else {
      // Each solve replays the same stream: same seed and problem, same tour.
      Rng rng = rng_;
      const bool warm = !problem.initial_order.empty();
      best = warm ? frame.slots(problem.initial_order) : search.nearestNeighbour();
      search.descend(best);
      double best_cost = frame.cycleCost(best);
      const long long max_restarts = warm ? warm_start_restarts_ : max_restarts_;
      long long restarts = 0;
      for (; restarts < max_restarts && !budget.expired(); ++restarts) {
        std::vector<int> x = best;
        search.kick(x, rng);
        search.descend(x);
        const double total = frame.cycleCost(x);
        // Equal costs are accepted so the search can drift along plateaus.
        if (total <= best_cost + improvementTolerance(best_cost)) {
          best_cost = std::min(best_cost, total);
          best = std::move(x);
        }
      }
      if (budget.hasExpired()) {
        result.status = TourStatus::kTimeout;
        result.message = "wall-clock budget of " + std::to_string(budget_s) + " s ran out after " +
                         std::to_string(restarts) + " of " + std::to_string(max_restarts) +
                         " restarts";
      } else {
        result.status = TourStatus::kSolved;
      }
    }
    result.order = frame.order(best);
    TourProblem cached = problem;
    cached.cost = [&frame](int i, int j) { return frame.cost(i, j); };
    result.cost = tourCost(cached, result.order);
    return result;
  }

 private:
  static TourResult invalid(std::string message) {
    TourResult result;
    result.status = TourStatus::kInvalid;
    result.message = std::move(message);
    return result;
  }

  Lifecycle lifecycle_;
  long long max_restarts_;
  long long warm_start_restarts_;
  Rng rng_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  surfscout::ParamSpecs specs;
  specs
      .integer("max_restarts", 100, 0, 1e7, "",
               "Double-bridge kicks of the best tour, each followed by a 2-opt/Or-opt descent "
               "(0: one descent from the nearest-neighbour tour)")
      .integer("warm_start_restarts", 10, 0, 1e7, "",
               "Kicks instead of max_restarts when the problem carries an initial tour: it is "
               "the local optimum of a problem that changed little, so fewer are needed");
  registry.add<surfscout::TourSolver>(
      "two_opt",
      "TSP (open or closed, fixed start/end): nearest neighbour, 2-opt + Or-opt, iterated "
      "local search with double-bridge kicks",
      specs,
      [](const surfscout::ParamSet& p) { return std::make_unique<surfscout::TwoOptSolver>(p); });
}
