#include "tracking_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nasmc_node {
namespace {
// Periods are sums of T0: 10 x 0.1 s may fall short of 1 s by a rounding.
const double kTimeTolerance = 1e-6;
}  // namespace

std::string validate_supervisor_limits(const SupervisorLimits& l) {
  if (!(l.max_position_error > 0) || !std::isfinite(l.max_position_error))
    return "~max_position_error must be finite and > 0 m";
  if (!(l.max_error_duration >= 0) || !std::isfinite(l.max_error_duration))
    return "~max_error_duration must be finite and >= 0 s";
  for (double v : l.max_idle_speed)
    if (!(v > 0) || !std::isfinite(v))
      return "~max_idle_speed must be two finite values > 0 [m/s, rad/s]";
  if (!(l.stop_allowance >= 0) || !std::isfinite(l.stop_allowance))
    return "~stop_allowance must be finite and >= 0 s";
  return "";
}

const char* supervisor_trip_name(SupervisorTrip trip) {
  switch (trip) {
    case SupervisorTrip::kNone: return "none";
    case SupervisorTrip::kPositionError: return "position error";
    case SupervisorTrip::kMovingWhileStopped: return "moving while commanded zero";
  }
  return "?";
}

TrackingSupervisor::TrackingSupervisor(const SupervisorLimits& limits) : limits_(limits) {}

double TrackingSupervisor::position_bound() const {
  return recovering_ ? recovery_bound_ : limits_.max_position_error;
}

SupervisorTrip TrackingSupervisor::trip(SupervisorTrip why, const std::string& text) {
  tripped_ = why;
  reason_ = text;
  return why;
}

SupervisorTrip TrackingSupervisor::on_step(double t, double error) {
  zero_since_ = moving_since_ = -1;
  if (tripped_ != SupervisorTrip::kNone || !std::isfinite(error)) return SupervisorTrip::kNone;
  if (rearmed_) {
    rearmed_ = false;
    recovering_ = error > limits_.max_position_error;
    recovery_bound_ = error + limits_.max_position_error;
  }
  if (recovering_ && error <= limits_.max_position_error) recovering_ = false;
  const double bound = position_bound();
  if (error <= bound) {
    over_since_ = -1;
    worst_error_ = 0;
    return SupervisorTrip::kNone;
  }
  if (over_since_ < 0) over_since_ = t;
  worst_error_ = std::max(worst_error_, error);
  if (t - over_since_ < limits_.max_error_duration - kTimeTolerance) return SupervisorTrip::kNone;
  char text[256];
  std::snprintf(text, sizeof text,
                "the control point has been farther than %.3f m from the reference for %.2f s "
                "(now %.3f m, worst %.3f m; ~max_position_error %.3f m%s, "
                "~max_error_duration %.2f s)",
                bound, t - over_since_, error, worst_error_, limits_.max_position_error,
                recovering_ ? ", relaxed while recovering" : "", limits_.max_error_duration);
  return trip(SupervisorTrip::kPositionError, text);
}

SupervisorTrip TrackingSupervisor::on_zero_command(double t, const double speed[2],
                                                   const double decel[2]) {
  over_since_ = -1;
  worst_error_ = 0;
  if (zero_since_ < 0) {
    // Braking from the speed of the first zero period at the firmware's rate.
    zero_since_ = t;
    allowance_ = limits_.stop_allowance;
    for (int i = 0; i < 2; ++i)
      if (decel[i] > 0 && std::isfinite(speed[i]))
        allowance_ = std::max(allowance_, limits_.stop_allowance + std::fabs(speed[i]) / decel[i]);
  }
  if (tripped_ != SupervisorTrip::kNone) return SupervisorTrip::kNone;
  const bool moving = std::fabs(speed[0]) > limits_.max_idle_speed[0] ||
                      std::fabs(speed[1]) > limits_.max_idle_speed[1];
  if (!moving || t - zero_since_ < allowance_ - kTimeTolerance) {
    moving_since_ = -1;
    return SupervisorTrip::kNone;
  }
  if (moving_since_ < 0) moving_since_ = t;
  if (t - moving_since_ < limits_.max_error_duration - kTimeTolerance) return SupervisorTrip::kNone;
  char text[256];
  std::snprintf(text, sizeof text,
                "the robot moves at [%.3f m/s, %.3f rad/s] %.2f s after its command went to zero "
                "(~max_idle_speed [%.3f, %.3f], braking allowance %.2f s, "
                "~max_error_duration %.2f s)",
                speed[0], speed[1], t - zero_since_, limits_.max_idle_speed[0],
                limits_.max_idle_speed[1], allowance_, limits_.max_error_duration);
  return trip(SupervisorTrip::kMovingWhileStopped, text);
}

void TrackingSupervisor::on_no_measurement() { over_since_ = moving_since_ = -1; }

void TrackingSupervisor::rearm() {
  tripped_ = SupervisorTrip::kNone;
  reason_.clear();
  over_since_ = moving_since_ = -1;
  worst_error_ = 0;
  rearmed_ = true;
}

}  // namespace nasmc_node
