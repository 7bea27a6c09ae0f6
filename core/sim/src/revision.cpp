#include "surfscout/sim/revision.hpp"

#include "surfscout/git_revision.hpp"

namespace surfscout {

std::string gitRevision() { return SURFSCOUT_GIT_REVISION; }

std::string versionString() {
  return std::string(SURFSCOUT_VERSION) + " (" + SURFSCOUT_GIT_REVISION + ")";
}

}  // namespace surfscout
