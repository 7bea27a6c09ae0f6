#include "surfscout/sim/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "surfscout/sdk/timing.hpp"

namespace surfscout {

ProgressReporter::ProgressReporter(bool bar, MissionLog& log) : bar_(bar), log_(log) {}

void ProgressReporter::report(double time_s, double explored_fraction, double path_length_m,
                              std::size_t collisions, double stop_fraction, double max_time_s) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double eta_sim = max_time_s - time_s;
  if (explored_fraction > 0 && time_s > 0) {
    eta_sim = std::min(eta_sim, time_s * (stop_fraction - explored_fraction) / explored_fraction);
  }
  const double eta_wall = time_s > 0 ? eta_sim * wall / time_s : 0;
  if (!bar_) {
    log_.info("sim {} explored {:.1f} % path {:.1f} m collisions {} ETA {} (wall)",
              formatDuration(time_s), 100 * explored_fraction, path_length_m, collisions,
              formatDuration(std::max(0.0, eta_wall)));
    return;
  }
  const int width = 30;
  const int filled = static_cast<int>(width * std::min(1.0, explored_fraction / stop_fraction));
  std::fprintf(stderr, "\r[%s%s] sim %s  explored %5.1f %%  path %6.1f m  ETA %s ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
               formatDuration(time_s).c_str(), 100 * explored_fraction, path_length_m,
               formatDuration(std::max(0.0, eta_wall)).c_str());
  std::fflush(stderr);
  log_.fileOnly(fmt::format("sim {:.1f} s, explored {:.1f} %, path {:.1f} m", time_s,
                            100 * explored_fraction, path_length_m));
}

void ProgressReporter::finish() {
  if (bar_) std::fputs("\n", stderr);
}

}  // namespace surfscout
