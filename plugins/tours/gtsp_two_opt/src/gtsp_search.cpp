// The gtsp_two_opt search loop (construction, descent, kicks) and its
// cluster optimisation: shortest paths through the layered graph of a cluster
// order, whose labels the moves (gtsp_moves.cpp) reuse.
#include "gtsp_search.hpp"

#include <algorithm>
#include <utility>

namespace surfscout::gtsp_two_opt {
namespace {

/// Fewer free slots are kicked by a random order instead of a double bridge.
constexpr int kMinFreeForDoubleBridge = 12;

}  // namespace

Tour Search::construct() {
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

Tour Search::enumerate() {
  Tour t{f_.initialSlots(), std::vector<int>(f_.initialSlots().size()), 0};
  optimizeNodes(t);
  Tour best = t;
  while (std::next_permutation(t.seq.begin() + f_.lo(), t.seq.begin() + f_.hi() + 1)) {
    optimizeNodes(t);
    if (t.cost < best.cost) best = t;
  }
  return best;
}

void Search::descend(Tour& t, bool everywhere) {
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

void Search::kick(Tour& t, Rng& rng) {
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

void Search::optimizeNodes(Tour& t) {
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

void Search::layout(const Tour& t) {
  offset_.assign(t.seq.size() + 1, 0);
  for (std::size_t s = 0; s < t.seq.size(); ++s) {
    offset_[s + 1] = offset_[s] + f_.candidates(t.seq[s]).size();
  }
  forward_.assign(offset_.back(), kInf);
  backward_.assign(offset_.back(), kInf);
  parent_.assign(offset_.back(), 0);
}

double Search::forward(const Tour& t, int root, int& last) {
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

void Search::backward(const Tour& t, int root) {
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

void Search::label(const Tour& t) {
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

void Search::touch(const Tour& t, int slot) {
  const int size = static_cast<int>(t.seq.size());
  if (slot < 0) return;
  if (slot == size) slot = 0;
  active_[slot] = dirty_[slot] = true;
}

void Search::reoptimize(Tour& t) {
  previous_ = t.sel;
  optimizeNodes(t);
  for (std::size_t s = 0; s < t.sel.size(); ++s) {
    if (t.sel[s] != previous_[s]) touch(t, static_cast<int>(s));
  }
}

}  // namespace surfscout::gtsp_two_opt
