#pragma once
// What a run shows while it flies: one redrawn terminal line (a bar of the
// explored share towards the stop rule, simulated time, path, ETA) or plain
// log lines, and the same figures in log.txt.

#include <chrono>

#include "surfscout/sim/mission_log.hpp"

namespace surfscout {

class ProgressReporter {
 public:
  /// `bar`: redraw one line on stderr instead of logging. `log` must outlive this.
  ProgressReporter(bool bar, MissionLog& log);

  /// ETA from the pace of exploration so far, capped by the time limit.
  void report(double time_s, double explored_fraction, double path_length_m, std::size_t collisions,
              double stop_fraction, double max_time_s);
  /// Ends the bar's line.
  void finish();

 private:
  bool bar_;
  MissionLog& log_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace surfscout
