// libFuzzer harness: bytes -> a sequence of nav_msgs::Odometry messages
// through nasmc_node::convert_odometry with a running previous stamp, as
// ControllerNode::on_odometry calls it, and every accepted sample into a
// default NA-SMC controller tracking the default pentagon, as the node's
// control step does. Fails when an accepted sample is non-finite or its yaw
// is outside [-pi, pi], when the verdict contradicts the stamp order, or
// when a command breaks the limits of the controller's contract.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <nav_msgs/Odometry.h>

#include "fuzz_common.h"
#include "nasmc/trajectory.h"
#include "odometry_input.hpp"

namespace {

using nasmc_node::OdometrySample;
using nasmc_node::OdometryVerdict;

// Stamps in integer nanoseconds, to judge the order without the rounding
// of toSec().
int64_t nanoseconds(uint32_t sec, uint32_t nsec) {
  return static_cast<int64_t>(sec) * 1000000000 + static_cast<int64_t>(nsec);
}

uint32_t u32(fz_reader* r) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(fz_u8(r)) << (8 * i);
  return v;
}

void set_ns(ros::Time* t, int64_t ns) {
  if (ns < 0) ns = 0;
  const int64_t max = nanoseconds(UINT32_MAX, 999999999);
  if (ns > max) ns = max;
  t->sec = static_cast<uint32_t>(ns / 1000000000);
  t->nsec = static_cast<uint32_t>(ns % 1000000000);
}

// A header stamp relative to the last one sent: the orderings that matter
// (equal, a nanosecond off, a period off, far off) plus raw fields, which
// may hold an unnormalised nsec >= 1e9.
void read_stamp(fz_reader* r, const ros::Time& last, ros::Time* stamp) {
  const int64_t base = nanoseconds(last.sec, last.nsec);
  const uint8_t tag = fz_u8(r);
  switch (tag % 8u) {
    case 0: *stamp = ros::Time(); break;  // unset: receipt time is used
    case 1: *stamp = last; break;
    case 2: set_ns(stamp, base + 1 + fz_u8(r) % 3); break;
    case 3: set_ns(stamp, base - 1 - fz_u8(r) % 3); break;
    case 4: set_ns(stamp, base + 10000000ll * (1 + fz_u8(r))); break;
    case 5: set_ns(stamp, base - 10000000ll * (1 + fz_u8(r))); break;
    default:
      stamp->sec = u32(r);
      stamp->nsec = u32(r);
      break;
  }
}

void read_quaternion(fz_reader* r, geometry_msgs::Quaternion* q) {
  const uint8_t tag = fz_u8(r);
  switch (tag % 4u) {
    case 0: {  // a unit quaternion about z, the usual odometry
      const double yaw = fz_double(r);
      q->x = 0;
      q->y = 0;
      q->z = std::sin(0.5 * yaw);
      q->w = std::cos(0.5 * yaw);
      break;
    }
    case 1:  // zero, or nearly: no orientation
      q->x = q->y = q->z = 0;
      q->w = (tag & 4u) ? 1e-7 : 0.0;
      break;
    default:  // anything, unnormalised, NaN or huge included
      q->x = fz_double(r);
      q->y = fz_double(r);
      q->z = fz_double(r);
      q->w = fz_double(r);
      break;
  }
}

