#pragma once
// The two kinds of error that cross the plugin boundary, and the bases of
// every error class in surfscout. Which base an error derives from decides
// what the command line does with it (surfscout/host/error_report.hpp), so
// that no chain of catch clauses has to be ordered to get it right:
//   InputError   the user's input breaks a rule (a config value, a mesh, a
//                URDF, a PLY, a results folder, a command line): the message
//                names the file, key or value and the rule; exit code 2.
//   MisuseError  code broke the SDK's contract (read a parameter it never
//                declared, called a plugin out of order): a bug to report to
//                the plugin's author, never the user's to fix; exit code 3.
// Anything else a plugin throws is a plugin failure (exit code 3), named by
// the config slot and the call it came from.

#include <stdexcept>
#include <string>

namespace surfscout {

class InputError : public std::runtime_error {
 public:
  /// `kind` prefixes the message on the command line ("scene error"); empty
  /// when the message names its source already (a config file's diagnostics).
  InputError(std::string kind, const std::string& message)
      : std::runtime_error(message), kind_(std::move(kind)) {}
  explicit InputError(const std::string& message) : InputError("", message) {}

  const std::string& kind() const noexcept { return kind_; }

 private:
  std::string kind_;
};

/// A scene that cannot be used: a mesh file, a box, a start, a triangle.
class SceneError : public InputError {
 public:
  explicit SceneError(const std::string& message) : InputError("scene error", message) {}
};

class MisuseError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace surfscout
