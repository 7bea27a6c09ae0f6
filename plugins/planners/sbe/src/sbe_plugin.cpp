// `sbe` (Song & Jo, ICRA 2018) and `online_insp` (Song & Jo, ICRA 2017): one
// exploration loop, with or without the sector order and the surface part.
#include "inspection_explorer.hpp"
#include "surfscout/sdk/plugin_api.hpp"

SURFSCOUT_PLUGIN(registry) {
  using surfscout::InspectionExplorer;
  using surfscout::ParamSet;
  registry.add<surfscout::Planner>(
      "sbe",
      "Surface-based exploration (Song & Jo 2018): sector order, RRT goal, local inspection "
      "of low-confidence surfaces and frontiers",
      surfscout::explorerParamSpecs(true, true),
      [](const ParamSet& p) { return std::make_unique<InspectionExplorer>("sbe", p, true, true); });
  registry.add<surfscout::Planner>(
      "online_insp",
      "Online inspection exploration (Song & Jo 2017): RRT goal, frontier-only local inspection "
      "path",
      surfscout::explorerParamSpecs(false, false), [](const ParamSet& p) {
        return std::make_unique<InspectionExplorer>("online_insp", p, false, false);
      });
}
