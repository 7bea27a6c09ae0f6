// The YAML config loader and validator on arbitrary text: the whole tree is
// checked against the experiment schema; with no plugin loaded, every plugin
// section is an error to report, never a crash.
#include "fuzz_input.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/experiment_schema.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const surfscout::ParamSpecs schema = surfscout::experimentSchema();
  surfscout::PluginHost host;
  try {
    surfscout::loadConfigText(surfscout::fuzz::asText(data, size), "fuzz.yaml", {}, schema, host);
  } catch (const surfscout::InputError&) {
  }
  return 0;
}
