#pragma once
// The gtsp_two_opt local search (the method: gtsp_two_opt.cpp) on one Frame.
// gtsp_search.cpp holds the tour construction, the descent and the kicks, and
// the cluster optimisation with the shortest-path labels the moves read;
// gtsp_moves.cpp holds the moves: generalised 2-opt and Or-opt.
//
// Not thread safe: one Search per thread (it keeps its labels between calls).

#include <cstddef>
#include <vector>

#include "gtsp_frame.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout::gtsp_two_opt {

class Search {
 public:
  /// Borrows both; they must outlive this.
  Search(const Frame& frame, TourBudget& budget) : f_(frame), budget_(budget) {}

  /// Nearest neighbour over all candidate nodes of the unvisited clusters.
  Tour construct();

  /// Exact for few free slots: every arrangement, each with its best nodes.
  Tour enumerate();

  /// Cluster optimisation, generalised 2-opt and Or-opt until none improves
  /// (or the budget runs out). Moves are only tried around "active" slots,
  /// where the tour changed since they last failed (don't-look bits): all of
  /// them with `everywhere`, else those a kick() or a move touched.
  void descend(Tour& t, bool everywhere);

  /// Double bridge on the free slots (A B C D -> A C B D); below
  /// kMinFreeForDoubleBridge free slots, where the few double bridges lead
  /// back to the same local optima, a random order of them.
  void kick(Tour& t, Rng& rng);

  /// The best node per cluster for the order t.seq: a shortest path through the
  /// layered graph from each candidate of slot 0 back to it.
  void optimizeNodes(Tour& t);

 private:
  // Cluster optimisation and labels (gtsp_search.cpp).

  void layout(const Tour& t);
  /// forward_[slot][b]: shortest path from `root` (slot 0) to candidate b of
  /// `slot`. Returns the cycle cost back to `root`; `last` its last candidate.
  double forward(const Tour& t, int root, int& last);
  /// backward_[slot][b]: shortest path from candidate b of `slot` to the end
  /// of the cycle, `root` again.
  void backward(const Tour& t, int root);
  /// Labels for the current root: forward_ and backward_ describe t exactly.
  void label(const Tour& t);
  void touch(const Tour& t, int slot);
  /// optimizeNodes, activating the slots whose node changed.
  void reoptimize(Tour& t);

  // Generalised 2-opt (gtsp_moves.cpp).

  void twoOpt(Tour& t);
  /// The reversals that remove edge (a-1, a) or (a, a+1).
  bool improveAround(Tour& t, int a);
  const std::vector<int>& layer(const Tour& t, int slot) const;
  /// entry_[w]: the cheapest way from the root through slots 0..i-1 into
  /// candidate w of slot j, the first cluster of the reversed segment [i, j].
  void entryLabels(const Tour& t, int i, int j);
  /// exit_[u]: the cheapest way from candidate u of slot i, the last cluster
  /// of the reversed segment [i, j], through slots j+1.. back to the root.
  void exitLabels(const Tour& t, int i, int j);
  /// The cost of t with slots [i, j] reversed and every node re-chosen, for
  /// the current root: a shortest path from entry_ (on cluster j) back through
  /// clusters j-1..i+1 to exit_ (on cluster i), O((j - i) s^2) for clusters of
  /// s nodes. Needs entryLabels and exitLabels of (i, j).
  double reversedCost(const Tour& t, int i, int j);
  void reverse(Tour& t, int i, int j);
  /// Whether reversing [i, j] may beat the tour, by two lower bounds of its
  /// reversedCost: the best labels and cheapest cluster-to-cluster edges around
  /// the free-ended segment length (O(1)), then the exact entry into the
  /// segment with its last node decoupled from the exit (O(s^2)). `inner[v]`
  /// is the segment's shortest path between candidate v of its growing end
  /// and any candidate of its other end; `entry_side` says which end grows.
  bool promising(const Tour& t, int i, int j, bool entry_side);
  /// Applies the first improving reversal of slots [i, j], j > i (segments
  /// growing away from i), evaluated exactly only when promising().
  bool reverseFrom(Tour& t, int i);
  /// As reverseFrom for the reversals of slots [i, j], i < j (segments
  /// growing towards the start).
  bool reverseTo(Tour& t, int j);

  // Or-opt (gtsp_moves.cpp).

  /// Or-opt over the segments next to a slot changed in this descent.
  bool orOpt(Tour& t);
  /// Moves slots [i, i+k-1] (either way round) between two other neighbours;
  /// a single cluster re-chooses its node for the new place.
  bool moveSegment(Tour& t, int i, int k);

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

}  // namespace surfscout::gtsp_two_opt
