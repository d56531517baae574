// A driver that restarts (RosAria does, on a reconnect) starts its odometry
// over at the origin: to the controller, the robot jumps. OdometryAnchor
// finds such jumps and maps the new odometry frame back onto the old one, so
// the reference keeps its place relative to the robot. Pure: no ROS runtime.
#ifndef NASMC_NODE_ODOMETRY_RESET_HPP
#define NASMC_NODE_ODOMETRY_RESET_HPP

#include <string>

namespace nasmc_node {

enum class OnOdometryReset { kStop, kReanchor };

// "stop" | "reanchor"; false for anything else.
bool parse_on_odometry_reset(const std::string& text, OnOdometryReset* out);
const char* on_odometry_reset_name(OnOdometryReset mode);

struct OdometryJumpLimits {
  double distance = 0.3;  // [m] beyond what the last measured speed explains
  double angle = 0.5;     // [rad] likewise
  double horizon = 1.0;   // [s] longest gap the last speed is extrapolated over
};

// How far a sample moved from the previous one, against what is possible.
struct OdometryJump {
  bool jumped = false;
  double distance = 0;  // [m] between the two poses
  double angle = 0;     // [rad] heading change, wrapped to [-pi, pi]
  double gap = 0;       // [s] between their stamps
};

class OdometryAnchor {
 public:
  // Compares the next pose (driver frame) with the last accepted one (also
  // in the driver frame) given the last measured speed [m/s, rad/s].
  static OdometryJump check(const double previous_pose[3], double previous_stamp,
                            const double previous_speed[2], const double next_pose[3],
                            double next_stamp, const OdometryJumpLimits& limits);

  // From now on, driver_pose (new frame) maps onto anchored_pose (the pose
  // the controller last saw, in the reference's frame).
  void reanchor(const double anchored_pose[3], const double driver_pose[3]);
  // Driver frame -> the reference's frame.
  void apply(const double driver_pose[3], double anchored_pose[3]) const;
  bool active() const { return active_; }
  void clear();

 private:
  bool active_ = false;
  double dx_ = 0, dy_ = 0, dyaw_ = 0;  // rotation dyaw, then translation
};

}  // namespace nasmc_node

#endif
