// The moves of the gtsp_two_opt search (gtsp_search.hpp): generalised 2-opt,
// pruned by its two lower bounds, and Or-opt of short segments.
#include "gtsp_search.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace surfscout::gtsp_two_opt {
namespace {

/// Or-opt moves segments of 1 to this many clusters.
constexpr int kMaxSegment = 3;

}  // namespace

void Search::twoOpt(Tour& t) {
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

bool Search::improveAround(Tour& t, int a) {
  return reverseFrom(t, a + 1) || (a >= f_.lo() && reverseFrom(t, a)) ||
         (a >= f_.lo() && reverseTo(t, a)) || (a - 1 >= f_.lo() && reverseTo(t, a - 1));
}

const std::vector<int>& Search::layer(const Tour& t, int slot) const {
  return slot == 0 || slot == static_cast<int>(t.seq.size()) ? root_layer_
                                                             : f_.candidates(t.seq[slot]);
}

void Search::entryLabels(const Tour& t, int i, int j) {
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

void Search::exitLabels(const Tour& t, int i, int j) {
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

double Search::reversedCost(const Tour& t, int i, int j) {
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

void Search::reverse(Tour& t, int i, int j) {
  std::reverse(t.seq.begin() + i, t.seq.begin() + j + 1);
  std::reverse(t.sel.begin() + i, t.sel.begin() + j + 1);
  for (int slot : {i - 1, i, j, j + 1}) touch(t, slot);
  reoptimize(t);
}

bool Search::promising(const Tour& t, int i, int j, bool entry_side) {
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

bool Search::reverseFrom(Tour& t, int i) {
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
    if (promising(t, i, j, true) && reversedCost(t, i, j) < t.cost - improvementTolerance(t.cost)) {
      reverse(t, i, j);
      return true;
    }
  }
  return false;
}

bool Search::reverseTo(Tour& t, int j) {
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

bool Search::orOpt(Tour& t) {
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

bool Search::moveSegment(Tour& t, int i, int k) {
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

}  // namespace surfscout::gtsp_two_opt
