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

#include "surfscout/interfaces/volumetric_map.hpp"
#include "surfscout/lifecycle.hpp"
#include "surfscout/plugin_api.hpp"

namespace surfscout {
namespace {

using octomap::KeySet;
using octomap::OcTreeKey;

octomap::point3d toPoint(const Vec3& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

std::string describe(const Aabb& box) {
  std::ostringstream out;
  out << "[" << box.min.transpose() << "] .. [" << box.max.transpose() << "]";
  return out.str();
}

/// Inclusive range of finest-level keys whose cell centres lie in a box. Ints,
/// not OctoMap's uint16 keys, so that empty ranges (hi < lo) do not wrap.
struct KeyRange {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{-1, -1, -1};

  bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
  bool contains(const OcTreeKey& key) const {
    for (int a = 0; a < 3; ++a) {
      if (key[a] < lo[a] || key[a] > hi[a]) return false;
    }
    return true;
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

bool keyLess(const OcTreeKey& a, const OcTreeKey& b) {
  return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
}

ParamSpecs octomapSpecs() {
  ParamSpecs specs;
  specs.real("resolution_m", 0.3, 0.01, 10.0, "m", "edge length of the finest cells")
      .real("prob_hit", 0.7, 0.5, 0.999, "", "occupancy probability of a return's cell")
      .real("prob_miss", 0.4, 0.001, 0.5, "", "occupancy probability of a cell a ray passes")
      .real("clamp_min", 0.12, 0.001, 0.999, "", "lower clamping bound of occupancy probability")
      .real("clamp_max", 0.97, 0.001, 0.999, "", "upper clamping bound of occupancy probability")
      .real("occupancy_threshold", 0.5, 0.001, 0.999, "",
            "cells above this probability are occupied, below it free")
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

  void setup(const Aabb& box_W) override {
    lifecycle_.requireNotSetUp("setup");
    OcTreeKey ignored;
    if (box_W.empty() || !tree_.coordToKeyChecked(toPoint(box_W.min), ignored) ||
        !tree_.coordToKeyChecked(toPoint(box_W.max), ignored)) {
      throw std::invalid_argument("OctomapMap::setup(): box " + describe(box_W) +
                                  " is empty or exceeds the octree's coordinate range");
    }
    box_keys_ = centreKeyRange(tree_, box_W);
    if (box_keys_.empty()) {
      throw std::invalid_argument("OctomapMap::setup(): box " + describe(box_W) +
                                  " contains no cell centre at resolution " +
                                  std::to_string(tree_.getResolution()) + " m");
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
    octomap::Pointcloud returns_W;
    octomap::Pointcloud misses_W;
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
    constexpr bool kLazyEval = true;  // inner nodes are refreshed once below
    for (const OcTreeKey& key : free_keys) {
      if (box_keys_.contains(key)) tree_.updateNode(key, false, kLazyEval);
    }
    for (const OcTreeKey& key : occupied_keys) {
      if (box_keys_.contains(key)) tree_.updateNode(key, true, kLazyEval);
    }
    tree_.updateInnerOccupancy();
    tree_.prune();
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
    std::array<std::size_t, 3> n{};
    for (int a = 0; a < 3; ++a) n[a] = static_cast<std::size_t>(region.hi[a] - region.lo[a] + 1);
    const auto index = [&](int x, int y, int z) {
      return (static_cast<std::size_t>(z - region.lo[2]) * n[1] +
              static_cast<std::size_t>(y - region.lo[1])) *
                 n[0] +
             static_cast<std::size_t>(x - region.lo[0]);
    };
    // Dense fill from the (possibly pruned) leaves: one pass over the tree
    // instead of one root-to-leaf search per cell.
    std::vector<CellState> states(n[0] * n[1] * n[2], CellState::kUnknown);
    for (auto it = tree_.begin_leafs_bbx(region.minKey(), region.maxKey()),
              end = tree_.end_leafs_bbx();
         it != end; ++it) {
      const CellState leaf_state =
          tree_.isNodeOccupied(*it) ? CellState::kOccupied : CellState::kFree;
      const KeyRange span = clippedSpan(it, region);
      for (int z = span.lo[2]; z <= span.hi[2]; ++z) {
        for (int y = span.lo[1]; y <= span.hi[1]; ++y) {
          for (int x = span.lo[0]; x <= span.hi[0]; ++x) states[index(x, y, z)] = leaf_state;
        }
      }
    }
    std::vector<MapCell> result;
    result.reserve(states.size());
    const double size_m = tree_.getResolution();
    for (int z = region.lo[2]; z <= region.hi[2]; ++z) {
      for (int y = region.lo[1]; y <= region.hi[1]; ++y) {
        for (int x = region.lo[0]; x <= region.hi[0]; ++x) {
          result.push_back(MapCell{centre(OcTreeKey(x, y, z)), size_m, states[index(x, y, z)]});
        }
      }
    }
    return result;
  }

  std::vector<FrontierCluster> frontierClusters(const Aabb& region_W) const override {
    lifecycle_.requireSetUp("frontierClusters");
    const KeyRange region = regionKeys(region_W);
    if (region.empty()) return {};
    KeySet frontier;
    for (auto it = tree_.begin_leafs_bbx(region.minKey(), region.maxKey()),
              end = tree_.end_leafs_bbx();
         it != end; ++it) {
      if (tree_.isNodeOccupied(*it)) continue;
      const KeyRange leaf = leafSpan(it);
      const KeyRange span = clippedSpan(it, region);
      if (span.empty()) continue;
      // The neighbours of a free leaf's interior cells lie in the same leaf, so
      // only cells on its faces can touch unknown space: a pruned leaf is
      // expanded to finest keys on its faces only.
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3;
        const int c = (a + 2) % 3;
        for (const int side : {-1, 1}) {
          const int face = side < 0 ? leaf.lo[a] : leaf.hi[a];
          if (face < span.lo[a] || face > span.hi[a]) continue;
          for (int ib = span.lo[b]; ib <= span.hi[b]; ++ib) {
            for (int ic = span.lo[c]; ic <= span.hi[c]; ++ic) {
              OcTreeKey cell;
              cell[a] = static_cast<octomap::key_type>(face);
              cell[b] = static_cast<octomap::key_type>(ib);
              cell[c] = static_cast<octomap::key_type>(ic);
              OcTreeKey next = cell;
              next[a] = static_cast<octomap::key_type>(face + side);
              if (box_keys_.contains(next) && tree_.search(next) == nullptr) frontier.insert(cell);
            }
          }
        }
      }
    }
    return cluster(frontier);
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

  KeyRange leafSpan(const octomap::OcTree::leaf_bbx_iterator& it) const {
    const OcTreeKey base = it.getIndexKey();
    const int size = 1 << (tree_.getTreeDepth() - it.getDepth());
    KeyRange span;
    for (int a = 0; a < 3; ++a) {
      span.lo[a] = base[a];
      span.hi[a] = base[a] + size - 1;
    }
    return span;
  }

  KeyRange clippedSpan(const octomap::OcTree::leaf_bbx_iterator& it, const KeyRange& region) const {
    KeyRange span = leafSpan(it);
    for (int a = 0; a < 3; ++a) {
      span.lo[a] = std::max(span.lo[a], region.lo[a]);
      span.hi[a] = std::min(span.hi[a], region.hi[a]);
    }
    return span;
  }

  Vec3 centre(const OcTreeKey& key) const {
    return Vec3(tree_.keyToCoord(key[0]), tree_.keyToCoord(key[1]), tree_.keyToCoord(key[2]));
  }

  CellState stateOf(const OcTreeKey& key) const {
    const octomap::OcTreeNode* node = tree_.search(key);
    if (node == nullptr) return CellState::kUnknown;
    return tree_.isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
  }

  /// 26-connected components of `frontier`, seeded in key order so the result is
  /// deterministic. center_W is the cluster cell nearest the cells' mean: the mean
  /// of a curved cluster (an L round a corner, a shell round a frustum) can fall
  /// into occupied or unknown space, a cluster cell is known free by definition.
  std::vector<FrontierCluster> cluster(const KeySet& frontier) const {
    std::vector<OcTreeKey> seeds(frontier.begin(), frontier.end());
    std::sort(seeds.begin(), seeds.end(), keyLess);
    KeySet visited;
    std::vector<FrontierCluster> clusters;
    std::vector<OcTreeKey> members;
    for (const OcTreeKey& seed : seeds) {
      if (!visited.insert(seed).second) continue;
      members.assign(1, seed);
      for (std::size_t next = 0; next < members.size(); ++next) {
        const OcTreeKey key = members[next];
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const OcTreeKey neighbour(static_cast<octomap::key_type>(key[0] + dx),
                                        static_cast<octomap::key_type>(key[1] + dy),
                                        static_cast<octomap::key_type>(key[2] + dz));
              if (frontier.count(neighbour) > 0 && visited.insert(neighbour).second) {
                members.push_back(neighbour);
              }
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
  int gain_rays_h_;
  int gain_rays_v_;
  std::size_t frontier_min_cluster_size_;
  Aabb box_W_;
  KeyRange box_keys_;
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
