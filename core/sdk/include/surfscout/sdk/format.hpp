#pragma once
// How numbers, lists, points and boxes appear in messages: as a user would
// write them in a config (the default stream format, 6 significant digits),
// so that an error names a value the way the user gave it.

#include <string>
#include <vector>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

std::string formatNumber(double value);
/// "[1, 2.5, 3]"
std::string formatList(const std::vector<double>& values);
/// "(x, y, z)"
std::string formatPoint(const Vec3& p);
/// "[(xmin, ymin, zmin), (xmax, ymax, zmax)]"
std::string formatBox(const Aabb& box);

}  // namespace surfscout
