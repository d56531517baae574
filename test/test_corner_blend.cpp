// test_corner_blend.cpp - trajectory.corner_accel: polygon and waypoint
// corners blended by a linear ramp of the path's velocity.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "nasmc/trajectory.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

nasmc_trajectory square(double corner_accel) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_SQUARE;
  t.size = 1.5;
  t.speed = 0.4;
  t.heading = 0.3;
  t.corner_accel = corner_accel;
  return t;
}

// A walk with a 150 deg turn, a pause (two points at one place) and a
// short leg that caps the blend's width.
nasmc_trajectory walk(double corner_accel) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_WAYPOINTS;
  const double pts[][3] = {{0.0, 0.0, 0.0},  {5.0, 1.5, 0.0},  {9.0, 0.3, 0.6},
                           {12.0, 0.3, 0.6}, {13.0, 0.6, 0.6}, {18.0, 0.6, 2.0}};
  t.waypoint_count = 6;
  for (int i = 0; i < t.waypoint_count; ++i) {
    t.waypoint_time[i] = pts[i][0];
    t.waypoint[i][0] = pts[i][1];
    t.waypoint[i][1] = pts[i][2];
  }
  t.corner_accel = corner_accel;
  return t;
}

double gap(const nasmc_trajectory& a, const nasmc_trajectory& b, double time) {
  double p[2], q[2];
  nasmc_trajectory_eval(&a, time, p);
  nasmc_trajectory_eval(&b, time, q);
  return std::hypot(p[0] - q[0], p[1] - q[1]);
}

// Largest acceleration by second differences, largest jump in velocity
// between neighbouring steps and largest gap to the sharp path.
struct Shape {
  double accel = 0, velocity_jump = 0, gap = 0;
};

Shape shape(const nasmc_trajectory& blended, double from, double to) {
  nasmc_trajectory sharp = blended;
  sharp.corner_accel = 0.0;
  const double h = 1e-3;
  Shape s;
  double v_prev[2] = {0, 0};
  bool have_prev = false;
  for (double time = from; time <= to; time += h) {
    double a[2], b[2], c[2];
    nasmc_trajectory_eval(&blended, time - h, a);
    nasmc_trajectory_eval(&blended, time, b);
    nasmc_trajectory_eval(&blended, time + h, c);
    s.accel =
        std::max(s.accel, std::hypot(a[0] - 2 * b[0] + c[0], a[1] - 2 * b[1] + c[1]) / (h * h));
    const double v[2] = {(c[0] - b[0]) / h, (c[1] - b[1]) / h};
    if (have_prev)
      s.velocity_jump = std::max(s.velocity_jump, std::hypot(v[0] - v_prev[0], v[1] - v_prev[1]));
    v_prev[0] = v[0];
    v_prev[1] = v[1];
    have_prev = true;
    s.gap = std::max(s.gap, gap(blended, sharp, time));
  }
  return s;
}

TEST(CornerBlend, ZeroKeepsTheSharpPath) {
  const nasmc_trajectory sharp = square(0.0);
  const nasmc_trajectory w = walk(0.0);
  for (double time = -1.0; time < 40.0; time += 0.0137) {
    double p[2];
    nasmc_trajectory_eval(&sharp, time, p);
    // the same walk round the square, by hand
    const double side_time = 1.5 / 0.4;
    const double lap = std::fmod(std::max(time, 0.0), 4 * side_time);
    const int side = std::min(3, static_cast<int>(lap / side_time));
    double x = 0, y = 0;
    for (int j = 0; j < side; ++j) {
      x += 1.5 * std::cos(0.3 + j * kPi / 2);
      y += 1.5 * std::sin(0.3 + j * kPi / 2);
    }
    const double along = 0.4 * (lap - side * side_time);
    EXPECT_NEAR(p[0], x + along * std::cos(0.3 + side * kPi / 2), 1e-9) << time;
    EXPECT_NEAR(p[1], y + along * std::sin(0.3 + side * kPi / 2), 1e-9) << time;
    double q[2];
    nasmc_trajectory_eval(&w, time, q);
    EXPECT_TRUE(std::isfinite(q[0]) && std::isfinite(q[1]));
  }
}

