#pragma once
// The schema of an experiment config: the core sections (scene, robot, run)
// and one plugin slot per interface the run uses. Validation reads it before
// anything is built; `surfscout plugins --json` prints it.

#include "surfscout/sdk/params.hpp"

namespace surfscout {

/// Largest seed: 2^53, so that every seed is exact in metrics.json (a double in JSON).
inline constexpr long long kMaxSeed = 1LL << 53;

/// Declarations of the `run:` section: stop rule, intervals, what is written.
ParamSpecs runParamSpecs();

/// The schema of a whole experiment config: seed, plugin_paths, the core
/// sections (scene, robot, run) and one plugin slot per interface in use.
ParamSpecs experimentSchema();

}  // namespace surfscout
