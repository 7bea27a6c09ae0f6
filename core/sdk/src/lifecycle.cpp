#include "surfscout/sdk/lifecycle.hpp"

namespace surfscout {

void Lifecycle::markSetUp() { set_up_ = true; }

void Lifecycle::requireSetUp(const char* method) const {
  if (!set_up_) {
    throw LifecycleError(owner_ + "::" + method + "() called before setup()");
  }
}

void Lifecycle::requireNotSetUp(const char* method) const {
  if (set_up_) {
    throw LifecycleError(owner_ + "::" + method + "() called twice; create a new instance instead");
  }
}

}  // namespace surfscout
