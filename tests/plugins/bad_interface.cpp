#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

namespace {
// Misspelled interface name: the registry must refuse it.
struct Samplr : surfscout::test::RootOnlySampler {
  static constexpr const char* kInterfaceName = "samplr";
};
}  // namespace

SURFSCOUT_PLUGIN(registry) {
  registry.add<Samplr>("typo", "wrong interface", surfscout::ParamSpecs{},
                       [](const surfscout::ParamSet&) { return std::make_unique<Samplr>(); });
}
