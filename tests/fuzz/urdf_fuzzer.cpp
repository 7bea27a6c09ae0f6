// The URDF loader (urdfdom behind surfscout's own checks) on arbitrary bytes.
#include "fuzz_input.hpp"
#include "surfscout/sim/robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    surfscout::loadRobotUrdf(surfscout::fuzz::asFile(data, size, ".urdf"));
  } catch (const surfscout::InputError&) {
  }
  return 0;
}