// The command checks of fz_step_checked, except that the rate check is
// skipped when asked: after a sample the converter did not accept the
// node has not stepped, and after a rejected input the core sent an
// unlimited stop.
void check_step(const nasmc_controller* c, const nasmc_input* in, const nasmc_output* out,
                const double u_last[2], bool rate_check, uint64_t k) {
  const nasmc_settings* s = &c->settings;
  const bool acceptable = fz_input_acceptable(s, in) != 0;
  const bool rejected = (out->status & NASMC_STATUS_INPUT_REJECTED) != 0;
  FZ_CHECK(rejected == !acceptable, "step %llu: input acceptable %d, status 0x%x",
           static_cast<unsigned long long>(k), acceptable, out->status);
  for (int i = 0; i < 2; ++i) {
    FZ_CHECK(std::isfinite(out->u[i]), "step %llu: u[%d] = %g", static_cast<unsigned long long>(k),
             i, out->u[i]);
    FZ_CHECK(std::fabs(out->u[i]) <= s->max_speed[i], "step %llu: u[%d] = %g, max_speed %g",
             static_cast<unsigned long long>(k), i, out->u[i], s->max_speed[i]);
    if (rejected) {
      FZ_CHECK(out->u[i] == 0.0, "step %llu: rejected input but u[%d] = %g",
               static_cast<unsigned long long>(k), i, out->u[i]);
    } else if (rate_check) {
      const double step = s->max_accel[i] * s->t0;
      FZ_CHECK(std::fabs(out->u[i] - u_last[i]) <= step * (1.0 + 1e-12) + 1e-300,
               "step %llu: |u[%d] - u_prev| = %g > max_accel*T0 = %g",
               static_cast<unsigned long long>(k), i, std::fabs(out->u[i] - u_last[i]), step);
    }
  }
  fz_check_weights(c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fz_reader r = {data, size, 0};
  nasmc_settings settings;
  nasmc_settings_default(&settings);
  static nasmc_controller controller;
  nasmc_error_info info;
  FZ_CHECK(nasmc_controller_init(&controller, &settings, &info) == NASMC_OK,
           "default settings refused: %s", info.message);
  static nasmc_trajectory trajectory;
  nasmc_trajectory_default(&trajectory);
  const double t0 = controller.settings.t0;

  // The axle offset comes from the URDF: small, finite.
  double axle_offset[2] = {0, 0};
  if (fz_u8(&r) & 1u) {
    axle_offset[0] = static_cast<int8_t>(fz_u8(&r)) * 1e-3;
    axle_offset[1] = static_cast<int8_t>(fz_u8(&r)) * 1e-3;
  }

  ros::Time last_sent;         // the last header stamp sent
  ros::Time receipt(100, 0);   // ros::Time::now() of the node: finite, >= 0
  double previous_stamp = -1;  // stamp of the last accepted sample
  int64_t previous_ns = -1;    // the same in nanoseconds
  double u_last[2] = {0, 0};
  bool rate_check = false;  // the first step has no previous command
  uint64_t steps = 0;

  for (int n = 0; n < 256 && fz_more(&r); ++n) {
    nav_msgs::Odometry msg;
    read_stamp(&r, last_sent, &msg.header.stamp);
    if (!msg.header.stamp.isZero()) last_sent = msg.header.stamp;
    // The receipt clock runs forward by up to 255 ms, or jumps.
    const uint8_t clock = fz_u8(&r);
    if (clock == 255) {
      receipt.sec = u32(&r);
      receipt.nsec = u32(&r) % 1000000000u;
    } else {
      set_ns(&receipt, nanoseconds(receipt.sec, receipt.nsec) + 1000000ll * clock);
    }
    msg.pose.pose.position.x = fz_double(&r);
    msg.pose.pose.position.y = fz_double(&r);
    read_quaternion(&r, &msg.pose.pose.orientation);
    msg.twist.twist.linear.x = fz_double(&r);
    msg.twist.twist.angular.z = fz_double(&r);

    const bool from_header = !msg.header.stamp.isZero();
    const double expected_stamp = from_header ? msg.header.stamp.toSec() : receipt.toSec();
    const int64_t stamp_ns = from_header ? nanoseconds(msg.header.stamp.sec, msg.header.stamp.nsec)
                                         : nanoseconds(receipt.sec, receipt.nsec);

    OdometrySample sample;
    const OdometryVerdict verdict =
        nasmc_node::convert_odometry(msg, axle_offset, receipt.toSec(), previous_stamp, &sample);
    if (fz_trace())
      std::fprintf(
          stderr,
          "msg %d: stamp %u.%09u receipt %u.%09u prev %.9f pos (%g, %g) "
          "q (%g, %g, %g, %g) v %g w %g -> %s\n",
          n, msg.header.stamp.sec, msg.header.stamp.nsec, receipt.sec, receipt.nsec, previous_stamp,
          msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.orientation.x,
          msg.pose.pose.orientation.y, msg.pose.pose.orientation.z, msg.pose.pose.orientation.w,
          msg.twist.twist.linear.x, msg.twist.twist.angular.z, nasmc_node::verdict_name(verdict));

    // The order the verdict claims must be the order of the stamps: the
    // seconds the converter compares, and the exact nanoseconds up to the
    // rounding of toSec() (below 2 us at any uint32 second).
    if (previous_stamp >= 0 && verdict != OdometryVerdict::kNonFinite) {
      const int64_t kRounding = 2000;
      if (verdict == OdometryVerdict::kBackwards || verdict == OdometryVerdict::kDuplicate) {
        FZ_CHECK(!(expected_stamp > previous_stamp) && stamp_ns <= previous_ns + kRounding,
                 "msg %d: verdict '%s' for stamp %.9f (%lld ns) after %.9f (%lld ns)", n,
                 nasmc_node::verdict_name(verdict), expected_stamp,
                 static_cast<long long>(stamp_ns), previous_stamp,
                 static_cast<long long>(previous_ns));
      }
      if (verdict == OdometryVerdict::kAccepted) {
        FZ_CHECK(expected_stamp > previous_stamp && stamp_ns + kRounding >= previous_ns,
                 "msg %d: accepted stamp %.9f (%lld ns), not after %.9f (%lld ns)", n,
                 expected_stamp, static_cast<long long>(stamp_ns), previous_stamp,
                 static_cast<long long>(previous_ns));
      }
      if (verdict == OdometryVerdict::kDuplicate)
        FZ_CHECK(expected_stamp == previous_stamp,
                 "msg %d: duplicate for stamp %.9f, previous %.9f", n, expected_stamp,
                 previous_stamp);
    }
    if (verdict != OdometryVerdict::kAccepted) {
      rate_check = false;
      continue;
    }

    FZ_CHECK(std::isfinite(sample.stamp) && sample.stamp >= 0 && fz_all_finite(sample.pose, 3) &&
                 fz_all_finite(sample.speed, 2),
             "msg %d: accepted a non-finite sample: stamp %g pose (%g, %g, %g) "
             "speed (%g, %g)",
             n, sample.stamp, sample.pose[0], sample.pose[1], sample.pose[2], sample.speed[0],
             sample.speed[1]);
    FZ_CHECK(sample.pose[2] >= -M_PI && sample.pose[2] <= M_PI,
             "msg %d: yaw %.17g outside [-pi, pi]", n, sample.pose[2]);
    FZ_CHECK(sample.stamp == expected_stamp, "msg %d: stamp %.9f, expected %.9f", n, sample.stamp,
             expected_stamp);
    FZ_CHECK(
        sample.speed[0] == msg.twist.twist.linear.x && sample.speed[1] == msg.twist.twist.angular.z,
        "msg %d: speed (%g, %g) is not the twist's (%g, %g)", n, sample.speed[0], sample.speed[1],
        msg.twist.twist.linear.x, msg.twist.twist.angular.z);
    previous_stamp = sample.stamp;
    previous_ns = stamp_ns;

    nasmc_input in;
    nasmc_input_fill(&in, sample.pose, sample.speed, &trajectory, static_cast<double>(steps) * t0,
                     t0);
    nasmc_output out;
    nasmc_controller_step(&controller, &in, &out);
    ++steps;
    if (fz_trace())
      std::fprintf(stderr, "  step %llu: u (%g, %g) status 0x%x\n",
                   static_cast<unsigned long long>(steps), out.u[0], out.u[1], out.status);
    check_step(&controller, &in, &out, u_last, rate_check, steps);
    rate_check = (out.status & NASMC_STATUS_INPUT_REJECTED) == 0;
    u_last[0] = out.u[0];
    u_last[1] = out.u[1];
  }
  return 0;
}
