#pragma once
// The memory budget: what a run, an evaluation or a tour may plan to
// allocate. Every size that an input drives (a grid from a box and a
// resolution, a point set from an area and a spacing, a distance matrix from
// a node count, a file's content) is estimated before it is allocated and
// refused when the estimate exceeds the budget, naming the keys that drive
// it, instead of ending in std::bad_alloc or the kernel's OOM killer.
//
// The budget is half of this machine's physical memory, or
// SURFSCOUT_MEMORY_BUDGET_MB when that is set (a positive integer).

#include <cstddef>
#include <string>

#include "surfscout/sdk/errors.hpp"

namespace surfscout {

/// An input whose estimated memory exceeds the budget; exit code 2.
class MemoryBudgetError : public InputError {
 public:
  explicit MemoryBudgetError(const std::string& message) : InputError("memory budget", message) {}
};

inline constexpr const char* kMemoryBudgetVariable = "SURFSCOUT_MEMORY_BUDGET_MB";

struct MemoryBudget {
  double bytes = 0;
  std::string source;  // "half of this machine's 24 GiB" or "SURFSCOUT_MEMORY_BUDGET_MB=512"
};

/// The budget in force. Throws MemoryBudgetError for a
/// SURFSCOUT_MEMORY_BUDGET_MB that is not a positive integer.
MemoryBudget memoryBudget();

/// Throws MemoryBudgetError when `estimate_bytes` (not finite counts as
/// over) exceeds the budget: "`what` would need about X (`how`), more than
/// the memory budget of Y (source); `remedy`".
void requireWithinMemoryBudget(double estimate_bytes, const std::string& what,
                               const std::string& how, const std::string& remedy);

/// "512 MiB", "3.2 GiB": for the messages.
std::string formatBytes(double bytes);

}  // namespace surfscout
