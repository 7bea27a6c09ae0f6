// The TSPLIB / GTSP-LIB reader on arbitrary text.
#include "fuzz_input.hpp"
#include "surfscout/sdk/tsplib.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    surfscout::readTsplib(surfscout::fuzz::asFile(data, size, ".gtsp"));
  } catch (const surfscout::InputError&) {
  }
  return 0;
}
