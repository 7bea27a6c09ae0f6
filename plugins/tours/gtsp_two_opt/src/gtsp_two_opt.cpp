// `gtsp_two_opt`: GTSP tours (one node per cluster; open or closed; optional
// fixed start and end node) after Hu & Raidl (2008). A tour is a cluster order
// plus a node per cluster. For a fixed order the best nodes are a shortest path
// through the layered graph of the clusters ("cluster optimisation"). The
// generalised 2-opt neighbourhood evaluates a reversal of slots [i, j] of the
// order with every node re-chosen: a shortest path from the labels of the
// unchanged prefix, back through the reversed segment, to the labels of the
// unchanged suffix, O((j - i) s^2) for clusters of s nodes. Two lower bounds,
// kept up to date in O(s^2) as the segment grows, skip almost every reversal
// unevaluated, and don't-look bits confine the search after a kick to where
// the tour changed. Or-opt moves of 1-3 clusters (a single cluster re-choosing
// its node) follow, then iterated local search: kicks of the best tour, each
// followed by the descent, `max_restarts` times or until the budget runs out.
// A plain TSP is the case of singleton clusters. Costs may be asymmetric.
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

/// At most this many movable clusters: every order is tried (kOptimal).
constexpr int kMaxFreeForEnumeration = 3;
/// Or-opt moves segments of 1 to this many clusters.
constexpr int kMaxSegment = 3;
/// Fewer free slots are kicked by a random order instead of a double bridge.
constexpr int kMinFreeForDoubleBridge = 12;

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
  Frame(const TourProblem& problem, std::vector<double> weights)
      : n_(problem.num_nodes), w_(std::move(weights)) {
    if (problem.clusters.empty()) {
      for (int v = 0; v < n_; ++v) candidates_.push_back({v});
    } else {
      candidates_ = problem.clusters;
    }
    const int m = static_cast<int>(candidates_.size());
    std::vector<int> owner(n_);
    for (int c = 0; c < m; ++c) {
      for (int v : candidates_[c]) owner[v] = c;
    }
    // -1: not fixed. start == end only happens in a one-cluster problem, where
    // the start says it all.
    const int start = problem.start.value_or(-1);
    const int end = problem.end.value_or(-1) == start ? -1 : problem.end.value_or(-1);
    if (start >= 0) candidates_[owner[start]] = {start};
    if (end >= 0) candidates_[owner[end]] = {end};
    candidates_.push_back({n_});

    std::vector<int> prefix;
    std::vector<int> suffix;
    if (!problem.closed || (start >= 0 && end >= 0)) {
      prefix.push_back(m);
      if (start >= 0) prefix.push_back(owner[start]);
      if (end >= 0) suffix.push_back(owner[end]);
    } else if (start >= 0 || end >= 0) {
      prefix.push_back(owner[start >= 0 ? start : end]);
      rotate_end_last_ = start < 0;
    } else {
      // The root is tried with each of its candidates: the smallest is cheapest.
      int smallest = 0;
      for (int c = 1; c < m; ++c) {
        if (candidates_[c].size() < candidates_[smallest].size()) smallest = c;
      }
      prefix.push_back(smallest);
    }
    std::vector<bool> pinned(m + 1, false);
    for (int t : prefix) pinned[t] = true;
    for (int t : suffix) pinned[t] = true;
    slots_ = prefix;
    for (int c = 0; c < m; ++c) {
      if (!pinned[c]) slots_.push_back(c);
    }
    slots_.insert(slots_.end(), suffix.begin(), suffix.end());
    lo_ = static_cast<int>(prefix.size());
    hi_ = static_cast<int>(slots_.size() - suffix.size()) - 1;

    const std::size_t tokens = candidates_.size();
    gap_.assign(tokens * tokens, kInf);
    for (std::size_t a = 0; a < tokens; ++a) {
      for (std::size_t b = 0; b < tokens; ++b) {
        if (a == b) continue;
        for (int u : candidates_[a]) {
          for (int v : candidates_[b])
            gap_[a * tokens + b] = std::min(gap_[a * tokens + b], cost(u, v));
        }
      }
    }
  }

  double cost(int a, int b) const { return w_[static_cast<std::size_t>(a) * (n_ + 1) + b]; }
  /// The cheapest edge from a candidate of token a to one of token b.
  double gap(int a, int b) const {
    return gap_[static_cast<std::size_t>(a) * candidates_.size() + b];
  }
  const std::vector<int>& candidates(int token) const { return candidates_[token]; }
  int lo() const { return lo_; }
  int hi() const { return hi_; }
  int numFree() const { return hi_ - lo_ + 1; }
  /// Pinned prefix, free clusters in id order, pinned suffix.
  const std::vector<int>& initialSlots() const { return slots_; }

  std::vector<int> order(const std::vector<int>& nodes) const {
    std::vector<int> out;
    for (int v : nodes) {
      if (v != n_) out.push_back(v);
    }
    if (rotate_end_last_) std::rotate(out.begin(), out.begin() + 1, out.end());
    return out;
  }

 private:
  int n_;
  std::vector<double> w_;  // (n + 1)^2; the dummy's row and column are 0
  std::vector<std::vector<int>> candidates_;
  std::vector<double> gap_;  // token x token
  std::vector<int> slots_;
  int lo_ = 0;
  int hi_ = 0;
  bool rotate_end_last_ = false;  // closed, only the end fixed: slot 0 holds the end
};

