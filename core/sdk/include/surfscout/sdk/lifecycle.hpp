#pragma once
// Explicit plugin lifecycle: constructed from validated parameters, then set up
// with collaborators, then used. Calls out of that order throw LifecycleError
// instead of touching uninitialised state.

#include <stdexcept>
#include <string>

#include "surfscout/sdk/errors.hpp"

namespace surfscout {

/// A call out of the documented order (a plugin used before setup()).
class LifecycleError : public MisuseError {
 public:
  using MisuseError::MisuseError;
};

/// Tracks whether setup() has run. Implementations call markSetUp() at the end of
/// a successful setup() and requireSetUp("method") at the top of every use.
class Lifecycle {
 public:
  explicit Lifecycle(std::string owner) : owner_(std::move(owner)) {}
  void markSetUp();
  void requireSetUp(const char* method) const;
  /// For setup(): a second call is an error, not a silent re-initialisation.
  void requireNotSetUp(const char* method) const;

 private:
  std::string owner_;
  bool set_up_ = false;
};

}  // namespace surfscout
