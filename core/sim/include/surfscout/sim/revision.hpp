#pragma once
// What build wrote a result: recorded in every metrics.json and
// config.resolved.yaml, and printed by `surfscout --version`.

#include <string>

namespace surfscout {

/// Version and git revision of this build, e.g. "0.1.0 (a1b2c3d4e5f6)".
std::string versionString();
std::string gitRevision();

}  // namespace surfscout
