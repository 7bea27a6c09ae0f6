#include "surfscout/sdk/memory_budget.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace surfscout {

std::string formatBytes(double bytes) {
  char text[32];
  if (!std::isfinite(bytes)) return "more than can be counted";
  if (bytes >= 1024.0 * 1024 * 1024 * 1024) {
    std::snprintf(text, sizeof text, "%.3g TiB", bytes / (1024.0 * 1024 * 1024 * 1024));
  } else if (bytes >= 1024.0 * 1024 * 1024) {
    std::snprintf(text, sizeof text, "%.3g GiB", bytes / (1024.0 * 1024 * 1024));
  } else {
    std::snprintf(text, sizeof text, "%.3g MiB", bytes / (1024.0 * 1024));
  }
  return text;
}

MemoryBudget memoryBudget() {
  if (const char* value = std::getenv(kMemoryBudgetVariable); value && *value) {
    long long mb = 0;
    const char* end = value + std::strlen(value);
    const auto [stop, error] = std::from_chars(value, end, mb);
    if (error != std::errc() || stop != end || mb <= 0) {
      throw MemoryBudgetError(std::string(kMemoryBudgetVariable) + " = '" + value +
                              "': expected a positive whole number of MiB");
    }
    return {static_cast<double>(mb) * 1024 * 1024,
            std::string(kMemoryBudgetVariable) + "=" + value};
  }
  const double physical =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  return {0.5 * physical, "half of this machine's " + formatBytes(physical) + "; " +
                              kMemoryBudgetVariable + " sets another"};
}

void requireWithinMemoryBudget(double estimate_bytes, const std::string& what,
                               const std::string& how, const std::string& remedy) {
  const MemoryBudget budget = memoryBudget();
  if (std::isfinite(estimate_bytes) && estimate_bytes <= budget.bytes) return;
  throw MemoryBudgetError(what + " would need about " + formatBytes(estimate_bytes) + " (" + how +
                          "), more than the memory budget of " + formatBytes(budget.bytes) + " (" +
                          budget.source + "); " + remedy);
}

}  // namespace surfscout
