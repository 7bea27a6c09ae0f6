// A planner that wants the true free space: it must not compile against the SDK.
#include <surfscout/eval/ground_truth.hpp>
#include <surfscout/sdk/plugin_api.hpp>

SURFSCOUT_PLUGIN(registry) { (void)registry; }
