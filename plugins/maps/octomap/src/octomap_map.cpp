// VolumetricMap "octomap": an OctoMap occupancy octree (Hornung et al. 2013)
// restricted to the exploration box. Choices are explained in docs/maps.md.

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"

namespace surfscout {
namespace {

using octomap::KeySet;
using octomap::OcTreeKey;

octomap::point3d toPoint(const Vec3& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

/// Inclusive range of finest-level keys whose cell centres lie in a box. Ints,
/// not OctoMap's uint16 keys, so that empty ranges (hi < lo) do not wrap.
struct KeyRange {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{-1, -1, -1};

  bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
  bool contains(const OcTreeKey& key) const { return contains(key[0], key[1], key[2]); }
  bool contains(int x, int y, int z) const {
    return x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
  }
  std::size_t count(int a) const { return static_cast<std::size_t>(hi[a] - lo[a] + 1); }
  /// Row-major index (x fastest) of a key inside the range.
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z - lo[2]) * count(1) + static_cast<std::size_t>(y - lo[1])) *
               count(0) +
           static_cast<std::size_t>(x - lo[0]);
  }
  OcTreeKey minKey() const { return OcTreeKey(lo[0], lo[1], lo[2]); }
  OcTreeKey maxKey() const { return OcTreeKey(hi[0], hi[1], hi[2]); }
};

/// The caller guarantees `box` lies inside the tree's coordinate range.
KeyRange centreKeyRange(const octomap::OcTree& tree, const Aabb& box) {
  KeyRange range;
  if (box.empty()) return range;
  for (int a = 0; a < 3; ++a) {
    int lo = tree.coordToKey(box.min[a]);
    if (tree.keyToCoord(static_cast<octomap::key_type>(lo)) < box.min[a]) ++lo;
    int hi = tree.coordToKey(box.max[a]);
    if (tree.keyToCoord(static_cast<octomap::key_type>(hi)) > box.max[a]) --hi;
    range.lo[a] = lo;
    range.hi[a] = hi;
  }
  return range;
}

/// States of every finest cell of a non-empty key range, filled in one pass over
/// the octree's leaves (a pruned leaf fills its whole block).
class DenseStates {
 public:
  DenseStates(const octomap::OcTree& tree, const KeyRange& range)
      : range_(range),
        states_(range.count(0) * range.count(1) * range.count(2), CellState::kUnknown) {
    const int depth = static_cast<int>(tree.getTreeDepth());
    for (auto it = tree.begin_leafs_bbx(range.minKey(), range.maxKey()), end = tree.end_leafs_bbx();
         it != end; ++it) {
      const CellState state = tree.isNodeOccupied(*it) ? CellState::kOccupied : CellState::kFree;
      const OcTreeKey base = it.getIndexKey();
      const int size = 1 << (depth - static_cast<int>(it.getDepth()));
      std::array<int, 3> lo{}, hi{};
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::max<int>(base[a], range.lo[a]);
        hi[a] = std::min<int>(base[a] + size - 1, range.hi[a]);
      }
      for (int z = lo[2]; z <= hi[2]; ++z) {
        for (int y = lo[1]; y <= hi[1]; ++y) {
          for (int x = lo[0]; x <= hi[0]; ++x) states_[range.index(x, y, z)] = state;
        }
      }
    }
  }

  std::size_t size() const { return states_.size(); }
  CellState at(int x, int y, int z) const { return states_[range_.index(x, y, z)]; }

 private:
  KeyRange range_;
  std::vector<CellState> states_;
};

ParamSpecs octomapSpecs() {
  ParamSpecs specs;
  specs.real("resolution_m", 0.3, 0.01, 10.0, "m", "edge length of the finest cells")
      .real("prob_hit", 0.7, 0.5, 0.999, "", "occupancy probability of a return's cell")
      .real("prob_miss", 0.4, 0.001, 0.5, "", "occupancy probability of a cell a ray passes")
      .real("clamp_min", 0.12, 0.001, 0.999, "", "lower clamping bound of occupancy probability")
      .real("clamp_max", 0.97, 0.001, 0.999, "", "upper clamping bound of occupancy probability")
      .real("occupancy_threshold", 0.5, 0.001, 0.999, "",
            "cells above this probability are occupied, below it free")
      .boolean("keep_occupied", true,
               "rays never free a cell that is occupied: in a static world a cell with a "
               "return holds surface, and rays grazing a wall pass through the corners of its "
               "cells without hitting it, which otherwise carves thin walls away")
      .boolean("discretize", true,
               "cast one ray per endpoint cell instead of one per pixel (much faster, "
               "nearly identical map)")
      .integer("max_gain_rays_h", 24, 1, 1024, "",
               "horizontal rays cast through the frustum by visibleUnknownVolume")
      .integer("max_gain_rays_v", 16, 1, 1024, "",
               "vertical rays cast through the frustum by visibleUnknownVolume")
      .integer("frontier_min_cluster_size", 3, 1, 1000000, "",
               "frontier clusters with fewer cells are dropped");
  return specs;
}

