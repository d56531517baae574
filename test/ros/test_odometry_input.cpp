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

TEST(OdometryInput, AStepAfterASkippedSampleIsFound) {
  using nasmc_node::step_follows_a_skip;
  EXPECT_FALSE(step_follows_a_skip(0.0, -1, 0.1)) << "no step before";
  EXPECT_FALSE(step_follows_a_skip(0.5, 0.4, 0.1));
  EXPECT_FALSE(step_follows_a_skip(0.51, 0.4, 0.1)) << "a stamp's jitter is not a skip";
  EXPECT_FALSE(step_follows_a_skip(0.4, 0.4, 0.1)) << "the same sample again";
  EXPECT_TRUE(step_follows_a_skip(0.6, 0.4, 0.1)) << "the sample of 0.5 was skipped";
  EXPECT_TRUE(step_follows_a_skip(9.0, 0.4, 0.1));
  EXPECT_FALSE(step_follows_a_skip(0.6, 0.4, 0.2)) << "a period of 0.2 s";
}
