// nav_msgs/Path -> a waypoint trajectory of the core. The stamps are the
// time law: pose i is due stamp_i - stamp_0 seconds after the path is
// taken up; the core interpolates linearly and holds the last point.
#ifndef NASMC_NODE_REFERENCE_PATH_HPP
#define NASMC_NODE_REFERENCE_PATH_HPP

#include <string>

#include <nav_msgs/Path.h>

#include "nasmc/trajectory.h"

namespace nasmc_node {

// Returns false and explains in *error for: an empty path, more than
// NASMC_MAX_WAYPOINTS poses, stamps not strictly increasing (all-zero
// stamps included), or a non-finite position.
bool trajectory_from_path(const nav_msgs::Path& path, nasmc_trajectory* out, std::string* error);

// Samples a trajectory into a Path for RViz (stamps = start + t).
nav_msgs::Path path_from_trajectory(const nasmc_trajectory& t, double duration, double step,
                                    const std::string& frame_id, const ros::Time& start);

// The last line of defence before cmd_vel: a non-finite value on either
// channel makes both 0; a finite command is clipped to +-limit. Returns true if it had to act.
bool guard_command(const double u[2], const double limit[2], double out[2]);

}  // namespace nasmc_node

#endif
