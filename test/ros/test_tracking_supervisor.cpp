#include <gtest/gtest.h>

#include <cmath>

#include "tracking_supervisor.hpp"

namespace nasmc_node {
namespace {

const double kT0 = 0.1;
const double kDecel[2] = {0.3, 1.745};

// A supervisor whose robot has been on the path (within the bound) once.
TrackingSupervisor on_the_path(const SupervisorLimits& limits = SupervisorLimits()) {
  TrackingSupervisor s(limits);
  s.on_step(-100, 0.0);
  return s;
}

// Steps at T0 from t with a constant error until the supervisor trips;
// returns the time of the trip, or -1 after `steps`.
double step_until_trip(TrackingSupervisor* s, double t, double error, int steps) {
  for (int k = 0; k < steps; ++k, t += kT0)
    if (s->on_step(t, error) != SupervisorTrip::kNone) return t;
  return -1;
}

TEST(TrackingSupervisor, TripsAfterTheErrorStaysBeyondTheBoundForTheDuration) {
  TrackingSupervisor s = on_the_path();
  EXPECT_EQ(-1, step_until_trip(&s, 0, 0.49, 100));
  const double t = step_until_trip(&s, 10, 0.51, 100);
  EXPECT_NEAR(11.0, t, 1e-9);
  EXPECT_EQ(SupervisorTrip::kPositionError, s.tripped());
  EXPECT_NE(std::string::npos, s.reason().find("0.510 m")) << s.reason();
  // Tripped: further steps report nothing new and the trip holds.
  EXPECT_EQ(SupervisorTrip::kNone, s.on_step(12, 0.0));
  EXPECT_EQ(SupervisorTrip::kPositionError, s.tripped());
}

TEST(TrackingSupervisor, AnErrorBackWithinTheBoundRestartsTheTimer) {
  TrackingSupervisor s = on_the_path();
  double t = 0;
  for (int round = 0; round < 5; ++round) {
    EXPECT_EQ(-1, step_until_trip(&s, t, 0.8, 9));  // 0.8 s beyond: not yet
    t += 0.9;
    EXPECT_EQ(SupervisorTrip::kNone, s.on_step(t, 0.1));
    t += kT0;
  }
  EXPECT_EQ(SupervisorTrip::kNone, s.tripped());
}

TEST(TrackingSupervisor, ZeroDurationTripsOnTheFirstStepBeyond) {
  SupervisorLimits l;
  l.max_error_duration = 0;
  TrackingSupervisor s = on_the_path(l);
  EXPECT_EQ(SupervisorTrip::kPositionError, s.on_step(3.0, 0.6));
}

TEST(TrackingSupervisor, AfterRearmTheRobotMayComeBackButNotDriftFurther) {
  TrackingSupervisor s = on_the_path();
  ASSERT_GT(step_until_trip(&s, 0, 1.2, 100), 0);
  s.rearm();
  EXPECT_EQ(SupervisorTrip::kNone, s.tripped());
  // Starts 1.2 m off: bound 1.7 m while coming back.
  EXPECT_EQ(-1, step_until_trip(&s, 20, 1.2, 1));
  EXPECT_TRUE(s.recovering());
  EXPECT_NEAR(1.7, s.position_bound(), 1e-12);
  EXPECT_EQ(-1, step_until_trip(&s, 20.1, 1.0, 50));
  // Back within 0.5 m: the normal bound again.
  EXPECT_EQ(-1, step_until_trip(&s, 30, 0.3, 1));
  EXPECT_FALSE(s.recovering());
  EXPECT_NEAR(0.5, s.position_bound(), 1e-12);
  EXPECT_GT(step_until_trip(&s, 31, 0.6, 20), 0);
}

TEST(TrackingSupervisor, DriftingFurtherWhileRecoveringTrips) {
  TrackingSupervisor s = on_the_path();
  ASSERT_GT(step_until_trip(&s, 0, 1.0, 100), 0);
  s.rearm();
  EXPECT_EQ(-1, step_until_trip(&s, 20, 1.0, 1));
  const double t = step_until_trip(&s, 20.1, 1.6, 100);
  EXPECT_NEAR(21.1, t, 1e-9);
  EXPECT_NE(std::string::npos, s.reason().find("recovering")) << s.reason();
}

TEST(TrackingSupervisor, ARobotStartingAwayFromTheReferenceMayComeToIt) {
  TrackingSupervisor s;  // as at start-up: armed as after ~start
  double t = 0;
  for (double e = 2.0; e > 0.05; e -= 0.02, t += kT0)
    ASSERT_EQ(SupervisorTrip::kNone, s.on_step(t, e)) << e;
  EXPECT_FALSE(s.recovering());
  // Once on the path, the normal bound.
  EXPECT_GT(step_until_trip(&s, t, 0.6, 20), 0);
}

TEST(TrackingSupervisor, ARobotStartingAwayThatDriftsFurtherTrips) {
  TrackingSupervisor s;
  EXPECT_EQ(-1, step_until_trip(&s, 0, 2.0, 1));
  EXPECT_NEAR(2.5, s.position_bound(), 1e-12);
  EXPECT_GT(step_until_trip(&s, 0.1, 2.6, 20), 0);
}

TEST(TrackingSupervisor, BrakingAtTheFirmwareRateIsNotMoving) {
  TrackingSupervisor s;
  // Zero sent at 0.4 m/s; the firmware brakes at 0.3 m/s^2: 1.33 s.
  double t = 0;
  for (double v = 0.4; v > 0; v -= 0.3 * kT0, t += kT0) {
    const double speed[2] = {v, 0};
    EXPECT_EQ(SupervisorTrip::kNone, s.on_zero_command(t, speed, kDecel)) << t;
  }
  const double rest[2] = {0, 0};
  for (int k = 0; k < 100; ++k, t += kT0)
    EXPECT_EQ(SupervisorTrip::kNone, s.on_zero_command(t, rest, kDecel));
}

TEST(TrackingSupervisor, MovingWhileCommandedZeroTrips) {
  TrackingSupervisor s;
  const double rest[2] = {0, 0};
  double t = 0;
  for (int k = 0; k < 30; ++k, t += kT0) s.on_zero_command(t, rest, kDecel);
  const double pushed[2] = {0.2, 0};
  double tripped_at = -1;
  const double push_start = t;
  for (int k = 0; k < 30 && tripped_at < 0; ++k, t += kT0)
    if (s.on_zero_command(t, pushed, kDecel) == SupervisorTrip::kMovingWhileStopped) tripped_at = t;
  EXPECT_NEAR(push_start + 1.0, tripped_at, 1e-9);
  EXPECT_NE(std::string::npos, s.reason().find("0.200 m/s")) << s.reason();
}

TEST(TrackingSupervisor, TurningInPlaceWhileCommandedZeroTrips) {
  TrackingSupervisor s;
  const double spinning[2] = {0, 0.5};
  double t = 0;
  SupervisorTrip trip = SupervisorTrip::kNone;
  for (int k = 0; k < 60 && trip == SupervisorTrip::kNone; ++k, t += kT0)
    trip = s.on_zero_command(t, spinning, kDecel);
  EXPECT_EQ(SupervisorTrip::kMovingWhileStopped, trip);
}

TEST(TrackingSupervisor, AStepRestartsTheZeroCommandAllowance) {
  TrackingSupervisor s;
  const double moving[2] = {0.3, 0};
  double t = 0;
  for (int round = 0; round < 10; ++round) {
    // Tracking, then a short hold (a stale sample) at speed: never a trip.
    for (int k = 0; k < 5; ++k, t += kT0) EXPECT_EQ(SupervisorTrip::kNone, s.on_step(t, 0.05));
    for (int k = 0; k < 3; ++k, t += kT0)
      EXPECT_EQ(SupervisorTrip::kNone, s.on_zero_command(t, moving, kDecel));
  }
}

TEST(TrackingSupervisor, NonFiniteErrorIsNotJudged) {
  TrackingSupervisor s;
  EXPECT_EQ(-1, step_until_trip(&s, 0, std::nan(""), 100));
}

TEST(TrackingSupervisor, LimitsAreValidated) {
  SupervisorLimits l;
  EXPECT_EQ("", validate_supervisor_limits(l));
  l.max_position_error = 0;
  EXPECT_NE(std::string::npos, validate_supervisor_limits(l).find("~max_position_error"));
  l = SupervisorLimits();
  l.max_error_duration = -1;
  EXPECT_NE(std::string::npos, validate_supervisor_limits(l).find("~max_error_duration"));
  l = SupervisorLimits();
  l.max_idle_speed[1] = std::nan("");
  EXPECT_NE(std::string::npos, validate_supervisor_limits(l).find("~max_idle_speed"));
  l = SupervisorLimits();
  l.stop_allowance = -0.1;
  EXPECT_NE(std::string::npos, validate_supervisor_limits(l).find("~stop_allowance"));
}

}  // namespace
}  // namespace nasmc_node
