#pragma once
// VolumetricMap: probabilistic occupancy of the box, the robot's only knowledge
// of free space. Cells are cubes of resolution() metres.
//
// Lifecycle: construct(params) -> setup(box) -> integrate()/queries; reset()
// returns to the empty-but-set-up state. Frames: everything in W, metres.
// Thread safety: const queries may run concurrently with each other, never with
// integrate() or reset().

#include <filesystem>
#include <vector>

#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

enum class CellState { kUnknown, kFree, kOccupied };

struct MapCell {
  Vec3 center_W;
  double size_m = 0;
  CellState state = CellState::kUnknown;
};

/// A connected group of frontier cells (known free cells touching unknown space).
struct FrontierCluster {
  Vec3 center_W;
  std::vector<Vec3> cells_W;
};

class VolumetricMap {
 public:
  static constexpr const char* kInterfaceName = "volumetric_map";
  virtual ~VolumetricMap() = default;

  /// Fixes the mapped box; cells outside it stay unknown forever. Throws
  /// SceneError for a box the map cannot hold (no cell centre inside it,
  /// beyond the map's coordinate range): the box is the user's.
  virtual void setup(const Aabb& box_W) = 0;
  virtual double resolution() const = 0;
  /// Inserts one depth frame: rays clear free space up to their return (or up
  /// to the max range for no-return pixels) and mark the return occupied.
  virtual void integrate(const DepthImage& frame) = 0;
  /// Declares every cell whose centre lies in region_W (clipped to the box) free
  /// without sensing it. The run loop does this once for the robot's own volume
  /// at the start: the robot is there, so that space is free, but the camera
  /// (min range, limited vertical field of view) never sees it.
  virtual void markFree(const Aabb& region_W) = 0;
  virtual CellState state(const Vec3& p_W) const = 0;
  /// Every finest-resolution cell whose centre lies in `region_W` (clipped to the box).
  virtual std::vector<MapCell> cells(const Aabb& region_W) const = 0;
  virtual std::vector<FrontierCluster> frontierClusters(const Aabb& region_W) const = 0;
  /// Volume (m^3) of unknown cells inside region_W that the sensor would see from
  /// configuration q, by ray casting through the frustum; occupied cells block.
  virtual double visibleUnknownVolume(const Pose4& q, const SensorModel& sensor,
                                      const Aabb& region_W) const = 0;
  virtual void save(const std::filesystem::path& file) const = 0;
  virtual void reset() = 0;
};

}  // namespace surfscout