/// Not thread safe for integrate()/reset(); const queries only read the tree and
/// use call-local scratch, so they may run concurrently with each other.
class OctomapMap final : public VolumetricMap {
 public:
  explicit OctomapMap(const ParamSet& params)
      : tree_(params.getDouble("resolution_m")),
        discretize_(params.getBool("discretize")),
        keep_occupied_(params.getBool("keep_occupied")),
        gain_rays_h_(static_cast<int>(params.getInt("max_gain_rays_h"))),
        gain_rays_v_(static_cast<int>(params.getInt("max_gain_rays_v"))),
        frontier_min_cluster_size_(
            static_cast<std::size_t>(params.getInt("frontier_min_cluster_size"))) {
    const double clamp_min = params.getDouble("clamp_min");
    const double clamp_max = params.getDouble("clamp_max");
    const double threshold = params.getDouble("occupancy_threshold");
    if (!(clamp_min < threshold && threshold < clamp_max)) {
      std::ostringstream out;
      out << params.owner << ".occupancy_threshold = " << threshold
          << ": must lie strictly between clamp_min (" << clamp_min << ") and clamp_max ("
          << clamp_max << "), otherwise cells could never become free or occupied";
      throw ParamError(out.str());
    }
    tree_.setProbHit(params.getDouble("prob_hit"));
    tree_.setProbMiss(params.getDouble("prob_miss"));
    tree_.setClampingThresMin(clamp_min);
    tree_.setClampingThresMax(clamp_max);
    tree_.setOccupancyThres(threshold);
  }

  // OcTreeKey holds 16 bits per axis, centred on the origin.
  static constexpr double kKeyHalfRange = 32768;

  void setup(const Aabb& box_W) override {
    lifecycle_.requireNotSetUp("setup");
    OcTreeKey ignored;
    // The box is the user's (scene.box_min_m/box_max_m): a scene error, exit 2.
    if (box_W.empty() || !tree_.coordToKeyChecked(toPoint(box_W.min), ignored) ||
        !tree_.coordToKeyChecked(toPoint(box_W.max), ignored)) {
      throw SceneError("scene.box_min_m/box_max_m: the box " + formatBox(box_W) +
                       " is empty or exceeds the octree's coordinate range (+-" +
                       formatNumber(kKeyHalfRange * tree_.getResolution()) +
                       " m at map.resolution_m " + formatNumber(tree_.getResolution()) + ")");
    }
    box_keys_ = centreKeyRange(tree_, box_W);
    if (box_keys_.empty()) {
      throw SceneError("scene.box_min_m/box_max_m: the box " + formatBox(box_W) +
                       " is thinner than one map cell (map.resolution_m " +
                       formatNumber(tree_.getResolution()) +
                       ") along some axis: it contains no cell centre");
    }
    box_W_ = box_W;
    lifecycle_.markSetUp();
  }

  double resolution() const override {
    lifecycle_.requireSetUp("resolution");
    return tree_.getResolution();
  }

