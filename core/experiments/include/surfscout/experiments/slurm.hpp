#pragma once
// `surfscout sweep --emit slurm`: a sweep as a Slurm job array (task i = run
// i, each `surfscout sweep --out OUT --run-index i`) and the aggregation
// queued after it, so that a cluster runs the same plan as a workstation.

#include <filesystem>
#include <optional>
#include <string>

#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

/// OUT/sweep.sbatch (a job array, at most `jobs` tasks at once when given),
/// OUT/aggregate.sbatch and OUT/submit.sh, which queues the array and then
/// the aggregation; prints what it wrote.
void emitSlurm(const Sweep& sweep, const std::filesystem::path& out_dir, std::optional<int> jobs);

/// For bash scripts: single quotes, each embedded quote closed, escaped and
/// reopened; a text with control characters (a newline) as $'...' with \xHH
/// escapes, so that no value ever spans two lines of a script.
std::string shellQuote(const std::string& text);

}  // namespace surfscout