struct Tour {
  std::vector<int> seq;  // token per slot
  std::vector<int> sel;  // chosen node per slot
  double cost = 0;       // cycle cost of `sel`
};

class Search {
 public:
  Search(const Frame& frame, TourBudget& budget) : f_(frame), budget_(budget) {}

  /// Nearest neighbour over all candidate nodes of the unvisited clusters.
  Tour construct() {
    const std::vector<int>& initial = f_.initialSlots();
    Tour t;
    for (int s = 0; s < f_.lo(); ++s) t.seq.push_back(initial[s]);
    std::vector<int> pool(initial.begin() + f_.lo(), initial.begin() + f_.hi() + 1);
    for (int token : t.seq) t.sel.push_back(f_.candidates(token).front());
    while (!pool.empty()) {
      const int from = t.sel.back();
      std::size_t best_token = 0;
      int best_node = -1;
      double best = kInf;
      for (std::size_t p = 0; p < pool.size(); ++p) {
        for (int v : f_.candidates(pool[p])) {
          if (f_.cost(from, v) < best) {
            best = f_.cost(from, v);
            best_token = p;
            best_node = v;
          }
        }
      }
      t.seq.push_back(pool[best_token]);
      t.sel.push_back(best_node);
      pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(best_token));
    }
    for (std::size_t s = f_.hi() + 1; s < initial.size(); ++s) {
      t.seq.push_back(initial[s]);
      t.sel.push_back(f_.candidates(initial[s]).front());
    }
    optimizeNodes(t);
    return t;
  }

  /// Exact for few free slots: every arrangement, each with its best nodes.
  Tour enumerate() {
    Tour t{f_.initialSlots(), std::vector<int>(f_.initialSlots().size()), 0};
    optimizeNodes(t);
    Tour best = t;
    while (std::next_permutation(t.seq.begin() + f_.lo(), t.seq.begin() + f_.hi() + 1)) {
      optimizeNodes(t);
      if (t.cost < best.cost) best = t;
    }
    return best;
  }

  /// Cluster optimisation, generalised 2-opt and Or-opt until none improves
  /// (or the budget runs out). Moves are only tried around "active" slots,
  /// where the tour changed since they last failed (don't-look bits): all of
  /// them with `everywhere`, else those a kick() or a move touched.
  void descend(Tour& t, bool everywhere) {
    const std::size_t size = t.seq.size();
    if (active_.size() != size || everywhere) {
      active_.assign(size, everywhere);
      dirty_.assign(size, everywhere);
    }
    optimizeNodes(t);
    while (!budget_.expired()) {
      twoOpt(t);
      if (!orOpt(t)) break;
    }
    std::fill(dirty_.begin(), dirty_.end(), false);
  }

  /// Double bridge on the free slots (A B C D -> A C B D); below
  /// kMinFreeForDoubleBridge free slots, where the few double bridges lead
  /// back to the same local optima, a random order of them.
  void kick(Tour& t, Rng& rng) {
    const int count = f_.numFree();
    if (count < kMinFreeForDoubleBridge) {
      for (int k = count - 1; k > 0; --k) {
        const int other = static_cast<int>(rng.index(k + 1));
        std::swap(t.seq[f_.lo() + k], t.seq[f_.lo() + other]);
        std::swap(t.sel[f_.lo() + k], t.sel[f_.lo() + other]);
      }
      active_.assign(t.seq.size(), true);
      dirty_.assign(t.seq.size(), true);
      return;
    }
    int cuts[3];
    do {
      for (int& c : cuts) c = 1 + static_cast<int>(rng.index(count - 1));
      std::sort(cuts, cuts + 3);
    } while (cuts[0] == cuts[1] || cuts[1] == cuts[2]);
    for (auto* v : {&t.seq, &t.sel}) {
      const auto first = v->begin() + f_.lo();
      std::rotate(first + cuts[0], first + cuts[1], first + cuts[2]);
    }
    active_.assign(t.seq.size(), false);
    dirty_.assign(t.seq.size(), false);
    for (int junction : {cuts[0], cuts[0] + cuts[2] - cuts[1], cuts[2]}) {
      touch(t, f_.lo() + junction - 1);
      touch(t, f_.lo() + junction);
    }
  }

  /// The best node per cluster for the order t.seq: a shortest path through the
  /// layered graph from each candidate of slot 0 back to it.
  void optimizeNodes(Tour& t) {
    const int size = static_cast<int>(t.seq.size());
    if (size == 1) {  // a closed tour of one cluster: any node, no edge
      t.sel[0] = f_.candidates(t.seq[0]).front();
      t.cost = 0;
      return;
    }
    layout(t);
    double best = kInf;
    for (int root : f_.candidates(t.seq[0])) {
      int last = 0;
      const double total = forward(t, root, last);
      if (total >= best) continue;
      best = total;
      t.sel[0] = root;
      for (int s = size - 1; s >= 1; --s) {
        t.sel[s] = f_.candidates(t.seq[s])[last];
        last = parent_[offset_[s] + last];
      }
    }
    t.cost = best;
  }

 private:
  void layout(const Tour& t) {
    offset_.assign(t.seq.size() + 1, 0);
    for (std::size_t s = 0; s < t.seq.size(); ++s) {
      offset_[s + 1] = offset_[s] + f_.candidates(t.seq[s]).size();
    }
    forward_.assign(offset_.back(), kInf);
    backward_.assign(offset_.back(), kInf);
    parent_.assign(offset_.back(), 0);
  }

  /// forward_[slot][b]: shortest path from `root` (slot 0) to candidate b of
  /// `slot`. Returns the cycle cost back to `root`; `last` its last candidate.
  double forward(const Tour& t, int root, int& last) {
    const int size = static_cast<int>(t.seq.size());
    const auto& first = f_.candidates(t.seq[1]);
    for (std::size_t b = 0; b < first.size(); ++b) {
      forward_[offset_[1] + b] = f_.cost(root, first[b]);
    }
    for (int s = 2; s < size; ++s) {
      const auto& from = f_.candidates(t.seq[s - 1]);
      const auto& to = f_.candidates(t.seq[s]);
      for (std::size_t b = 0; b < to.size(); ++b) {
        double best = kInf;
        int arg = 0;
        for (std::size_t a = 0; a < from.size(); ++a) {
          const double d = forward_[offset_[s - 1] + a] + f_.cost(from[a], to[b]);
          if (d < best) {
            best = d;
            arg = static_cast<int>(a);
          }
        }
        forward_[offset_[s] + b] = best;
        parent_[offset_[s] + b] = arg;
      }
    }
    const auto& tail = f_.candidates(t.seq[size - 1]);
    double total = kInf;
    for (std::size_t b = 0; b < tail.size(); ++b) {
      const double d = forward_[offset_[size - 1] + b] + f_.cost(tail[b], root);
      if (d < total) {
        total = d;
        last = static_cast<int>(b);
      }
    }
    return total;
  }

  /// backward_[slot][b]: shortest path from candidate b of `slot` to the end
  /// of the cycle, `root` again.
  void backward(const Tour& t, int root) {
    const int size = static_cast<int>(t.seq.size());
    const auto& tail = f_.candidates(t.seq[size - 1]);
    for (std::size_t b = 0; b < tail.size(); ++b) {
      backward_[offset_[size - 1] + b] = f_.cost(tail[b], root);
    }
    for (int s = size - 2; s >= 1; --s) {
      const auto& from = f_.candidates(t.seq[s]);
      const auto& to = f_.candidates(t.seq[s + 1]);
      for (std::size_t a = 0; a < from.size(); ++a) {
        double best = kInf;
        for (std::size_t b = 0; b < to.size(); ++b) {
          best = std::min(best, f_.cost(from[a], to[b]) + backward_[offset_[s + 1] + b]);
        }
        backward_[offset_[s] + a] = best;
      }
    }
  }

  /// Labels for the current root: forward_ and backward_ describe t exactly.
  void label(const Tour& t) {
    layout(t);
    int last = 0;
    forward(t, t.sel[0], last);
    backward(t, t.sel[0]);
    root_layer_ = {t.sel[0]};
    const int size = static_cast<int>(t.seq.size());
    min_forward_.assign(size + 1, 0.0);
    min_backward_.assign(size + 1, 0.0);
    for (int s = 1; s < size; ++s) {
      const auto first = offset_[s];
      const auto last = offset_[s + 1];
      min_forward_[s] = *std::min_element(forward_.begin() + first, forward_.begin() + last);
      min_backward_[s] = *std::min_element(backward_.begin() + first, backward_.begin() + last);
    }
  }

  void touch(const Tour& t, int slot) {
    const int size = static_cast<int>(t.seq.size());
    if (slot < 0) return;
    if (slot == size) slot = 0;
    active_[slot] = dirty_[slot] = true;
  }

  /// optimizeNodes, activating the slots whose node changed.
  void reoptimize(Tour& t) {
    previous_ = t.sel;
    optimizeNodes(t);
    for (std::size_t s = 0; s < t.sel.size(); ++s) {
      if (t.sel[s] != previous_[s]) touch(t, static_cast<int>(s));
    }
  }

  void twoOpt(Tour& t) {
    label(t);
    for (bool found = true; found;) {
      found = false;
      for (int a = f_.lo() - 1; a <= f_.hi(); ++a) {
        if (!active_[a]) continue;
        if (budget_.expired()) return;
        found = true;
        if (improveAround(t, a)) {
          label(t);
        } else {
          active_[a] = false;
        }
      }
    }
  }

  /// The reversals that remove edge (a-1, a) or (a, a+1).
  bool improveAround(Tour& t, int a) {
    return reverseFrom(t, a + 1) || (a >= f_.lo() && reverseFrom(t, a)) ||
           (a >= f_.lo() && reverseTo(t, a)) || (a - 1 >= f_.lo() && reverseTo(t, a - 1));
  }

  const std::vector<int>& layer(const Tour& t, int slot) const {
    return slot == 0 || slot == static_cast<int>(t.seq.size()) ? root_layer_
                                                               : f_.candidates(t.seq[slot]);
  }

  /// entry_[w]: the cheapest way from the root through slots 0..i-1 into
  /// candidate w of slot j, the first cluster of the reversed segment [i, j].
  void entryLabels(const Tour& t, int i, int j) {
    const auto& before = layer(t, i - 1);
    const auto& first = f_.candidates(t.seq[j]);
    entry_.assign(first.size(), kInf);
    for (std::size_t w = 0; w < first.size(); ++w) {
      for (std::size_t x = 0; x < before.size(); ++x) {
        const double label = i == 1 ? 0.0 : forward_[offset_[i - 1] + x];
        entry_[w] = std::min(entry_[w], label + f_.cost(before[x], first[w]));
      }
    }
  }

  /// exit_[u]: the cheapest way from candidate u of slot i, the last cluster
  /// of the reversed segment [i, j], through slots j+1.. back to the root.
  void exitLabels(const Tour& t, int i, int j) {
    const int size = static_cast<int>(t.seq.size());
    const auto& last = f_.candidates(t.seq[i]);
    const auto& after = layer(t, j + 1);
    exit_.assign(last.size(), kInf);
    for (std::size_t u = 0; u < last.size(); ++u) {
      for (std::size_t y = 0; y < after.size(); ++y) {
        const double label = j + 1 == size ? 0.0 : backward_[offset_[j + 1] + y];
        exit_[u] = std::min(exit_[u], f_.cost(last[u], after[y]) + label);
      }
    }
  }

  /// The cost of t with slots [i, j] reversed and every node re-chosen, for
  /// the current root: a shortest path from entry_ (on cluster j) back through
  /// clusters j-1..i+1 to exit_ (on cluster i), O((j - i) s^2) for clusters of
  /// s nodes. Needs entryLabels and exitLabels of (i, j).
  double reversedCost(const Tour& t, int i, int j) {
    path_ = entry_;
    for (int k = j - 1; k >= i; --k) {
      const auto& from = f_.candidates(t.seq[k + 1]);
      const auto& to = f_.candidates(t.seq[k]);
      step_.assign(to.size(), kInf);
      for (std::size_t v = 0; v < to.size(); ++v) {
        for (std::size_t p = 0; p < from.size(); ++p) {
          step_[v] = std::min(step_[v], path_[p] + f_.cost(from[p], to[v]));
        }
      }
      path_.swap(step_);
    }
    double total = kInf;
    for (std::size_t u = 0; u < path_.size(); ++u) total = std::min(total, path_[u] + exit_[u]);
    return total;
  }

  void reverse(Tour& t, int i, int j) {
    std::reverse(t.seq.begin() + i, t.seq.begin() + j + 1);
    std::reverse(t.sel.begin() + i, t.sel.begin() + j + 1);
    for (int slot : {i - 1, i, j, j + 1}) touch(t, slot);
    reoptimize(t);
  }

  /// Whether reversing [i, j] may beat the tour, by two lower bounds of its
  /// reversedCost: the best labels and cheapest cluster-to-cluster edges around
  /// the free-ended segment length (O(1)), then the exact entry into the
  /// segment with its last node decoupled from the exit (O(s^2)). `inner[v]`
  /// is the segment's shortest path between candidate v of its growing end
  /// and any candidate of its other end; `entry_side` says which end grows.
  bool promising(const Tour& t, int i, int j, bool entry_side) {
    const int size = static_cast<int>(t.seq.size());
    const double threshold = t.cost - improvementTolerance(t.cost);
    const double inner = *std::min_element(free_.begin(), free_.end());
    const double coarse = min_forward_[i - 1] + f_.gap(t.seq[i - 1], t.seq[j]) + inner +
                          f_.gap(t.seq[i], t.seq[j + 1 == size ? 0 : j + 1]) + min_backward_[j + 1];
    if (coarse >= threshold) return false;
    entryLabels(t, i, j);
    exitLabels(t, i, j);
    double into = kInf;
    double out = kInf;
    for (std::size_t w = 0; w < entry_.size(); ++w) {
      into = std::min(into, entry_[w] + (entry_side ? free_[w] : 0.0));
    }
    for (std::size_t u = 0; u < exit_.size(); ++u) {
      out = std::min(out, exit_[u] + (entry_side ? 0.0 : free_[u]));
    }
    return into + out < threshold;
  }

  /// Applies the first improving reversal of slots [i, j], j > i (segments
  /// growing away from i), evaluated exactly only when promising().
  bool reverseFrom(Tour& t, int i) {
    if (i >= f_.hi()) return false;
    // free_[w]: shortest path from candidate w of slot j back to slot i.
    free_.assign(f_.candidates(t.seq[i]).size(), 0.0);
    for (int j = i + 1; j <= f_.hi(); ++j) {
      const auto& from = f_.candidates(t.seq[j - 1]);
      const auto& to = f_.candidates(t.seq[j]);
      step_.assign(to.size(), kInf);
      for (std::size_t w = 0; w < to.size(); ++w) {
        for (std::size_t p = 0; p < from.size(); ++p) {
          step_[w] = std::min(step_[w], f_.cost(to[w], from[p]) + free_[p]);
        }
      }
      free_.swap(step_);
      if (promising(t, i, j, true) &&
          reversedCost(t, i, j) < t.cost - improvementTolerance(t.cost)) {
        reverse(t, i, j);
        return true;
      }
    }
    return false;
  }

  /// As reverseFrom for the reversals of slots [i, j], i < j (segments
  /// growing towards the start).
  bool reverseTo(Tour& t, int j) {
    if (j <= f_.lo()) return false;
    // free_[u]: shortest path from slot j back to candidate u of slot i.
    free_.assign(f_.candidates(t.seq[j]).size(), 0.0);
    for (int i = j - 1; i >= f_.lo(); --i) {
      const auto& from = f_.candidates(t.seq[i + 1]);
      const auto& to = f_.candidates(t.seq[i]);
      step_.assign(to.size(), kInf);
      for (std::size_t u = 0; u < to.size(); ++u) {
        for (std::size_t p = 0; p < from.size(); ++p) {
          step_[u] = std::min(step_[u], free_[p] + f_.cost(from[p], to[u]));
        }
      }
      free_.swap(step_);
      if (promising(t, i, j, false) &&
          reversedCost(t, i, j) < t.cost - improvementTolerance(t.cost)) {
        reverse(t, i, j);
        return true;
      }
    }
    return false;
  }

  /// Or-opt over the segments next to a slot changed in this descent.
  bool orOpt(Tour& t) {
    const int size = static_cast<int>(t.seq.size());
    bool any = false;
    for (int k = 1; k <= kMaxSegment; ++k) {
      for (int i = f_.lo(); i + k - 1 <= f_.hi(); ++i) {
        if (budget_.expired()) return any;
        bool near = false;
        for (int s = i - 1; s <= i + k && !near; ++s) near = dirty_[s == size ? 0 : s];
        if (near) any = moveSegment(t, i, k) || any;
      }
    }
    return any;
  }

  /// Moves slots [i, i+k-1] (either way round) between two other neighbours;
  /// a single cluster re-chooses its node for the new place.
  bool moveSegment(Tour& t, int i, int k) {
    const int size = static_cast<int>(t.seq.size());
    const auto node = [&](int slot) { return t.sel[slot == size ? 0 : slot]; };
    const int first = t.sel[i];
    const int last = t.sel[i + k - 1];
    const int p = node(i - 1);
    const int q = node(i + k);
    double forward = 0;
    double backward = 0;
    for (int s = i; s < i + k - 1; ++s) {
      forward += f_.cost(t.sel[s], t.sel[s + 1]);
      backward += f_.cost(t.sel[s + 1], t.sel[s]);
    }
    const double removal = f_.cost(p, first) + forward + f_.cost(last, q) - f_.cost(p, q);
    if (removal <= improvementTolerance(t.cost)) return false;
    for (int at = f_.lo() - 1; at <= f_.hi(); ++at) {
      if (at >= i - 1 && at <= i + k - 1) continue;
      const int a = node(at);
      const int b = node(at + 1);
      double insertion = kInf;
      int choice = first;
      bool flip = false;
      if (k == 1) {
        for (int v : f_.candidates(t.seq[i])) {
          const double d = f_.cost(a, v) + f_.cost(v, b);
          if (d < insertion) {
            insertion = d;
            choice = v;
          }
        }
      } else {
        const double keep = f_.cost(a, first) + forward + f_.cost(last, b);
        const double reversed = f_.cost(a, last) + backward + f_.cost(first, b);
        flip = reversed < keep;
        insertion = std::min(keep, reversed);
      }
      if (insertion - f_.cost(a, b) - removal >= -improvementTolerance(t.cost)) continue;
      if (k == 1) t.sel[i] = choice;
      const int insert_at = at < i ? at + 1 : at + 1 - k;
      for (auto* v : {&t.seq, &t.sel}) {
        std::vector<int> segment(v->begin() + i, v->begin() + i + k);
        if (flip) std::reverse(segment.begin(), segment.end());
        v->erase(v->begin() + i, v->begin() + i + k);
        v->insert(v->begin() + insert_at, segment.begin(), segment.end());
      }
      // The old neighbours of the segment are now adjacent and the segment sits
      // at insert_at: touch both places, in the new numbering.
      const int closed_gap = at < i ? i - 1 + k : i - 1;
      for (int slot : {closed_gap, closed_gap + 1}) touch(t, slot);
      for (int slot = insert_at - 1; slot <= insert_at + k; ++slot) touch(t, slot);
      reoptimize(t);
      return true;
    }
    return false;
  }

  const Frame& f_;
  TourBudget& budget_;
  std::vector<std::size_t> offset_;  // slot -> first label of its candidates
  std::vector<double> forward_;
  std::vector<double> backward_;
  std::vector<int> parent_;
  std::vector<double> min_forward_;   // per slot: the best forward_ label (slot 0: 0)
  std::vector<double> min_backward_;  // per slot: the best backward_ label (slot size: 0)
  std::vector<int> root_layer_;       // the root node alone: slot 0 and the wrap-around slot
  std::vector<double> free_;          // a reversed segment's free-ended lengths
  std::vector<double> step_;
  std::vector<double> path_;
  std::vector<double> entry_;
  std::vector<double> exit_;
  std::vector<int> previous_;
  std::vector<bool> active_;  // don't-look bits: try moves around this slot
  std::vector<bool> dirty_;   // changed during this descent: try Or-opt here
};

