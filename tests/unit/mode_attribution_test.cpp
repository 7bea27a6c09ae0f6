// ModeAttribution: each leg's metres, seconds and new surface booked to its
// mode; legs in place are yaw turns; turning back counts as a reversal.
#include "surfscout/sim/mode_attribution.hpp"

#include <gtest/gtest.h>

namespace surfscout {
namespace {

LegSnapshot at(double t_s, double path_m, double surface_m2, const Vec3& p_W,
               double yaw_limited_s = 0) {
  LegSnapshot s;
  s.t_s = t_s;
  s.path_m = path_m;
  s.surface_m2 = surface_m2;
  s.yaw_limited_s = yaw_limited_s;
  s.q = Pose4{p_W, 0.0};
  return s;
}

TEST(ModeAttribution, BooksEachLegToItsMode) {
  ModeAttribution a;
  a.book("surface_tour", at(0, 0, 0, Vec3(0, 0, 1)), at(5, 1, 2.5, Vec3(1, 0, 1), 0.5),
         Vec3(1, 0, 1));
  a.book("surface_tour", at(5, 1, 2.5, Vec3(1, 0, 1)), at(10, 2, 3.0, Vec3(2, 0, 1)),
         Vec3(2, 0, 1));
  a.book("goal_flight", at(10, 2, 3.0, Vec3(2, 0, 1)), at(20, 4, 3.0, Vec3(4, 0, 1)),
         Vec3(4, 0, 1));
  ASSERT_EQ(a.totals().size(), 2u);
  const ModeTotals& tour = a.totals().at("surface_tour");
  EXPECT_EQ(tour.legs, 2u);
  EXPECT_DOUBLE_EQ(tour.path_m, 2.0);
  EXPECT_DOUBLE_EQ(tour.time_s, 10.0);
  EXPECT_DOUBLE_EQ(tour.new_surface_m2, 3.0);
  EXPECT_DOUBLE_EQ(tour.yaw_limited_s, 0.5);
  EXPECT_EQ(tour.reversals, 0u);
  EXPECT_DOUBLE_EQ(a.totals().at("goal_flight").time_s, 10.0);
}

TEST(ModeAttribution, LegsInPlaceAreYawTurnsUnlessTheLoopsOwn) {
  ModeAttribution a;
  a.book("frontier_views", at(0, 0, 0, Vec3::Zero()), at(3, 0, 1, Vec3::Zero()), Vec3::Zero());
  a.book("look_around", at(3, 0, 1, Vec3::Zero()), at(15, 0, 4, Vec3::Zero()), Vec3::Zero());
  a.book("", at(15, 0, 4, Vec3::Zero()), at(16, 0.2, 4, Vec3(0.2, 0, 0)), Vec3(0.2, 0, 0));
  a.book("goal_flight", at(16, 0.2, 4, Vec3(0.2, 0, 0)), at(16, 0.2, 4, Vec3(0.2, 0, 0)),
         Vec3(1, 0, 0));
  EXPECT_EQ(a.totals().at(ModeAttribution::kYawTurn).legs, 1u);
  EXPECT_DOUBLE_EQ(a.totals().at(ModeAttribution::kYawTurn).new_surface_m2, 1.0);
  EXPECT_DOUBLE_EQ(a.totals().at("look_around").time_s, 12.0);
  EXPECT_EQ(a.totals().at(ModeAttribution::kUnlabelled).legs, 1u);
  EXPECT_EQ(a.totals().count("goal_flight"), 0u) << "a leg that took no time";
}

TEST(ModeAttribution, ALegSettingOffBackwardsIsAReversal) {
  ModeAttribution a;
  a.book("m", at(0, 0, 0, Vec3(0, 0, 0)), at(5, 1, 0, Vec3(1, 0, 0)), Vec3(1, 0, 0));
  // 80 degrees off the way the last leg ended: a turn, not a reversal.
  a.book("m", at(5, 1, 0, Vec3(1, 0, 0)), at(10, 2, 0, Vec3(1.17, 0.98, 0)), Vec3(1.17, 0.98, 0));
  EXPECT_EQ(a.totals().at("m").reversals, 0u);
  a.book("m", at(10, 2, 0, Vec3(1.17, 0.98, 0)), at(15, 3, 0, Vec3(1.17, -0.02, 0)),
         Vec3(1.17, -0.02, 0));
  EXPECT_EQ(a.totals().at("m").reversals, 1u);
}

}  // namespace
}  // namespace surfscout
