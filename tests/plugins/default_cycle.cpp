#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

// Two samplers whose nested-sampler defaults name each other: each is a valid
// declaration alone, together their defaults nest without end.
SURFSCOUT_PLUGIN(registry) {
  for (const auto& [name, next] :
       {std::pair{"cycle_a", "cycle_b"}, std::pair{"cycle_b", "cycle_a"}}) {
    surfscout::ParamSpecs specs;
    specs.plugin("next", "sampler", next, "The other one");
    registry.add<surfscout::Sampler>(name, "half of a default cycle", specs,
                                     [](const surfscout::ParamSet&) {
                                       return std::make_unique<surfscout::test::RootOnlySampler>();
                                     });
  }
}
