// The tracking supervisor: stops the robot when the controller has lost it.
// Two causes: the control point farther than max_position_error from the
// reference for longer than max_error_duration while tracking, or the robot
// moving while the node sends zero (pushed, on a slope, a driver ignoring
// commands). Once tripped it stays tripped until rearm() (~start). Pure: no
// ROS runtime; times are the caller's ROS time [s].
#ifndef NASMC_NODE_TRACKING_SUPERVISOR_HPP
#define NASMC_NODE_TRACKING_SUPERVISOR_HPP

#include <string>

namespace nasmc_node {

struct SupervisorLimits {
  double max_position_error = 0.5;  // [m], > 0
  double max_error_duration = 1.0;  // [s], >= 0
  // [m/s, rad/s] measured speed beyond which a robot sent zero is moving.
  double max_idle_speed[2] = {0.05, 0.2};
  // [s] after the first zero command the robot may still be braking (a
  // delay of a few packets); braking at the firmware's rate is added.
  double stop_allowance = 0.5;
};

// "" if usable, else what is wrong, naming the parameter.
std::string validate_supervisor_limits(const SupervisorLimits& limits);

enum class SupervisorTrip { kNone, kPositionError, kMovingWhileStopped };
const char* supervisor_trip_name(SupervisorTrip trip);

class TrackingSupervisor {
 public:
  explicit TrackingSupervisor(const SupervisorLimits& limits = SupervisorLimits());
  void set_limits(const SupervisorLimits& limits) { limits_ = limits; }
  const SupervisorLimits& limits() const { return limits_; }

  // A control step at time t with the control point position_error [m]
  // from the reference. Returns the trip this step caused (kNone if none).
  SupervisorTrip on_step(double t, double position_error);

  // A period in which the node sent zero, with the measured speed
  // [m/s, rad/s] and the deceleration limit in effect [m/s^2, rad/s^2].
  SupervisorTrip on_zero_command(double t, const double speed[2], const double decel[2]);

  // The odometry could not be used this period: nothing is judged, and the
  // timers start again from the next usable sample.
  void on_no_measurement();

  // ~start (also the first start, ~reset and a new reference): the trip is
  // cleared. The robot may be anywhere (where a trip left it, or away from
  // the reference's start), so until its error is back within
  // max_position_error the bound is the error it starts from plus
  // max_position_error: it may come back, not drift further.
  void rearm();

  SupervisorTrip tripped() const { return tripped_; }
  // What the trip measured, for the log and diagnostics.
  const std::string& reason() const { return reason_; }
  // The bound in effect on the position error now [m].
  double position_bound() const;
  bool recovering() const { return recovering_; }

 private:
  SupervisorTrip trip(SupervisorTrip why, const std::string& text);

  SupervisorLimits limits_;
  SupervisorTrip tripped_ = SupervisorTrip::kNone;
  std::string reason_;
  double over_since_ = -1;  // first step of the current run beyond the bound
  double worst_error_ = 0;  // largest error in that run
  bool recovering_ = false;
  double recovery_bound_ = 0;
  bool rearmed_ = true;       // first step after rearm() sets the recovery bound
  double zero_since_ = -1;    // first period of the current run of zero commands
  double allowance_ = 0;      // braking time granted to that run
  double moving_since_ = -1;  // first period beyond max_idle_speed after it
};

}  // namespace nasmc_node

#endif
