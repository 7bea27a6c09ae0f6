// The sweep-file reader on arbitrary text (its config files need not exist:
// that is one more error to report).
#include "fuzz_input.hpp"
#include "surfscout/experiments/sweep_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    surfscout::loadSweepText(surfscout::fuzz::asText(data, size), "fuzz_sweep.yaml",
                             std::filesystem::temp_directory_path());
  } catch (const surfscout::InputError&) {
  }
  return 0;
}
