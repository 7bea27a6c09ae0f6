#include <cstdio>
#include <iostream>

#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

// Prints while it registers, as a plugin left with debug output does: the
// output must not land in what `surfscout plugins --json` writes to stdout.
SURFSCOUT_PLUGIN(registry) {
  std::printf("printf while registering\n");
  std::cout << "std::cout while registering" << std::endl;
  registry.add<surfscout::Sampler>("test_printing_sampler", "prints while registering",
                                   surfscout::test::testSamplerSpecs(),
                                   [](const surfscout::ParamSet&) {
                                     return std::make_unique<surfscout::test::RootOnlySampler>();
                                   });
}
