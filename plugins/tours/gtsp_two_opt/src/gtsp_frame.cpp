#include "gtsp_frame.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "surfscout/sdk/types.hpp"

namespace surfscout::gtsp_two_opt {

Frame::Frame(const TourProblem& problem, std::vector<double> weights)
    : n_(problem.num_nodes), w_(std::move(weights)) {
  if (problem.clusters.empty()) {
    for (int v = 0; v < n_; ++v) candidates_.push_back({v});
  } else {
    candidates_ = problem.clusters;
  }
  const int m = static_cast<int>(candidates_.size());
  owner_.assign(n_ + 1, m);
  for (int c = 0; c < m; ++c) {
    for (int v : candidates_[c]) owner_[v] = c;
  }
  const std::vector<int>& owner = owner_;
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

  if (problem.clusters.empty()) return;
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

std::vector<int> Frame::order(const std::vector<int>& nodes) const {
  std::vector<int> out;
  for (int v : nodes) {
    if (v != n_) out.push_back(v);
  }
  if (rotate_end_last_) std::rotate(out.begin(), out.begin() + 1, out.end());
  return out;
}

Tour Frame::tour(const std::vector<int>& order) const {
  std::vector<int> nodes = order;
  const int root = slots_.front();
  if (root == static_cast<int>(candidates_.size()) - 1) {
    nodes.insert(nodes.begin(), n_);  // the dummy closes an open path
  } else {
    // A cycle begins anywhere: at the root's node (a fixed end is the root and
    // order() rotates it back to last).
    const auto first =
        std::find_if(nodes.begin(), nodes.end(), [&](int v) { return owner_[v] == root; });
    std::rotate(nodes.begin(), first, nodes.end());
  }
  Tour t;
  for (int v : nodes) {
    t.seq.push_back(owner_[v]);
    t.sel.push_back(v);
  }
  return t;
}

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

}  // namespace surfscout::gtsp_two_opt
