#include "odometry_input.hpp"

#include <cmath>

namespace nasmc_node {

const char* verdict_name(OdometryVerdict v) {
  switch (v) {
    case OdometryVerdict::kAccepted: return "accepted";
    case OdometryVerdict::kNonFinite: return "non-finite";
    case OdometryVerdict::kBackwards: return "stamped back in time";
    case OdometryVerdict::kDuplicate: return "duplicate stamp";
  }
  return "unknown";
}

double yaw_from_quaternion(double x, double y, double z, double w) {
  const double norm2 = x * x + y * y + z * z + w * w;
  if (!std::isfinite(norm2) || norm2 < 1e-12) return NAN;
  // This form of atan2 is scale-invariant: an unnormalised quaternion
  // gives the same yaw.
  return std::atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z);
}

OdometryVerdict convert_odometry(const nav_msgs::Odometry& msg, const double axle_offset[2],
                                 double receipt_time, double previous_stamp, OdometrySample* out) {
  const auto& p = msg.pose.pose.position;
  const auto& q = msg.pose.pose.orientation;
  const double psi = yaw_from_quaternion(q.x, q.y, q.z, q.w);
  const double v = msg.twist.twist.linear.x;
  const double w = msg.twist.twist.angular.z;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(psi) || !std::isfinite(v) ||
      !std::isfinite(w))
    return OdometryVerdict::kNonFinite;

  const double stamp = msg.header.stamp.isZero() ? receipt_time : msg.header.stamp.toSec();
  if (previous_stamp >= 0) {
    if (stamp < previous_stamp) return OdometryVerdict::kBackwards;
    if (stamp == previous_stamp) return OdometryVerdict::kDuplicate;
  }

  const double c = std::cos(psi), s = std::sin(psi);
  out->stamp = stamp;
  out->pose[0] = p.x + c * axle_offset[0] - s * axle_offset[1];
  out->pose[1] = p.y + s * axle_offset[0] + c * axle_offset[1];
  out->pose[2] = psi;
  // A rigid offset does not change the forward speed or the turn rate.
  out->speed[0] = v;
  out->speed[1] = w;
  return OdometryVerdict::kAccepted;
}

}  // namespace nasmc_node
