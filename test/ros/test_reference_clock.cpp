// The reference clock tau under the governor's rate.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "nasmc/trajectory.h"
#include "reference_clock.hpp"

namespace {
const double kT0 = 0.1;
}

TEST(ReferenceClock, RateOneIsExactlyStepsTimesT0) {
  nasmc_node::ReferenceClock c(kT0);
  for (int k = 0; k < 1500; ++k) c.advance(1.0, 0.5, 1.25);
  EXPECT_EQ(1500 * kT0, c.time());
  EXPECT_EQ(1500u, c.steps());
}

TEST(ReferenceClock, SlowRateHoldsTheReferenceBackAndFastCatchesUp) {
  nasmc_node::ReferenceClock c(kT0);
  for (int k = 0; k < 10; ++k) c.advance(0.5, 0.5, 1.25);
  EXPECT_NEAR(0.5, c.time(), 1e-12);  // 10 steps, half speed
  for (int k = 0; k < 10; ++k) c.advance(1.25, 0.5, 1.25);
  EXPECT_NEAR(0.5 + 1.25, c.time(), 1e-12);
  c.reset();
  EXPECT_EQ(0.0, c.time());
  EXPECT_EQ(0u, c.steps());
}

TEST(ReferenceClock, BadRatesAreClampedOrTakenAsOne) {
  nasmc_node::ReferenceClock c(kT0);
  EXPECT_EQ(1.0, c.advance(std::numeric_limits<double>::quiet_NaN(), 0.5, 1.25));
  EXPECT_EQ(0.5, c.advance(0.0, 0.5, 1.25));    // never stalls below min_rate
  EXPECT_EQ(0.5, c.advance(-3.0, 0.5, 1.25));   // never backwards
  EXPECT_EQ(1.25, c.advance(40.0, 0.5, 1.25));  // never leaps
  EXPECT_NEAR(0.1 + 0.05 + 0.05 + 0.125, c.time(), 1e-12);
}

// A Path reference (waypoints) is read at tau: a clock held back by the
// governor holds the reference back along the path.
TEST(ReferenceClock, WaypointReferenceFollowsTau) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_WAYPOINTS;
  t.waypoint_count = 2;
  t.waypoint_time[0] = 0;
  t.waypoint[0][0] = 0;
  t.waypoint[0][1] = 0;
  t.waypoint_time[1] = 10;
  t.waypoint[1][0] = 2;
  t.waypoint[1][1] = 0;
  nasmc_node::ReferenceClock c(kT0);
  for (int k = 0; k < 20; ++k) c.advance(0.5, 0.5, 1.25);  // tau = 1 s
  double ref[3][2];
  nasmc_trajectory_references(&t, c.time(), kT0, ref);
  EXPECT_NEAR(0.2, ref[0][0], 1e-12);
  EXPECT_NEAR(0.22, ref[1][0], 1e-12);
  EXPECT_NEAR(0.24, ref[2][0], 1e-12);
}
