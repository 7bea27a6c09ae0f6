#pragma once
// The start-of-grow() checks the Sampler contract demands of every sampler
// (interfaces/sampler.hpp): an empty region or a blocked root returns
// kNoSample at once. One implementation, so every sampler words them alike.
// And the check of a grown tree's shape that planners make on what they get.

#include <optional>
#include <string>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"

namespace surfscout {

/// Why `request` cannot grow any tree ("empty region", "root outside the
/// region", "root configuration is not free"), or nullopt when it can.
std::optional<std::string> sampleRequestRejection(const SampleRequest& request,
                                                  const CollisionChecker& checker);

/// The shape every planner relies on, checked on what a sampler returned: a
/// tree that is not kNoSample (kOk, or a partial kTimeout one) has its root at
/// node 0 (parent -1) and every other node's parent before it. Throws std::logic_error naming
/// `sampler` (the plugin's type) when it does not hold, so that a broken sampler fails the run with
/// a message instead of an out-of-range read or an endless walk up the tree.
void checkSampleTree(const SampleTree& tree, const std::string& sampler);

}  // namespace surfscout
