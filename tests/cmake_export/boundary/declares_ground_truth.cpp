// A planner that found the referee's header on its own and calls into it: it
// compiles, but must not link, since a plugin links the SDK alone.
#include <surfscout/eval/ground_truth.hpp>
#include <surfscout/sdk/plugin_api.hpp>

namespace {

std::size_t trueFreeVoxels() {
  const surfscout::TriangleMesh mesh;
  const surfscout::Aabb box{surfscout::Vec3::Zero(), surfscout::Vec3::Ones()};
  return surfscout::computeFreeSpace(mesh, box, surfscout::Vec3::Constant(0.5), 0.5).free_count;
}

}  // namespace

SURFSCOUT_PLUGIN(registry) {
  (void)registry;
  (void)trueFreeVoxels();
}