  void integrate(const DepthImage& frame) override {
    lifecycle_.requireSetUp("integrate");
    const CameraIntrinsics& intrinsics = frame.intrinsics;
    if (intrinsics.width <= 0 || intrinsics.height <= 0 ||
        frame.depth_m.size() != static_cast<std::size_t>(intrinsics.width) *
                                    static_cast<std::size_t>(intrinsics.height)) {
      throw std::invalid_argument(
          "OctomapMap::integrate(): frame at t = " + std::to_string(frame.stamp_s) + " s holds " +
          std::to_string(frame.depth_m.size()) + " depths for a " +
          std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height) + " image");
    }
    // Member buffers: a 640x480 frame is megabytes of points, and reusing their
    // capacity avoids fresh pages (and page faults) every frame.
    octomap::Pointcloud& returns_W = returns_W_;
    octomap::Pointcloud& misses_W = misses_W_;
    returns_W.clear();
    misses_W.clear();
    returns_W.reserve(frame.depth_m.size());
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u) {
        const float depth = frame.at(u, v);
        const Vec3 ray_C = frame.rayAtUnitDepth(u, v);
        if (depth == DepthImage::kNoReturn) {
          misses_W.push_back(toPoint(frame.T_W_C * (ray_C * frame.max_range_m)));
        } else if (depth > 0.0f && std::isfinite(depth)) {
          returns_W.push_back(toPoint(frame.T_W_C * (ray_C * static_cast<double>(depth))));
        }
        // Any other value (NaN, non-positive) breaks the DepthImage contract and
        // carries no usable geometry, so the pixel is skipped.
      }
    }
    const octomap::point3d origin_W = toPoint(frame.T_W_C.translation());

    // OctoMap's own update sets (occupied endpoints win over free cells) are
    // computed without its BBX mode, which drops a ray entirely when its endpoint
    // is outside the box and so loses the free space the ray crossed inside it.
    // Filtering the keys by box_keys_ clips exactly instead: the box is convex.
    KeySet free_keys, occupied_keys, miss_free_keys, miss_end_keys;
    computeUpdate(returns_W, origin_W, free_keys, occupied_keys);
    computeUpdate(misses_W, origin_W, miss_free_keys, miss_end_keys);
    // A no-return ray's end cell at max range was passed through, not hit.
    for (const KeySet* keys : {&miss_free_keys, &miss_end_keys}) {
      for (const OcTreeKey& key : *keys) {
        if (occupied_keys.count(key) == 0) free_keys.insert(key);
      }
    }
    // Not lazy: updating inner nodes and pruning along each update's path costs
    // O(depth), while lazy updates need updateInnerOccupancy() and prune(), two
    // passes over the whole tree every frame (2.5x slower in a 50x32x12 m box).
    constexpr bool kLazyEval = false;
    for (const OcTreeKey& key : free_keys) {
      if (!box_keys_.contains(key)) continue;
      if (keep_occupied_) {
        const octomap::OcTreeNode* node = tree_.search(key);
        if (node && tree_.isNodeOccupied(node)) continue;
      }
      tree_.updateNode(key, false, kLazyEval);
    }
    for (const OcTreeKey& key : occupied_keys) {
      if (box_keys_.contains(key)) tree_.updateNode(key, true, kLazyEval);
    }
  }

  void markFree(const Aabb& region_W) override {
    lifecycle_.requireSetUp("markFree");
    const KeyRange region = regionKeys(region_W);
    if (region.empty()) return;
    // Clamped free, as if observed free many times: no single return undoes it by chance.
    const float free_log_odds = tree_.getClampingThresMinLog();
    for (int z = region.lo[2]; z <= region.hi[2]; ++z) {
      for (int y = region.lo[1]; y <= region.hi[1]; ++y) {
        for (int x = region.lo[0]; x <= region.hi[0]; ++x) {
          tree_.setNodeValue(OcTreeKey(x, y, z), free_log_odds, /*lazy_eval=*/false);
        }
      }
    }
  }

  CellState state(const Vec3& p_W) const override {
    lifecycle_.requireSetUp("state");
    if (!box_W_.contains(p_W)) return CellState::kUnknown;
    const OcTreeKey key = tree_.coordToKey(toPoint(p_W));
    if (!box_keys_.contains(key)) return CellState::kUnknown;
    return stateOf(key);
  }

  std::vector<MapCell> cells(const Aabb& region_W) const override {
    lifecycle_.requireSetUp("cells");
    const KeyRange region = regionKeys(region_W);
    if (region.empty()) return {};
    const DenseStates states(tree_, region);
    std::vector<MapCell> result;
    result.reserve(states.size());
    const double size_m = tree_.getResolution();
    for (int z = region.lo[2]; z <= region.hi[2]; ++z) {
      for (int y = region.lo[1]; y <= region.hi[1]; ++y) {
        for (int x = region.lo[0]; x <= region.hi[0]; ++x) {
          result.push_back(MapCell{centre(OcTreeKey(x, y, z)), size_m, states.at(x, y, z)});
        }
      }
    }
    return result;
  }

  std::vector<FrontierCluster> frontierClusters(const Aabb& region_W) const override {
    lifecycle_.requireSetUp("frontierClusters");
    const KeyRange region = regionKeys(region_W);
    if (region.empty()) return {};
    // Dense states of the region plus the one-cell margin its border cells'
    // neighbours lie in, clipped to the box (outside it, unknown never makes a
    // frontier). One pass over the leaves fills it, and each neighbour test is
    // then an array look-up instead of a root-to-leaf search (5x faster on a
    // well-explored 50x32x12 m box than searching the faces of every leaf).
    KeyRange grown = region;
    for (int a = 0; a < 3; ++a) {
      grown.lo[a] = std::max(region.lo[a] - 1, box_keys_.lo[a]);
      grown.hi[a] = std::min(region.hi[a] + 1, box_keys_.hi[a]);
    }
    const DenseStates states(tree_, grown);
    constexpr std::array<std::array<int, 3>, 6> kFaces{
        {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}};
    std::vector<OcTreeKey> frontier;
    for (int z = region.lo[2]; z <= region.hi[2]; ++z) {
      for (int y = region.lo[1]; y <= region.hi[1]; ++y) {
        for (int x = region.lo[0]; x <= region.hi[0]; ++x) {
          if (states.at(x, y, z) != CellState::kFree) continue;
          const bool touches_unknown =
              std::any_of(kFaces.begin(), kFaces.end(), [&](const auto& d) {
                const int nx = x + d[0], ny = y + d[1], nz = z + d[2];
                return grown.contains(nx, ny, nz) && states.at(nx, ny, nz) == CellState::kUnknown;
              });
          if (touches_unknown) frontier.emplace_back(x, y, z);
        }
      }
    }
    return cluster(frontier, region);
  }

  double visibleUnknownVolume(const Pose4& q, const SensorModel& sensor,
                              const Aabb& region_W) const override {
    lifecycle_.requireSetUp("visibleUnknownVolume");
    if (!(sensor.fov_horizontal_rad > 0 && sensor.fov_horizontal_rad < std::numbers::pi &&
          sensor.fov_vertical_rad > 0 && sensor.fov_vertical_rad < std::numbers::pi &&
          sensor.min_range_m >= 0 && sensor.max_range_m > sensor.min_range_m)) {
      std::ostringstream out;
      out << "OctomapMap::visibleUnknownVolume(): sensor model fov " << sensor.fov_horizontal_rad
          << " x " << sensor.fov_vertical_rad << " rad, range [" << sensor.min_range_m << ", "
          << sensor.max_range_m << "] m: need fovs in (0, pi) and 0 <= min range < max range";
      throw std::invalid_argument(out.str());
    }
    const KeyRange region = regionKeys(region_W);
    if (region.empty()) return 0.0;
    const Transform T_W_C = q.transform() * sensor.T_B_C;
    const Transform T_C_W = T_W_C.inverse();
    const octomap::point3d origin_W = toPoint(T_W_C.translation());
    const double tan_h = std::tan(0.5 * sensor.fov_horizontal_rad);
    const double tan_v = std::tan(0.5 * sensor.fov_vertical_rad);

    KeySet counted;
    // Returns false when the ray is blocked by `key`.
    const auto visit = [&](const OcTreeKey& key) {
      // Outside the box everything is unknown forever: nothing blocks, nothing counts.
      if (!box_keys_.contains(key)) return true;
      if (const octomap::OcTreeNode* node = tree_.search(key)) return !tree_.isNodeOccupied(node);
      if (region.contains(key)) {
        const double z_C = (T_C_W * centre(key)).z();
        if (z_C >= sensor.min_range_m && z_C <= sensor.max_range_m) counted.insert(key);
      }
      return true;
    };
    octomap::KeyRay ray;
    for (int j = 0; j < gain_rays_v_; ++j) {
      for (int i = 0; i < gain_rays_h_; ++i) {
        // Rays through the centres of a regular grid on the image plane, like pixels.
        const Vec3 ray_C(tan_h * ((2.0 * i + 1.0) / gain_rays_h_ - 1.0),
                         tan_v * ((2.0 * j + 1.0) / gain_rays_v_ - 1.0), 1.0);
        const octomap::point3d end_W = toPoint(T_W_C * (ray_C * sensor.max_range_m));
        if (!tree_.computeRayKeys(origin_W, end_W, ray)) continue;
        const bool blocked =
            std::any_of(ray.begin(), ray.end(), [&](const OcTreeKey& key) { return !visit(key); });
        if (!blocked) visit(tree_.coordToKey(end_W));
      }
    }
    const double res = tree_.getResolution();
    return static_cast<double>(counted.size()) * res * res * res;
  }

  void save(const std::filesystem::path& file) const override {
    lifecycle_.requireSetUp("save");
    if (!tree_.writeBinaryConst(file.string())) {
      throw std::runtime_error("OctomapMap::save(): cannot write the map to '" + file.string() +
                               "'");
    }
  }

  void reset() override {
    lifecycle_.requireSetUp("reset");
    tree_.clear();
  }

 private:
  void computeUpdate(const octomap::Pointcloud& points_W, const octomap::point3d& origin_W,
                     KeySet& free_keys, KeySet& end_keys) {
    // No max range: returns are trusted up to where the sensor put them, and
    // no-return endpoints already sit at the max range.
    constexpr double kNoMaxRange = -1.0;
    if (discretize_) {
      tree_.computeDiscreteUpdate(points_W, origin_W, free_keys, end_keys, kNoMaxRange);
    } else {
      tree_.computeUpdate(points_W, origin_W, free_keys, end_keys, kNoMaxRange);
    }
  }

  KeyRange regionKeys(const Aabb& region_W) const {
    return centreKeyRange(tree_, region_W.intersection(box_W_));
  }

  Vec3 centre(const OcTreeKey& key) const {
    return Vec3(tree_.keyToCoord(key[0]), tree_.keyToCoord(key[1]), tree_.keyToCoord(key[2]));
  }

  CellState stateOf(const OcTreeKey& key) const {
    const octomap::OcTreeNode* node = tree_.search(key);
    if (node == nullptr) return CellState::kUnknown;
    return tree_.isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
  }

  /// 26-connected components of `frontier` (cells of `region`, in index order),
  /// seeded in that order so the result is deterministic. center_W is the
  /// cluster cell nearest the cells' mean: the mean of a curved cluster (an L
  /// round a corner, a shell round a frustum) can fall into occupied or unknown
  /// space, a cluster cell is known free by definition.
  std::vector<FrontierCluster> cluster(const std::vector<OcTreeKey>& frontier,
                                       const KeyRange& region) const {
    enum class Mark : unsigned char { kNone, kFrontier, kVisited };
    std::vector<Mark> marks(region.count(0) * region.count(1) * region.count(2), Mark::kNone);
    for (const OcTreeKey& key : frontier)
      marks[region.index(key[0], key[1], key[2])] = Mark::kFrontier;
    std::vector<FrontierCluster> clusters;
    std::vector<OcTreeKey> members;
    for (const OcTreeKey& seed : frontier) {
      Mark& seed_mark = marks[region.index(seed[0], seed[1], seed[2])];
      if (seed_mark == Mark::kVisited) continue;
      seed_mark = Mark::kVisited;
      members.assign(1, seed);
      for (std::size_t next = 0; next < members.size(); ++next) {
        const OcTreeKey key = members[next];
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = key[0] + dx, y = key[1] + dy, z = key[2] + dz;
              if (!region.contains(x, y, z)) continue;
              Mark& mark = marks[region.index(x, y, z)];
              if (mark != Mark::kFrontier) continue;
              mark = Mark::kVisited;
              members.emplace_back(x, y, z);
            }
          }
        }
      }
      if (members.size() < frontier_min_cluster_size_) continue;
      FrontierCluster result;
      result.cells_W.reserve(members.size());
      Vec3 mean_W = Vec3::Zero();
      for (const OcTreeKey& key : members) {
        result.cells_W.push_back(centre(key));
        mean_W += result.cells_W.back();
      }
      mean_W /= static_cast<double>(members.size());
      result.center_W = *std::min_element(
          result.cells_W.begin(), result.cells_W.end(), [&](const Vec3& a, const Vec3& b) {
            return (a - mean_W).squaredNorm() < (b - mean_W).squaredNorm();
          });
      clusters.push_back(std::move(result));
    }
    return clusters;
  }

  Lifecycle lifecycle_{"OctomapMap"};
  octomap::OcTree tree_;
  bool discretize_;
  bool keep_occupied_;
  int gain_rays_h_;
  int gain_rays_v_;
  std::size_t frontier_min_cluster_size_;
  Aabb box_W_;
  KeyRange box_keys_;
  octomap::Pointcloud returns_W_;  // scratch of integrate()
  octomap::Pointcloud misses_W_;   // scratch of integrate()
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::VolumetricMap>(
      "octomap",
      "OctoMap occupancy octree over the exploration box: probabilistic free/occupied/unknown "
      "cells, frontier clusters and ray-cast visible unknown volume",
      surfscout::octomapSpecs(), [](const surfscout::ParamSet& params) {
        return std::make_unique<surfscout::OctomapMap>(params);
      });
}
