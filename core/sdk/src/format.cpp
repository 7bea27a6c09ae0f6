#include "surfscout/sdk/format.hpp"

#include <sstream>

namespace surfscout {

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string formatList(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i > 0 ? ", " : "") + formatNumber(values[i]);
  }
  return text + "]";
}

std::string formatPoint(const Vec3& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
}

std::string formatBox(const Aabb& box) {
  return "[" + formatPoint(box.min) + ", " + formatPoint(box.max) + "]";
}

}  // namespace surfscout
