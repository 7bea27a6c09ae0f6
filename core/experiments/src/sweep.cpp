#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

const std::vector<std::string>& paperMetricNames() {
  static const std::vector<std::string> names{"completion_time_min", "path_length_m",
                                              "coverage_pct", "avg_confidence"};
  return names;
}

}  // namespace surfscout
