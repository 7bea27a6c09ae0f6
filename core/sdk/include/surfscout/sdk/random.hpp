#pragma once
// The one source of randomness. Every plugin that needs random numbers receives
// an Rng derived from the run's seed; no plugin may seed its own generator.
// The distributions are written here, not taken from <random>, because the
// standard leaves their algorithms to the library: same seed, same numbers on
// every platform.

#include <cstdint>
#include <string_view>

namespace surfscout {

/// Seeded pseudo-random generator (SplitMix64 seeding a xoshiro256**). Not thread safe.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be > 0.
  std::uint64_t index(std::uint64_t n);
  /// Standard normal by Box-Muller.
  double normal();
  /// An independent stream named by `purpose`: the same parent seed and name give
  /// the same stream whatever else was drawn, so adding a consumer does not shift
  /// another's numbers.
  Rng derive(std::string_view purpose) const;
  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
};

}  // namespace surfscout
