#pragma once
// Surface coverage (the paper's Section V): how much of the ground-truth
// surface, and of its observable part, a reconstruction covers, and with what
// confidence. docs/evaluation.md defines every metric. Deterministic,
// single-threaded, touches no shared state.

#include <array>
#include <cstddef>
#include <vector>

#include "surfscout/eval/surface_samples.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"

namespace surfscout {

/// Confidence histogram bins: [0, 0.1), [0.1, 0.2), ..., [0.9, 1.0].
inline constexpr std::size_t kConfidenceBins = 10;

struct CoverageResult {
  double surface_coverage = 0;     // observed area / ground-truth area, in [0, 1]
  double observable_coverage = 0;  // observed observable area / observable area; NaN if unknown
  double observable_share = 0;     // observable area / ground-truth area; NaN if unknown
  std::size_t gt_points = 0;
  std::size_t observed_points = 0;
  /// Mean confidence of the reconstructed points inside the box that carry
  /// one (a finite confidence); NaN when none does.
  double avg_confidence = 0;
  std::array<std::size_t, kConfidenceBins> confidence_histogram{};
  std::size_t reconstructed_points = 0;  // finite reconstructed points inside the box
};

/// A ground-truth point is observed when a reconstructed point lies within
/// threshold_m of it (closed ball). Only reconstructed points inside the box
/// count for reconstructed_points, avg_confidence and the histogram; for
/// matching, points up to threshold_m outside it count too, so that a surface
/// on the box's boundary (the ground) is matched from both sides. Non-finite
/// points are ignored. Exact (a hash grid of 2·threshold cubes),
/// O(ground-truth points + reconstructed points). Confidences in [0, 1] fall
/// in bin floor(10·c + 1e-6), capped at 9, so a float-rounded 0.7 lands in
/// [0.7, 0.8). Throws std::invalid_argument when threshold_m is not positive
/// and finite, a finite confidence of a point in the box lies outside [0, 1],
/// `weights_m2` is not one weight per point, or `observable` is neither empty
/// nor one flag per point.
CoverageResult evaluateCoverage(const SurfaceGroundTruth& ground_truth,
                                const std::vector<SurfacePoint>& reconstruction_W,
                                double threshold_m = 0.05);

}  // namespace surfscout
