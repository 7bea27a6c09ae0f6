#include <stdexcept>

#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

SURFSCOUT_PLUGIN(registry) {
  // The first plugin registers fine; the throw must discard it too.
  registry.add<surfscout::Sampler>("half_registered", "never visible",
                                   surfscout::test::testSamplerSpecs(),
                                   [](const surfscout::ParamSet&) {
                                     return std::make_unique<surfscout::test::RootOnlySampler>();
                                   });
  throw std::runtime_error("license server unreachable");
}
