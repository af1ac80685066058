// WaypointScheduleTest.cpp — active-waypoint lookup: order, dwell boundaries, hold-last, loop,
// empty list, skipped zero dwell, clamped count.
#include "core/reference/WaypointSchedule.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace auv::core {
namespace {

WaypointListParams threePoints(bool loop) {
  WaypointListParams p;
  p.count = 3;
  p.loop = loop;
  p.points[0] = {Vector6::Constant(1.0), 10.0};
  p.points[1] = {Vector6::Constant(2.0), 5.0};
  p.points[2] = {Vector6::Constant(3.0), 20.0};
  return p;
}

TEST(WaypointScheduleTest, PointsAreActiveForTheirDwellInOrder) {
  WaypointSchedule s;
  s.init(threePoints(false));
  EXPECT_EQ(s.totalDwellS(), 35.0);
  EXPECT_EQ(s.indexAt(-1.0), 0);
  EXPECT_EQ(s.indexAt(0.0), 0);
  EXPECT_EQ(s.indexAt(9.999), 0);
  EXPECT_EQ(s.indexAt(10.0), 1);
  EXPECT_EQ(s.indexAt(14.999), 1);
  EXPECT_EQ(s.indexAt(15.0), 2);
  EXPECT_EQ(s.indexAt(34.999), 2);
}

TEST(WaypointScheduleTest, LastPointIsHeldWithoutLoop) {
  WaypointSchedule s;
  s.init(threePoints(false));
  EXPECT_EQ(s.indexAt(35.0), 2);
  EXPECT_EQ(s.indexAt(1e6), 2);
  EXPECT_EQ(s.targetAt(1e6, Vector6::Zero()), Vector6::Constant(3.0));
}

TEST(WaypointScheduleTest, LoopStartsAgainAfterTheLastPoint) {
  WaypointSchedule s;
  s.init(threePoints(true));
  EXPECT_EQ(s.indexAt(35.0), 0);
  EXPECT_EQ(s.indexAt(44.0), 0);
  EXPECT_EQ(s.indexAt(46.0), 1);
  EXPECT_EQ(s.indexAt(51.0), 2);
  EXPECT_EQ(s.indexAt(35.0 * 100.0 + 12.0), 1);
}

TEST(WaypointScheduleTest, EmptyListGivesTheFallback) {
  WaypointListParams p;
  p.count = 0;
  WaypointSchedule s;
  s.init(p);
  EXPECT_EQ(s.indexAt(3.0), -1);
  EXPECT_EQ(s.targetAt(3.0, Vector6::Constant(7.0)), Vector6::Constant(7.0));
}

TEST(WaypointScheduleTest, NonPositiveDwellSkipsThePoint) {
  WaypointListParams p = threePoints(false);
  p.points[1].dwell_s = -4.0;
  WaypointSchedule s;
  s.init(p);
  EXPECT_EQ(s.indexAt(9.9), 0);
  EXPECT_EQ(s.indexAt(10.0), 2);
  p.points[1].dwell_s = std::numeric_limits<Scalar>::quiet_NaN();
  s.init(p);
  EXPECT_EQ(s.indexAt(10.0), 2);
  EXPECT_EQ(s.totalDwellS(), 30.0);
}

TEST(WaypointScheduleTest, AllZeroDwellWithLoopHoldsTheLastPoint) {
  WaypointListParams p = threePoints(true);
  for (Waypoint& w : p.points) {
    w.dwell_s = 0.0;
  }
  WaypointSchedule s;
  s.init(p);
  EXPECT_EQ(s.indexAt(0.0), 2);
  EXPECT_EQ(s.indexAt(100.0), 2);
}

TEST(WaypointScheduleTest, CountIsClampedToCapacity) {
  WaypointListParams p = threePoints(false);
  p.count = kMaxWaypoints + 10;
  WaypointSchedule s;
  s.init(p);
  EXPECT_EQ(s.count(), kMaxWaypoints);
  p.count = -3;
  s.init(p);
  EXPECT_EQ(s.count(), 0);
}

}  // namespace
}  // namespace auv::core
