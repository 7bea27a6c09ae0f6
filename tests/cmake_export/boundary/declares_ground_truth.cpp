// A planner that copied a declaration of the referee's out of the source
// tree: it compiles against the SDK (the types are the SDK's), but must not
// link, since a plugin links the SDK alone.
#include <surfscout/sdk/plugin_api.hpp>
#include <surfscout/sdk/types.hpp>

namespace surfscout {
double areaInBox(const TriangleMesh& mesh_W, const Aabb& box_W);  // in libsurfscout_eval
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  (void)registry;
  const surfscout::TriangleMesh mesh;
  (void)surfscout::areaInBox(mesh, surfscout::Aabb{});
}
