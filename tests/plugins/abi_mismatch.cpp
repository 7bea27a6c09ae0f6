#include "surfscout/sdk/plugin_api.hpp"

extern "C" SURFSCOUT_PLUGIN_EXPORT int surfscout_plugin_abi_version() { return 999; }
extern "C" SURFSCOUT_PLUGIN_EXPORT void surfscout_register_plugins(surfscout::Registry&) {}
