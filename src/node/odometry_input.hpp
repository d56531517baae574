// Odometry -> controller input, with the checks the node applies at its
// boundary. Pure functions: no ROS runtime, testable without roscore.
#ifndef NASMC_NODE_ODOMETRY_INPUT_HPP
#define NASMC_NODE_ODOMETRY_INPUT_HPP

#include <nav_msgs/Odometry.h>

namespace nasmc_node {

// One odometry sample in the controller's terms.
struct OdometrySample {
  double stamp = 0;            // [s], header stamp (or receipt time if unset)
  double pose[3] = {0, 0, 0};  // axle midpoint [x, y, psi] in the odom frame
  double speed[2] = {0, 0};    // [linear m/s, angular rad/s]
};

enum class OdometryVerdict {
  kAccepted,
  kNonFinite,  // NaN/Inf anywhere in what we use, or a zero quaternion
  kBackwards,  // stamped before the previous accepted sample
  kDuplicate,  // same stamp as the previous accepted sample: ignored
};

const char* verdict_name(OdometryVerdict v);

// Yaw of a quaternion [rad]; NaN for a non-finite or zero-norm one.
double yaw_from_quaternion(double x, double y, double z, double w);

// Converts a message. axle_offset = position of the axle midpoint in the
// base frame [m] (from the URDF): the controller's pose is the axle's.
// receipt_time is used when the header stamp is zero. previous_stamp < 0
// means no sample has been accepted yet.
OdometryVerdict convert_odometry(const nav_msgs::Odometry& msg, const double axle_offset[2],
                                 double receipt_time, double previous_stamp, OdometrySample* out);

// Staleness: true when the sample is older than timeout at time now.
inline bool odometry_is_stale(double sample_stamp, double now, double timeout) {
  return !(now - sample_stamp <= timeout);
}

// A step that follows a skipped odometry sample: its stamp is more than 1.5
// periods after the last step's (< 0: no step yet). The core's one-step
// model then does not hold (x(k) holds two periods of response to one
// command and reads as a robot with a larger g), so the step teaches
// nothing. Judged from the stamps alone: two nodes fed the same odometry
// learn alike (the time a command leaves at would not do: under simulated
// time it depends on when /clock arrives).
inline bool step_follows_a_skip(double stamp, double last_step_stamp, double t0) {
  return last_step_stamp >= 0 && stamp - last_step_stamp > 1.5 * t0;
}

}  // namespace nasmc_node

#endif