/// The costs between nodes of different clusters as a matrix with a zero
/// dummy row and column (node n); a tour never joins two nodes of one cluster,
/// so those costs are never asked for. nullopt and `error` set when a cost is
/// negative or not finite.
std::optional<std::vector<double>> cacheCosts(const TourProblem& problem, std::string& error) {
  const int n = problem.num_nodes;
  std::vector<int> owner(n);
  for (int v = 0; v < n; ++v) owner[v] = v;
  for (std::size_t c = 0; c < problem.clusters.size(); ++c) {
    for (int v : problem.clusters[c]) owner[v] = static_cast<int>(c);
  }
  std::vector<double> w(static_cast<std::size_t>(n + 1) * (n + 1), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double& entry = w[static_cast<std::size_t>(i) * (n + 1) + j];
      if (owner[i] == owner[j]) {
        entry = kInf;
        continue;
      }
      entry = problem.cost(i, j);
      if (!std::isfinite(entry) || entry < 0) {
        error = "cost(" + std::to_string(i) + ", " + std::to_string(j) +
                ") = " + std::to_string(entry) + ": costs must be finite and >= 0";
        return std::nullopt;
      }
    }
  }
  return w;
}

class GtspTwoOptSolver final : public TourSolver {
 public:
  explicit GtspTwoOptSolver(const ParamSet& params)
      : lifecycle_("gtsp_two_opt"), max_restarts_(params.getInt("max_restarts")), rng_(0) {}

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
    if (problem.num_nodes == 0) {
      result.status = TourStatus::kOptimal;
      return result;
    }
    std::string error;
    auto weights = cacheCosts(problem, error);
    if (!weights) return invalid(error);
    const Frame frame(problem, std::move(*weights));
    Search search(frame, budget);

