#pragma once
// Surface-coverage evaluation (the paper's Section V): the ground-truth surface sampled
// densely inside the box (surface_samples.hpp), which of it any sensor pose in
// the box could ever see (observability.hpp), and how much of it (and with
// what confidence) a reconstruction covers (coverage.hpp). docs/evaluation.md
// defines every metric. All functions are deterministic, single-threaded and
// touch no shared state.

#include "surfscout/eval/coverage.hpp"
#include "surfscout/eval/observability.hpp"
#include "surfscout/eval/surface_samples.hpp"
