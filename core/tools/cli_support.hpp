#pragma once
// What every surfscout subcommand shares: the exit code of bad input, the
// error type for it, and how numbers appear in messages.
#include <sstream>
#include <stdexcept>
#include <string>

namespace surfscout::cli {

/// Bad input (config, mesh, file, command line): the message names it; exit 2.
inline constexpr int kExitBadInput = 2;

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The shortest text of a number as a user typed it (default stream format).
inline std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace surfscout::cli
