// Odometry conversion and the checks at the node's boundary.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "odometry_input.hpp"

using nasmc_node::convert_odometry;
using nasmc_node::OdometrySample;
using nasmc_node::OdometryVerdict;

namespace {

const double kNoOffset[2] = {0, 0};

nav_msgs::Odometry make_odometry(double stamp, double x, double y, double yaw, double v, double w) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(stamp);
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.orientation.z = std::sin(0.5 * yaw);
  m.pose.pose.orientation.w = std::cos(0.5 * yaw);
  m.twist.twist.linear.x = v;
  m.twist.twist.angular.z = w;
  return m;
}

}  // namespace

TEST(OdometryInput, ConvertsPoseYawAndSpeeds) {
  OdometrySample s;
  ASSERT_EQ(
      OdometryVerdict::kAccepted,
      convert_odometry(make_odometry(5.0, 1.0, -2.0, 2.5, 0.3, -0.4), kNoOffset, 99.0, -1.0, &s));
  EXPECT_DOUBLE_EQ(5.0, s.stamp);
  EXPECT_DOUBLE_EQ(1.0, s.pose[0]);
  EXPECT_DOUBLE_EQ(-2.0, s.pose[1]);
  EXPECT_NEAR(2.5, s.pose[2], 1e-12);
  EXPECT_DOUBLE_EQ(0.3, s.speed[0]);
  EXPECT_DOUBLE_EQ(-0.4, s.speed[1]);
}

TEST(OdometryInput, YawIsScaleInvariantAndRejectsZeroQuaternion) {
  const double yaw = -1.2;
  EXPECT_NEAR(
      yaw, nasmc_node::yaw_from_quaternion(0, 0, 3 * std::sin(0.5 * yaw), 3 * std::cos(0.5 * yaw)),
      1e-12);
  EXPECT_TRUE(std::isnan(nasmc_node::yaw_from_quaternion(0, 0, 0, 0)));
}

TEST(OdometryInput, AxleOffsetIsRotatedByHeading) {
  const double offset[2] = {0.1, 0.0};
  OdometrySample s;
  ASSERT_EQ(OdometryVerdict::kAccepted,
            convert_odometry(make_odometry(1.0, 0, 0, M_PI / 2, 0, 0), offset, 0, -1.0, &s));
  EXPECT_NEAR(0.0, s.pose[0], 1e-12);
  EXPECT_NEAR(0.1, s.pose[1], 1e-12);
}

TEST(OdometryInput, RejectsNonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  OdometrySample s;
  s.pose[0] = 42;
  EXPECT_EQ(OdometryVerdict::kNonFinite,
            convert_odometry(make_odometry(1, nan, 0, 0, 0, 0), kNoOffset, 0, -1, &s));
  EXPECT_EQ(OdometryVerdict::kNonFinite,
            convert_odometry(make_odometry(1, 0, inf, 0, 0, 0), kNoOffset, 0, -1, &s));
  EXPECT_EQ(OdometryVerdict::kNonFinite,
            convert_odometry(make_odometry(1, 0, 0, 0, nan, 0), kNoOffset, 0, -1, &s));
  EXPECT_EQ(OdometryVerdict::kNonFinite,
            convert_odometry(make_odometry(1, 0, 0, 0, 0, -inf), kNoOffset, 0, -1, &s));
  nav_msgs::Odometry bad_q = make_odometry(1, 0, 0, 0, 0, 0);
  bad_q.pose.pose.orientation.w = nan;
  EXPECT_EQ(OdometryVerdict::kNonFinite, convert_odometry(bad_q, kNoOffset, 0, -1, &s));
  EXPECT_EQ(42, s.pose[0]) << "a rejected message must not touch the output";
}

TEST(OdometryInput, RejectsBackwardsAndIgnoresDuplicateStamps) {
  OdometrySample s;
  EXPECT_EQ(OdometryVerdict::kBackwards,
            convert_odometry(make_odometry(9.9, 0, 0, 0, 0, 0), kNoOffset, 0, 10.0, &s));
  EXPECT_EQ(OdometryVerdict::kDuplicate,
            convert_odometry(make_odometry(10.0, 0, 0, 0, 0, 0), kNoOffset, 0, 10.0, &s));
  EXPECT_EQ(OdometryVerdict::kAccepted,
            convert_odometry(make_odometry(10.1, 0, 0, 0, 0, 0), kNoOffset, 0, 10.0, &s));
}

TEST(OdometryInput, ZeroStampUsesReceiptTime) {
  OdometrySample s;
  ASSERT_EQ(OdometryVerdict::kAccepted,
            convert_odometry(make_odometry(0, 0, 0, 0, 0, 0), kNoOffset, 7.5, -1, &s));
  EXPECT_DOUBLE_EQ(7.5, s.stamp);
}

TEST(OdometryInput, Staleness) {
  EXPECT_FALSE(nasmc_node::odometry_is_stale(10.0, 10.2, 0.3));
  EXPECT_TRUE(nasmc_node::odometry_is_stale(10.0, 10.4, 0.3));
  EXPECT_TRUE(nasmc_node::odometry_is_stale(10.0, NAN, 0.3));
}

TEST(StepTimingGuard, RegularStepsTeach) {
  nasmc_node::StepTimingGuard guard;
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(guard.on_step(0.1 * k, 0.1)) << "step " << k;
  EXPECT_EQ(0u, guard.held_steps());
}

TEST(StepTimingGuard, ASkippedSampleHoldsThatStepOnly) {
  nasmc_node::StepTimingGuard guard;
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(guard.on_step(0.1 * k, 0.1));
  // the step after k = 4 sees the sample of k = 6: one skipped
  EXPECT_FALSE(guard.on_step(0.6, 0.1));
  EXPECT_TRUE(guard.on_step(0.7, 0.1));
  // odometry stamped with a little jitter is not a skip
  EXPECT_TRUE(guard.on_step(0.81, 0.1));
  EXPECT_TRUE(guard.on_step(0.9, 0.1));
  EXPECT_EQ(1u, guard.held_steps());
}

TEST(StepTimingGuard, ResetForgetsTheLastStep) {
  nasmc_node::StepTimingGuard guard;
  ASSERT_TRUE(guard.on_step(1.0, 0.1));
  guard.reset();
  // after a stop the next step comes seconds later: not a skip
  EXPECT_TRUE(guard.on_step(9.0, 0.1));
  EXPECT_TRUE(guard.on_step(9.1, 0.1));
  EXPECT_EQ(0u, guard.held_steps());
}
