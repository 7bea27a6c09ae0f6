#pragma once
// Helpers shared by the evaluation's sources (surface_samples.cpp,
// observability.cpp, coverage.cpp): how their error messages print numbers
// and check parameters. Internal to the eval library, not installed.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "surfscout/sdk/format.hpp"

namespace surfscout {

/// Throws std::invalid_argument "<where>: <name> = <value> must be positive
/// and finite" unless `value` is.
inline void requirePositive(double value, const std::string& name, const std::string& where) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(where + ": " + name + " = " + formatNumber(value) +
                                " must be positive and finite");
  }
}

}  // namespace surfscout
