#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

// Registers the name of a built-in sampler: surfscout loads the built-in first
// and refuses this library, so its conformance run must fail too.
SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::Sampler>("rrt", "clashes with the built-in rrt sampler",
                                   surfscout::test::testSamplerSpecs(),
                                   [](const surfscout::ParamSet&) {
                                     return std::make_unique<surfscout::test::RootOnlySampler>();
                                   });
}
