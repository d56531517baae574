#include "reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace nasmc_node {

bool trajectory_from_path(const nav_msgs::Path& path, nasmc_trajectory* out, std::string* error) {
  const std::size_t n = path.poses.size();
  if (n == 0) {
    *error = "reference path is empty";
    return false;
  }
  if (n > NASMC_MAX_WAYPOINTS) {
    std::ostringstream m;
    m << "reference path has " << n << " poses, at most " << NASMC_MAX_WAYPOINTS
      << " are supported";
    *error = m.str();
    return false;
  }
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_WAYPOINTS;
  t.waypoint_count = static_cast<int>(n);
  const double t_first = path.poses[0].header.stamp.toSec();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = path.poses[i].pose.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      *error = "reference path pose " + std::to_string(i) + " has a non-finite position";
      return false;
    }
    const double time = path.poses[i].header.stamp.toSec() - t_first;
    if (i > 0 && !(time > t.waypoint_time[i - 1])) {
      *error =
          "reference path stamps must increase strictly (they are the "
          "time law); pose " +
          std::to_string(i) + " does not";
      return false;
    }
    t.waypoint_time[i] = time;
    t.waypoint[i][0] = p.x;
    t.waypoint[i][1] = p.y;
  }
  char message[160];
  if (nasmc_trajectory_validate(&t, message, sizeof message) != 0) {
    *error = std::string("reference path: ") + message;
    return false;
  }
  *out = t;
  return true;
}

nav_msgs::Path path_from_trajectory(const nasmc_trajectory& t, double duration, double step,
                                    const std::string& frame_id, const ros::Time& start) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  path.header.stamp = start;
  const int count = static_cast<int>(std::floor(duration / step)) + 1;
  path.poses.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const double time = i * step;
    double point[2];
    nasmc_trajectory_eval(&t, time, point);
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = frame_id;
    pose.header.stamp = start + ros::Duration(time);
    pose.pose.position.x = point[0];
    pose.pose.position.y = point[1];
    const double heading = nasmc_trajectory_heading(&t, time);
    pose.pose.orientation.z = std::sin(0.5 * heading);
    pose.pose.orientation.w = std::cos(0.5 * heading);
    path.poses.push_back(pose);
  }
  return path;
}

bool guard_command(const double u[2], const double limit[2], double out[2]) {
  // A non-finite value on either channel means the step cannot be trusted:
  // stop both wheels rather than drive on half a command.
  if (!std::isfinite(u[0]) || !std::isfinite(u[1])) {
    out[0] = out[1] = 0;
    return true;
  }
  bool acted = false;
  for (int i = 0; i < 2; ++i) {
    out[i] = std::min(std::max(u[i], -limit[i]), limit[i]);
    if (out[i] != u[i]) acted = true;
  }
  return acted;
}

}  // namespace nasmc_node
