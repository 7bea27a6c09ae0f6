#include "surfscout/sdk/plugin_api.hpp"

extern "C" SURFSCOUT_PLUGIN_EXPORT int surfscout_plugin_abi_version() {
  return surfscout::kPluginAbiVersion;
}
