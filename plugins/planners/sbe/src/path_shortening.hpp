#pragma once
// Englot & Hover's path shortening, the last step of the local inspection
// path (Song & Jo 2018, end of IV.D step 5): the toured path visits every
// view, but many of its waypoints see nothing the others miss, and cutting
// them out shortens the flight without losing coverage.
//
// Frames: W, metres. Reentrant as long as the checker's map is not written
// meanwhile.

#include <functional>
#include <vector>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// fixed, for each waypoint i in turn take the farthest later waypoint j > i + 1
/// such that the straight segment i -> j is free (UnknownPolicy::kBlocked) and
/// the path without the waypoints between still satisfies `keeps_coverage`, and
/// cut them out (j = i + 2 drops one waypoint); repeat the pass until it
/// changes nothing. The length never grows and the result stays flyable when
/// the input was.
std::vector<Pose4> shortenPath(const std::vector<Pose4>& path,
                               const std::function<bool(const std::vector<Pose4>&)>& keeps_coverage,
                               const CollisionChecker& checker);

}  // namespace surfscout
