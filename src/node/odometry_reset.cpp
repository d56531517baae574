#include "odometry_reset.hpp"

#include <algorithm>
#include <cmath>

namespace nasmc_node {

namespace {
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

bool parse_on_odometry_reset(const std::string& text, OnOdometryReset* out) {
  if (text == "stop") {
    *out = OnOdometryReset::kStop;
  } else if (text == "reanchor") {
    *out = OnOdometryReset::kReanchor;
  } else {
    return false;
  }
  return true;
}

const char* on_odometry_reset_name(OnOdometryReset mode) {
  return mode == OnOdometryReset::kStop ? "stop" : "reanchor";
}

OdometryJump OdometryAnchor::check(const double previous_pose[3], double previous_stamp,
                                   const double previous_speed[2], const double next_pose[3],
                                   double next_stamp, const OdometryJumpLimits& limits) {
  OdometryJump j;
  j.gap = next_stamp - previous_stamp;
  j.distance = std::hypot(next_pose[0] - previous_pose[0], next_pose[1] - previous_pose[1]);
  j.angle = wrap(next_pose[2] - previous_pose[2]);
  // The robot may have coasted on its last speed through a short gap; a long
  // gap (driver gone) explains no more than the horizon does.
  const double span = std::min(std::max(j.gap, 0.0), limits.horizon);
  const double reach = std::fabs(previous_speed[0]) * span + limits.distance;
  const double turn = std::fabs(previous_speed[1]) * span + limits.angle;
  j.jumped = !(j.distance <= reach) || !(std::fabs(j.angle) <= turn);
  return j;
}

void OdometryAnchor::reanchor(const double anchored_pose[3], const double driver_pose[3]) {
  // anchored = R(dyaw) driver + d; anchored_pose already carries any
  // earlier anchor, so the new map replaces it.
  dyaw_ = wrap(anchored_pose[2] - driver_pose[2]);
  const double c = std::cos(dyaw_), s = std::sin(dyaw_);
  dx_ = anchored_pose[0] - (c * driver_pose[0] - s * driver_pose[1]);
  dy_ = anchored_pose[1] - (s * driver_pose[0] + c * driver_pose[1]);
  active_ = true;
}

void OdometryAnchor::apply(const double driver_pose[3], double anchored_pose[3]) const {
  if (!active_) {
    for (int i = 0; i < 3; ++i) anchored_pose[i] = driver_pose[i];
    return;
  }
  const double c = std::cos(dyaw_), s = std::sin(dyaw_);
  const double x = driver_pose[0], y = driver_pose[1];
  anchored_pose[0] = c * x - s * y + dx_;
  anchored_pose[1] = s * x + c * y + dy_;
  anchored_pose[2] = wrap(driver_pose[2] + dyaw_);
}

void OdometryAnchor::clear() {
  active_ = false;
  dx_ = dy_ = dyaw_ = 0;
}

}  // namespace nasmc_node
