#include "toolkit_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "surfscout/host/config.hpp"
#include "surfscout/testing/sensor_model_double.hpp"
#include "visibility.hpp"

namespace surfscout::toolkit_testing {

bool BallChecker::isFree(const Pose4& q, UnknownPolicy unknown) const {
  ++free_calls;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        Vec3 offset(dx, dy, dz);
        if (offset.norm() > 0) offset = offset.normalized() * radius_m_;
        const CellState s = map_.state(q.p_W + offset);
        if (s == CellState::kOccupied) return false;
        if (s == CellState::kUnknown && unknown == UnknownPolicy::kBlocked) return false;
      }
    }
  }
  return true;
}

bool BallChecker::isSegmentFree(const Pose4& a, const Pose4& b, UnknownPolicy unknown) const {
  ++segment_calls;
  const double length = (b.p_W - a.p_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.05)));
  for (int i = 0; i <= steps; ++i) {
    if (!isFree(Pose4{a.p_W + (b.p_W - a.p_W) * (static_cast<double>(i) / steps), a.yaw_rad},
                unknown)) {
      return false;
    }
  }
  return true;
}

SensorModel fireflyCamera() { return conformance::forwardDepthCamera(Vec3(0.15, 0, -0.05)); }

Vec3 inCamera(const Pose4& q, const SensorModel& sensor, const Vec3& p_W) {
  return (q.transform() * sensor.T_B_C).inverse() * p_W;
}

double length(const std::vector<Pose4>& path) {
  double total = 0;
  for (std::size_t k = 1; k < path.size(); ++k) total += (path[k].p_W - path[k - 1].p_W).norm();
  return total;
}

std::unique_ptr<TourSolver> loadSolver(PluginHost& host, const std::string& name) {
  for (const char* library : {"libsurfscout_two_opt.so", "libsurfscout_gtsp_two_opt.so",
                              "libsurfscout_nlopt_refined.so"}) {
    const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / library;
    if (!host.loadLibrary(path)) {
      ADD_FAILURE() << path << ": " << host.errors().back().reason;
      return nullptr;
    }
  }
  auto solver = host.registry().create<TourSolver>(
      defaultChoice(host.registry(), TourSolver::kInterfaceName, name));
  solver->setup(Rng(1));
  return solver;
}

Room::Room() : map_(0.3), checker_(map_) {
  map_.setup(box_);
  map_.fill(box_, CellState::kFree);
}

void Room::buildWall(bool with_door, double door_y_m) {
  map_.fill(Aabb{Vec3(5.7, 0, 0), Vec3(6.3, 6, 3)}, CellState::kOccupied);
  if (with_door) {
    map_.fill(Aabb{Vec3(5.7, door_y_m, 0.6), Vec3(6.3, door_y_m + 1.2, 2.4)}, CellState::kFree);
  }
}

WallFace::WallFace() : map_(0.3), checker_(map_) {
  map_.setup(box_);
  map_.fill(box_, CellState::kFree);
  map_.fill(Aabb{Vec3(12, 0, 0), Vec3(12.6, 20, 10)}, CellState::kOccupied);
  cluster_.p_W = Vec3(12.0, 10.0, 5.0);
  cluster_.normal_W = -Vec3::UnitX();
}

std::vector<Pose4> WallFace::sample(const Aabb& r_search, std::uint64_t seed,
                                    const DualSamplingOptions& options) {
  Rng rng(seed);
  return sampleCoverRegion(cluster_, options, map_, checker_, sensor_, q_curr_, q_goal_, r_search,
                           rng);
}

void WallFace::expectValid(const std::vector<Pose4>& samples, const Aabb& r_search) {
  const double direct = (q_goal_.p_W - q_curr_.p_W).norm();
  for (const Pose4& q : samples) {
    EXPECT_TRUE(r_search.contains(q.p_W));
    EXPECT_LE((q.p_W - q_curr_.p_W).norm() + (q_goal_.p_W - q.p_W).norm(), 1.5 * direct + 1e-9);
    EXPECT_TRUE(checker_.isFree(q, UnknownPolicy::kBlocked));
    EXPECT_TRUE(seesPoint(q, cluster_.p_W, sensor_, map_));
    const Vec3 camera_W = (q.transform() * sensor_.T_B_C).translation();
    EXPECT_LT(std::acos((camera_W - cluster_.p_W).normalized().dot(cluster_.normal_W)),
              degToRad(60));
    EXPECT_NEAR(inCamera(q, sensor_, cluster_.p_W).x(), 0, 1e-9);  // centred horizontally
  }
}

}  // namespace surfscout::toolkit_testing
