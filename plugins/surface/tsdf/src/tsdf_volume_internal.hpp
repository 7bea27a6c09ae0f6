#pragma once
// Helpers shared by the TsdfVolume sources (tsdf_volume.hpp): lattice index
// arithmetic, the observed-voxel test and the worker pool that integration and
// extraction split their work over. Internal to the plugin.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

#include "tsdf_volume.hpp"

namespace surfscout::tsdf {

// Arithmetic shift and mask give floor division and its remainder for negative
// indices too (C++20 defines >> on negative ints as arithmetic).
inline int blockOf(int g) { return g >> 3; }
inline int localOf(int g) { return g & (kBlockSide - 1); }
inline int linearIndex(int x, int y, int z) { return x + kBlockSide * (y + kBlockSide * z); }

inline BlockIndex blockOf(const BlockIndex& g) {
  return {blockOf(g.x), blockOf(g.y), blockOf(g.z)};
}
inline BlockIndex shifted(const BlockIndex& g, int axis, int step) {
  BlockIndex r = g;
  (axis == 0 ? r.x : axis == 1 ? r.y : r.z) += step;
  return r;
}
inline int component(const BlockIndex& g, int axis) {
  return axis == 0 ? g.x : axis == 1 ? g.y : g.z;
}

inline bool observed(const Voxel& v, float truncation_m) {
  // Voxels holding the clamp value +truncation were only ever seen far in front
  // of a surface: the surface's position is not known from them.
  return v.weight > 0 && std::abs(v.distance) < truncation_m;
}

/// Runs body(worker, begin, end) over [0, n) in chunks of `chunk` items, handed
/// to up to `threads` workers (the calling thread is worker 0) as they become
/// free. Which worker gets which chunk depends on timing, so bodies must write
/// only to per-item or per-worker outputs. Rethrows a worker's exception.
template <class Body>
void parallelChunks(std::size_t n, std::size_t chunk, int threads, const Body& body) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const auto wanted = static_cast<std::size_t>(std::max(threads, 1));
  const std::size_t workers = std::min(wanted, chunks);
  if (workers <= 1) {
    if (n > 0) body(std::size_t{0}, std::size_t{0}, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](std::size_t worker) {
    try {
      for (std::size_t c = next++; c < chunks; c = next++) {
        body(worker, c * chunk, std::min(n, (c + 1) * chunk));
      }
    } catch (...) {
      errors[worker] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(run, w);
    } catch (const std::system_error&) {
      break;  // no thread to be had: the workers already running take over its chunks
    }
  }
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace surfscout::tsdf
