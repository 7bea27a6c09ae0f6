#include "surfscout/sdk/timing.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

namespace surfscout {

double processCpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

ScopedCpuTimer::ScopedCpuTimer(std::map<std::string, double>& slots, const std::string& name)
    : slot_(slots[name]), start_(processCpuSeconds()) {}

ScopedCpuTimer::~ScopedCpuTimer() { slot_ += processCpuSeconds() - start_; }

void LatencyRecorder::add(double seconds) { samples_s_.push_back(seconds); }

double LatencyRecorder::addSince(Clock::time_point start) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  add(seconds);
  return seconds;
}

std::map<std::string, double> LatencyRecorder::summary(const std::string& prefix) const {
  std::map<std::string, double> out{{prefix + "_count", static_cast<double>(samples_s_.size())}};
  if (samples_s_.empty()) return out;
  std::vector<double> sorted = samples_s_;
  std::sort(sorted.begin(), sorted.end());
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
    return sorted[std::clamp<std::size_t>(k, 1, sorted.size()) - 1];
  };
  out[prefix + "_median_s"] = rank(0.5);
  out[prefix + "_p95_s"] = rank(0.95);
  out[prefix + "_max_s"] = sorted.back();
  return out;
}

std::string formatDuration(double s) {
  const long total = std::lround(std::max(0.0, s));
  std::ostringstream out;
  out << total / 3600 << ":" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << ":"
      << std::setw(2) << std::setfill('0') << total % 60;
  return out.str();
}

}  // namespace surfscout
