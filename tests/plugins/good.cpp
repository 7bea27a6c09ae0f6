#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::Sampler>("test_sampler", "root-only sampler for tests",
                                   surfscout::test::testSamplerSpecs(),
                                   [](const surfscout::ParamSet&) {
                                     return std::make_unique<surfscout::test::RootOnlySampler>();
                                   });
}
