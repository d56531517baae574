// Pose jumps in the odometry (a restarted driver) and the frame anchor.
#include <gtest/gtest.h>

#include <cmath>

#include "odometry_reset.hpp"

using nasmc_node::OdometryAnchor;
using nasmc_node::OdometryJumpLimits;
using nasmc_node::OnOdometryReset;

TEST(OdometryReset, ParsesTheTwoModesOnly) {
  OnOdometryReset mode;
  ASSERT_TRUE(nasmc_node::parse_on_odometry_reset("stop", &mode));
  EXPECT_EQ(mode, OnOdometryReset::kStop);
  ASSERT_TRUE(nasmc_node::parse_on_odometry_reset("reanchor", &mode));
  EXPECT_EQ(mode, OnOdometryReset::kReanchor);
  EXPECT_FALSE(nasmc_node::parse_on_odometry_reset("Stop", &mode));
  EXPECT_FALSE(nasmc_node::parse_on_odometry_reset("", &mode));
}

TEST(OdometryReset, NormalMotionIsNoJump) {
  const OdometryJumpLimits limits;
  const double before[3] = {1.0, 2.0, 0.5}, speed[2] = {0.75, 1.7};
  // Full speed for one sample, and a 0.6 s gap at full speed and turn rate.
  const double next[3] = {1.075, 2.0, 0.67};
  EXPECT_FALSE(OdometryAnchor::check(before, 10.0, speed, next, 10.1, limits).jumped);
  const double far[3] = {1.0 + 0.75 * 0.6 + 0.25, 2.0, 0.5 + 1.7 * 0.6 + 0.4};
  EXPECT_FALSE(OdometryAnchor::check(before, 10.0, speed, far, 10.6, limits).jumped);
}

TEST(OdometryReset, BackToTheOriginIsAJump) {
  const OdometryJumpLimits limits;
  const double before[3] = {1.6, 0.9, 2.0}, speed[2] = {0.2, 0.0};
  const double origin[3] = {0, 0, 0};
  // Even after a long gap: the last speed explains at most limits.horizon.
  const auto j = OdometryAnchor::check(before, 10.0, speed, origin, 14.0, limits);
  EXPECT_TRUE(j.jumped);
  EXPECT_NEAR(j.distance, std::hypot(1.6, 0.9), 1e-12);
  EXPECT_NEAR(j.angle, -2.0, 1e-12);
  EXPECT_NEAR(j.gap, 4.0, 1e-12);
  // A turn in place beyond what the angular speed explains is one too.
  const double turned[3] = {1.6, 0.9, 2.0 + 0.6};
  EXPECT_TRUE(OdometryAnchor::check(before, 10.0, speed, turned, 10.1, limits).jumped);
  // Non-finite poses never pass as motion.
  const double bad[3] = {NAN, 0.9, 2.0};
  EXPECT_TRUE(OdometryAnchor::check(before, 10.0, speed, bad, 10.1, limits).jumped);
}

TEST(OdometryReset, AnchorMapsTheNewFrameOntoTheOld) {
  OdometryAnchor anchor;
  const double p[3] = {0.3, -0.2, 0.1};
  double q[3];
  anchor.apply(p, q);  // inactive: identity
  for (int i = 0; i < 3; ++i) EXPECT_EQ(q[i], p[i]);

  const double last_old[3] = {1.6, 0.9, 2.0}, first_new[3] = {0, 0, 0};
  anchor.reanchor(last_old, first_new);
  ASSERT_TRUE(anchor.active());
  anchor.apply(first_new, q);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(q[i], last_old[i], 1e-12);
  // Driving 1 m straight ahead in the new frame is 1 m along heading 2.0 in the old.
  const double ahead[3] = {1.0, 0, 0};
  anchor.apply(ahead, q);
  EXPECT_NEAR(q[0], 1.6 + std::cos(2.0), 1e-12);
  EXPECT_NEAR(q[1], 0.9 + std::sin(2.0), 1e-12);
  EXPECT_NEAR(q[2], 2.0, 1e-12);

  // A second reset replaces the map (the anchored pose already carries it).
  const double second_new[3] = {-0.5, 0.4, -1.0};
  anchor.reanchor(q, second_new);
  double r[3];
  anchor.apply(second_new, r);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], q[i], 1e-12);
  anchor.clear();
  anchor.apply(second_new, r);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r[i], second_new[i]);
}
