#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::Sampler>("test_sampler", "clashes with libtest_good.so",
                                   surfscout::test::testSamplerSpecs(),
                                   [](const surfscout::ParamSet&) {
                                     return std::make_unique<surfscout::test::RootOnlySampler>();
                                   });
}
