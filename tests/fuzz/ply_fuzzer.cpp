// The PLY reader (surface points, and the header check that guards assimp)
// on arbitrary bytes.
#include "fuzz_input.hpp"
#include "surfscout/sdk/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = surfscout::fuzz::asFile(data, size, ".ply");
  try {
    surfscout::readSurfacePly(file);
  } catch (const surfscout::InputError&) {
  }
  try {
    surfscout::checkPlyCounts(file);
  } catch (const surfscout::InputError&) {
  }
  return 0;
}
