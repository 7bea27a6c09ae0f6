#pragma once
// Explicit plugin lifecycle: constructed from validated parameters, then set up
// with collaborators, then used. Calls out of that order throw LifecycleError
// instead of touching uninitialised state.

#include <stdexcept>
#include <string>

namespace surfscout {

class LifecycleError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Tracks whether setup() has run. Implementations call markSetUp() at the end of
/// a successful setup() and requireSetUp("method") at the top of every use.
class Lifecycle {
 public:
  explicit Lifecycle(std::string owner) : owner_(std::move(owner)) {}
  bool isSetUp() const { return set_up_; }
  void markSetUp();
  void requireSetUp(const char* method) const;
  /// For setup(): a second call is an error, not a silent re-initialisation.
  void requireNotSetUp(const char* method) const;

 private:
  std::string owner_;
  bool set_up_ = false;
};

}  // namespace surfscout