TEST(CornerBlend, SquareCornersAreRoundedWithinTheAccelerationAndOnTime) {
  const double accel = 0.3;
  const nasmc_trajectory blended = square(accel);
  nasmc_trajectory sharp = blended;
  sharp.corner_accel = 0.0;
  const double side_time = 1.5 / 0.4;
  // jump of the velocity at a 90 deg corner, and the blend's half-width
  const double jump = 2 * 0.4 * std::sin(kPi / 4);
  const double tau = jump / (2 * accel);
  ASSERT_LT(tau, 0.5 * side_time);
  for (int corner = 1; corner <= 6; ++corner) {
    const double tc = corner * side_time;
    // the same point outside the blend, at both of its ends and at the start
    for (double dt : {-0.6 * side_time, -tau - 1e-6, tau + 1e-6, 0.45 * side_time})
      EXPECT_LT(gap(blended, sharp, tc + dt), 1e-9) << corner << " " << dt;
    // the deepest cut is at the corner: jump tau / 4 = jump^2 / (8 accel)
    EXPECT_NEAR(gap(blended, sharp, tc), jump * jump / (8 * accel), 1e-9) << corner;
    const Shape s = shape(blended, tc - 1.5 * tau, tc + 1.5 * tau);
    EXPECT_LT(s.accel, accel * 1.001) << corner;
    EXPECT_LT(s.velocity_jump, 1e-3 * accel * 1.01) << corner;  // continuous: a * h
    EXPECT_LE(s.gap, jump * jump / (8 * accel) + 1e-9) << corner;
  }
  // the start is not a corner: the path leaves it as before
  EXPECT_LT(gap(blended, sharp, 0.0), 1e-12);
  EXPECT_LT(gap(blended, sharp, 0.5), 1e-12);
  // the heading turns through the corner instead of jumping
  const double h_mid = nasmc_trajectory_heading(&blended, side_time);
  EXPECT_NEAR(std::remainder(h_mid - (0.3 + kPi / 4), 2 * kPi), 0.0, 1e-9);
}

TEST(CornerBlend, ABlendNeverReachesIntoTheNextCorner) {
  // so low an acceleration that the blend takes half of each side
  const nasmc_trajectory blended = square(0.01);
  const double side_time = 1.5 / 0.4;
  const Shape s = shape(blended, 0.2, 4.5 * side_time);
  const double jump = 2 * 0.4 * std::sin(kPi / 4);
  // half-width capped at half a side: the ramp is steeper than asked
  EXPECT_NEAR(s.accel, jump / side_time, 1e-3);
  EXPECT_LT(s.velocity_jump, 1e-3 * jump / side_time * 1.01);
  // mid-side the point is on the sharp path
  nasmc_trajectory sharp = blended;
  sharp.corner_accel = 0.0;
  EXPECT_LT(gap(blended, sharp, 4.5 * side_time), 1e-9);
}

TEST(CornerBlend, WaypointsBlendTurnsAndPausesButNotTheEnds) {
  const double accel = 0.2;
  const nasmc_trajectory blended = walk(accel);
  nasmc_trajectory sharp = blended;
  sharp.corner_accel = 0.0;
  // the first and the last points are reached as given
  for (double time : {-1.0, 0.0, 0.05, 17.95, 18.0, 30.0})
    EXPECT_LT(gap(blended, sharp, time), 1e-12) << time;
  // every inner point is passed through a ramp of the velocity
  for (const Shape& s : {shape(blended, 0.1, 11.0), shape(blended, 14.0, 17.9)}) {
    EXPECT_LT(s.accel, accel * 1.001);
    EXPECT_LT(s.velocity_jump, 1e-3 * accel * 1.01);
  }
  // mid-leg the point is on the sharp path again
  for (double time : {2.5, 7.0, 10.5, 15.5}) EXPECT_LT(gap(blended, sharp, time), 1e-9) << time;
  // the pause: the point comes to rest at the waypoint within the pause
  double p[2];
  nasmc_trajectory_eval(&blended, 10.5, p);
  EXPECT_NEAR(p[0], 0.3, 1e-12);
  EXPECT_NEAR(p[1], 0.6, 1e-12);
  // The 1 s leg caps the blends at its ends at 0.5 s each: there the ramp
  // is steeper than asked, the jump over 1 s (0.41 m/s at its end).
  const double jump = std::hypot(0.3, 1.4 / 5.0);
  const Shape leg = shape(blended, 11.4, 13.6);
  EXPECT_NEAR(leg.accel, jump / 1.0, 1e-3);
  EXPECT_LT(leg.velocity_jump, 1e-3 * jump * 1.01);
  EXPECT_LT(gap(blended, sharp, 11.45), 1e-9);
}

TEST(CornerBlend, ValidateRefusesANegativeOrNonFiniteAcceleration) {
  char msg[128];
  for (double bad : {-0.1, std::nan(""), HUGE_VAL}) {
    nasmc_trajectory t = square(bad);
    EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), -1) << bad;
    EXPECT_NE(std::string(msg).find("trajectory.corner_accel"), std::string::npos) << msg;
  }
  nasmc_trajectory t = square(0.0);
  EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), 0) << msg;
}

}  // namespace
