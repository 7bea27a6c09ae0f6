#pragma once
// Small helpers that several files of the sbe plugin share (not part of the
// toolkit's interface): option checks and the number format of its
// messages.

#include <string>

#include "surfscout/sdk/types.hpp"

namespace surfscout::sbe_internal {

/// Throws std::invalid_argument "key = value: rule" unless `ok`: how the
/// toolkit's functions reject options out of range.
void require(bool ok, const std::string& key, double value, const std::string& rule);

/// `v` with one decimal, for messages.
std::string fmt1(double v);

}  // namespace surfscout::sbe_internal
