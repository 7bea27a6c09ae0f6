#pragma once
// Integer cells of a regular grid in W and one 64-bit key per cell, for hash
// maps and ordered maps of sparse cells (bins of points, visited cells).

#include <Eigen/Core>

#include <cstdint>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// The cell of edge `cell_m` holding `p_W`: floor(p_W / cell_m) per axis.
inline Eigen::Vector3i cellIndex(const Vec3& p_W, double cell_m) {
  return (p_W / cell_m).array().floor().cast<int>();
}

/// 21 bits per axis, offset by 2^20 so that negative indices pack too: keys
/// repeat every 2^21 cells, far beyond any mapped box. Keys order cells by
/// (x, y, z) within that range, so an ordered map of them iterates the same
/// way on every run.
inline std::uint64_t packCellKey(const Eigen::Vector3i& cell) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  const auto u = [&](int v) { return static_cast<std::uint64_t>(v + kOffset) & kMask; };
  return (u(cell.x()) << 42) | (u(cell.y()) << 21) | u(cell.z());
}

}  // namespace surfscout
