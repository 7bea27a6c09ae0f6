#pragma once
// The start-of-grow() checks the Sampler contract demands of every sampler
// (interfaces/sampler.hpp): an empty region or a blocked root returns
// kNoSample at once. One implementation, so every sampler words them alike.

#include <optional>
#include <string>

#include "surfscout/interfaces/collision_checker.hpp"
#include "surfscout/interfaces/sampler.hpp"

namespace surfscout {

/// Why `request` cannot grow any tree ("empty region", "root outside the
/// region", "root configuration is not free"), or nullopt when it can.
std::optional<std::string> sampleRequestRejection(const SampleRequest& request,
                                                  const CollisionChecker& checker);

}  // namespace surfscout
