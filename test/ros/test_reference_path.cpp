// nav_msgs/Path as a time law, and the command guard.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "reference_path.hpp"

namespace {

nav_msgs::Path make_path(const std::vector<double>& stamps) {
  nav_msgs::Path p;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = ros::Time(stamps[i]);
    ps.pose.position.x = static_cast<double>(i);
    ps.pose.position.y = 2.0 * static_cast<double>(i);
    p.poses.push_back(ps);
  }
  return p;
}

}  // namespace

TEST(ReferencePath, StampsBecomeRelativeWaypointTimes) {
  nasmc_trajectory t;
  std::string error;
  ASSERT_TRUE(nasmc_node::trajectory_from_path(make_path({100, 102, 106}), &t, &error)) << error;
  EXPECT_EQ(NASMC_TRAJ_WAYPOINTS, t.type);
  ASSERT_EQ(3, t.waypoint_count);
  EXPECT_DOUBLE_EQ(0.0, t.waypoint_time[0]);
  EXPECT_DOUBLE_EQ(2.0, t.waypoint_time[1]);
  EXPECT_DOUBLE_EQ(6.0, t.waypoint_time[2]);
  EXPECT_DOUBLE_EQ(1.0, t.waypoint[1][0]);
  EXPECT_DOUBLE_EQ(4.0, t.waypoint[2][1]);
}

TEST(ReferencePath, RefusesBadPaths) {
  nasmc_trajectory t;
  std::string error;
  EXPECT_FALSE(nasmc_node::trajectory_from_path(make_path({}), &t, &error));
  EXPECT_NE(std::string::npos, error.find("empty"));
  EXPECT_FALSE(nasmc_node::trajectory_from_path(make_path({0, 0, 0}), &t, &error));
  EXPECT_NE(std::string::npos, error.find("increase"));
  EXPECT_FALSE(nasmc_node::trajectory_from_path(make_path({1, 3, 2}), &t, &error));
  std::vector<double> many(NASMC_MAX_WAYPOINTS + 1);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = static_cast<double>(i);
  EXPECT_FALSE(nasmc_node::trajectory_from_path(make_path(many), &t, &error));
  nav_msgs::Path nan_path = make_path({1, 2});
  nan_path.poses[1].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(nasmc_node::trajectory_from_path(nan_path, &t, &error));
  EXPECT_NE(std::string::npos, error.find("non-finite"));
}

TEST(ReferencePath, SampledTrajectoryStartsAtTheStart) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  const nav_msgs::Path p = nasmc_node::path_from_trajectory(t, 10.0, 0.5, "odom", ros::Time(3.0));
  ASSERT_EQ(21u, p.poses.size());
  double start[2];
  nasmc_trajectory_eval(&t, 0.0, start);
  EXPECT_DOUBLE_EQ(start[0], p.poses[0].pose.position.x);
  EXPECT_DOUBLE_EQ(start[1], p.poses[0].pose.position.y);
  EXPECT_EQ("odom", p.header.frame_id);
  EXPECT_DOUBLE_EQ(13.0, p.poses.back().header.stamp.toSec());
}

TEST(CommandGuard, PassesClipsAndZeroes) {
  const double limit[2] = {0.75, 1.745};
  double out[2];
  const double fine[2] = {0.2, -0.3};
  EXPECT_FALSE(nasmc_node::guard_command(fine, limit, out));
  EXPECT_DOUBLE_EQ(0.2, out[0]);
  EXPECT_DOUBLE_EQ(-0.3, out[1]);
  const double big[2] = {2.0, -9.0};
  EXPECT_TRUE(nasmc_node::guard_command(big, limit, out));
  EXPECT_DOUBLE_EQ(0.75, out[0]);
  EXPECT_DOUBLE_EQ(-1.745, out[1]);
  const double nan[2] = {0.1, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(nasmc_node::guard_command(nan, limit, out));
  EXPECT_EQ(0.0, out[0]);
  EXPECT_EQ(0.0, out[1]);
}
