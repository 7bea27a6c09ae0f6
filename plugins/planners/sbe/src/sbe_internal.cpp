#include "sbe_internal.hpp"

#include <numbers>
#include <sstream>
#include <stdexcept>

namespace surfscout::sbe_internal {

void require(bool ok, const std::string& key, double value, const std::string& rule) {
  if (ok) return;
  std::ostringstream message;
  message << key << " = " << value << ": " << rule;
  throw std::invalid_argument(message.str());
}

std::string fmt1(double v) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << v;
  return out.str();
}

}  // namespace surfscout::sbe_internal