    Tour best;
    if (frame.numFree() <= kMaxFreeForEnumeration) {
      best = search.enumerate();
      result.status = TourStatus::kOptimal;
    } else {
      // Each solve replays the same stream: same seed and problem, same tour.
      Rng rng = rng_;
      best = search.construct();
      search.descend(best, true);
      long long restarts = 0;
      for (; restarts < max_restarts_ && !budget.expired(); ++restarts) {
        Tour t = best;
        search.kick(t, rng);
        search.descend(t, false);
        // Equal costs are accepted so the search can drift along plateaus.
        if (t.cost <= best.cost + improvementTolerance(best.cost)) best = std::move(t);
      }
      // Don't-look bits may leave moves untried: end in a true local optimum.
      if (restarts > 0) search.descend(best, true);
      if (budget.hasExpired()) {
        result.status = TourStatus::kTimeout;
        result.message = "wall-clock budget of " + std::to_string(budget_s) + " s ran out after " +
                         std::to_string(restarts) + " of " + std::to_string(max_restarts_) +
                         " restarts";
      } else {
        result.status = TourStatus::kSolved;
      }
    }
    result.order = frame.order(best.sel);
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
  Rng rng_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  surfscout::ParamSpecs specs;
  specs.integer("max_restarts", 200, 0, 1e7, "",
                "Double-bridge kicks of the best tour, each followed by the descent (0: one "
                "descent from the nearest-neighbour tour)");
  registry.add<surfscout::TourSolver>(
      "gtsp_two_opt",
      "GTSP and TSP (open or closed, fixed start/end): generalised 2-opt with optimal node "
      "choice per cluster order (Hu & Raidl 2008), Or-opt, iterated local search",
      specs, [](const surfscout::ParamSet& p) {
        return std::make_unique<surfscout::GtspTwoOptSolver>(p);
      });
}
