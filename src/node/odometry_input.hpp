// Odometry -> controller input, with the checks the node applies at its
// boundary. Pure functions: no ROS runtime, testable without roscore.
#ifndef NASMC_NODE_ODOMETRY_INPUT_HPP
#define NASMC_NODE_ODOMETRY_INPUT_HPP

#include <nav_msgs/Odometry.h>

#include <cmath>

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

// Whether a step may teach the networks, judged from timing alone. The
// core's one-step model holds only for odometry one period after the last
// step's (with one skipped, x(k) holds two periods of response) and for
// commands sent one period apart: a command sent half a period out of turn
// (a loaded computer, a stalled timer) reaches the firmware a packet early or
// late, and the speeds that answer it, d + 1 samples on, read as a robot with
// a weaker g (the fit took the angular g_hat to g_min that way).
class StepTimingGuard {
 public:
  // One step: stamp of the odometry it uses, time its command is sent [s],
  // sample time, the core's delay in effect [samples]. True: may teach.
  bool on_step(double stamp, double sent, double t0, int delay) {
    const bool skipped = last_stamp_ >= 0 && stamp - last_stamp_ > 1.5 * t0;
    if (last_sent_ >= 0 && std::fabs(sent - last_sent_ - t0) > 0.5 * t0) {
      const int span = (delay > 0 ? delay : 0) + 2;
      if (hold_ < span) hold_ = span;
    }
    last_stamp_ = stamp;
    last_sent_ = sent;
    const bool held = hold_ > 0;
    if (held) --hold_;
    if (held || skipped) ++held_steps_;
    return !(held || skipped);
  }
  // After a stop or a jump of time: the next step starts a new record.
  void reset() {
    last_stamp_ = last_sent_ = -1;
    hold_ = 0;
  }
  unsigned long long held_steps() const { return held_steps_; }

 private:
  double last_stamp_ = -1, last_sent_ = -1;
  int hold_ = 0;
  unsigned long long held_steps_ = 0;
};

}  // namespace nasmc_node

#endif
