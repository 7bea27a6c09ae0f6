#pragma once
// CPU and wall-clock accounting shared by the run loop and the planners, so
// every module's figures in metrics.json are measured the same way.
//
// Thread safety: none; each object belongs to one caller.

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace surfscout {

/// CPU seconds used by the whole process so far (all threads: the TSDF and the
/// camera run parallel loops, and their cost belongs to the module that asked).
double processCpuSeconds();

/// "H:MM:SS" of `s` seconds, rounded; a negative duration shows as 0:00:00.
std::string formatDuration(double s);

/// Adds the CPU seconds between construction and destruction to slots[name].
class ScopedCpuTimer {
 public:
  ScopedCpuTimer(std::map<std::string, double>& slots, const std::string& name);
  ~ScopedCpuTimer();
  ScopedCpuTimer(const ScopedCpuTimer&) = delete;
  ScopedCpuTimer& operator=(const ScopedCpuTimer&) = delete;

 private:
  double& slot_;
  double start_;
};

/// Wall-clock durations of a repeated operation (e.g. one replanning) and
/// their summary.
class LatencyRecorder {
 public:
  using Clock = std::chrono::steady_clock;

  void add(double seconds);
  /// Seconds since `start`, recorded and returned.
  double addSince(Clock::time_point start);
  std::size_t count() const { return samples_s_.size(); }
  /// {prefix_count, prefix_median_s, prefix_p95_s, prefix_max_s}; the
  /// quantiles are nearest-rank. Only prefix_count (0) when nothing was recorded.
  std::map<std::string, double> summary(const std::string& prefix) const;

 private:
  std::vector<double> samples_s_;
};

}  // namespace surfscout
