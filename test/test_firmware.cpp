// test_firmware.cpp - the core's model of the robot's firmware (firmware.c):
// the acceleration limit it was not told, the command delay it estimates,
// what it refuses to learn from, and the reference governor's bounds.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace {

constexpr double kT0 = 0.1;

nasmc_settings controller_defaults() {
  nasmc_settings s;
  nasmc_settings_default(&s);
  return s;
}

nasmc_plant_settings robot(nasmc_robot_id id, double accel_lin, double accel_ang, int delay) {
  nasmc_plant_settings p;
  nasmc_plant_settings_default(&p);
  p.theta = *nasmc_robot_theta(id);
  p.max_accel[0] = accel_lin;
  p.max_accel[1] = accel_ang;
  p.delay_steps = delay;
  p.initial_pose[0] = -0.2;  // the shipped scenarios' start: behind the path
  p.odometry_noise_std[0] = 0.001;
  p.odometry_noise_std[1] = 0.002;
  p.odometry_noise_std[2] = 0.002;
  p.seed = 11 + id + 7 * delay;
  return p;
}

nasmc_trajectory pentagon(double speed) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.speed = speed;
  return t;
}

// The closed loop as nasmc_sim runs it: the reference at the governor's
// clock, the oracle fed the true robot.
struct ClosedLoop {
  nasmc_plant plant;
  nasmc_controller ctl;
  nasmc_trajectory traj;
  double lag = 0, rate = 1;

  ClosedLoop(const nasmc_settings& s, const nasmc_plant_settings& ps, const nasmc_trajectory& t)
      : traj(t) {
    nasmc_error_info info;
    EXPECT_EQ(nasmc_controller_init(&ctl, &s, &info), NASMC_OK) << info.message;
    EXPECT_EQ(nasmc_plant_init(&plant, &ps, nullptr, 0), 0);
  }

  void steps(long n, const std::function<void(long, const nasmc_output&)>& visit) {
    for (long i = 0; i < n; ++i) {
      const long k = static_cast<long>(plant.step);
      nasmc_odometry o;
      nasmc_plant_measure(&plant, &o);
      nasmc_input in;
      nasmc_input_fill(&in, o.pose, o.speed, &traj, k * kT0 - lag, rate * kT0);
      nasmc_controller_set_oracle_theta(&ctl, &plant.theta_now, nullptr);
      nasmc_output out;
      nasmc_controller_step(&ctl, &in, &out);
      lag = out.reference_lag;
      rate = out.reference_rate;
      if (visit) visit(k, out);
      nasmc_plant_step(&plant, out.u);
    }
  }

  // RMS of the control point's distance to the reference over steps
  // from..n-1 of n more [m].
  double rms_error(long n, long from) {
    double sq = 0;
    long count = 0;
    steps(n, [&](long k, const nasmc_output&) {
      if (k < from) return;
      double r[2];
      nasmc_trajectory_eval(&traj, k * kT0, r);
      const double e = std::hypot(r[0] - plant.point[0], r[1] - plant.point[1]);
      sq += e * e;
      ++count;
    });
    return std::sqrt(sq / count);
  }
};

// ------------------------------------------------------- limit detector

// The firmware at 0.3 m/s^2, the controller at its default 1.0: within
// 5 s the limit in effect is within 20 % of the robot's, the status and
// the output say so, and g_hat never falls towards g_min.
TEST(LimitDetector, FindsAFirmwareLimitItWasNotTold) {
  for (int id = 0; id < NASMC_ROBOT_COUNT; ++id) {
    const nasmc_settings s = controller_defaults();
    // 0.4 m behind a path at 0.3 m/s: the start needs the acceleration
    nasmc_plant_settings ps = robot(static_cast<nasmc_robot_id>(id), 0.3, 5.0, 1);
    ps.initial_pose[0] = -0.4;
    ClosedLoop run(s, ps, pentagon(0.3));
    double g_lowest = 1e9;
    nasmc_output last{};
    run.steps(50, [&](long, const nasmc_output& out) {
      g_lowest = std::fmin(g_lowest, run.ctl.state.w_g[0]);
      last = out;
    });
    EXPECT_NEAR(last.accel_limit[0], 0.3, 0.2 * 0.3)
        << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
    EXPECT_TRUE(last.status & NASMC_STATUS_LIMIT_OBSERVED);
    EXPECT_EQ(last.accel_limit[1], s.max_accel[1]);
    run.steps(1000, [&](long, const nasmc_output&) {
      g_lowest = std::fmin(g_lowest, run.ctl.state.w_g[0]);
    });
    EXPECT_GT(g_lowest, 2 * s.g_min) << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
  }
}

// Below the old floor of 0.3 max_accel: the firmware at 0.2 m/s^2, the
// controller at 1.0. Within 60 s the limit in effect is within 20 % of
// the robot's, g_hat never falls onto g_min (its start transient takes it
// to 0.077-0.087 on these robots, g_min is 0.05), and the tracking from
// 60 s to 210 s is within 1.3x of the run told the limit.
TEST(LimitDetector, FindsAFirmwareLimitOfAFifthOfItsOwn) {
  for (int id = 0; id < NASMC_ROBOT_COUNT; ++id) {
    const nasmc_robot_id rid = static_cast<nasmc_robot_id>(id);
    nasmc_plant_settings ps = robot(rid, 0.2, 5.0, 1);
    ps.initial_pose[0] = -0.4;
    const nasmc_settings s = controller_defaults();
    ClosedLoop run(s, ps, pentagon(0.3));
    nasmc_settings told_settings = controller_defaults();
    told_settings.max_accel[0] = 0.2;
    ClosedLoop told(told_settings, ps, pentagon(0.3));
    double g_lowest = 1e9;
    long found = -1;
    run.steps(600, [&](long k, const nasmc_output& out) {
      g_lowest = std::fmin(g_lowest, run.ctl.state.w_g[0]);
      if (found < 0 && std::fabs(out.accel_limit[0] - 0.2) <= 0.2 * 0.2) found = k;
    });
    const double rms = run.rms_error(1500, 600);
    const double rms_told = told.rms_error(2100, 600);
    std::printf(
        "[ measured ] %s: limit within 20 %% of 0.2 m/s^2 at step %ld, lowest g_hat %.3f, rms "
        "%.1f mm (told %.1f)\n",
        nasmc_robot_name(rid), found, g_lowest, 1e3 * rms, 1e3 * rms_told);
    EXPECT_GE(found, 0) << nasmc_robot_name(rid);
    EXPECT_NEAR(run.ctl.state.fw.accel_limit[0], 0.2, 0.2 * 0.2) << nasmc_robot_name(rid);
    EXPECT_GT(g_lowest, 1.3 * s.g_min) << nasmc_robot_name(rid);
    EXPECT_LT(rms, 1.3 * rms_told) << nasmc_robot_name(rid);
  }
}

// The slow pentagon of pentagon_load_firmware.yaml from its start 0.2 m
// behind, on the two robots whose start shows it: the controller's command
// settles while the robot, at 0.3 m/s^2, is still ramping towards it, too
// short a ramp of the command for the ramp comparison. The robot closes
// the gap by the same step each sample, where a first-order robot would
// close the same share of it. Within 5 s the limit in effect is within
// 20 % of the robot's. (On the other three robots the command keeps
// ramping along ahead of the robot, a constant gap that a sluggish robot
// would show as well: neither test of the detector finds their limit in
// the first 40 s of this path.)
TEST(LimitDetector, FindsALimitFromAGapClosedAtAConstantRate) {
  for (auto id : {NASMC_ROBOT_P2_WITH_COMPUTER, NASMC_ROBOT_P3DX_WITHOUT_LASER}) {
    const nasmc_settings s = controller_defaults();
    ClosedLoop run(s, robot(id, 0.3, 5.0, 0), pentagon(0.2));
    nasmc_output last{};
    run.steps(50, [&](long, const nasmc_output& out) { last = out; });
    EXPECT_NEAR(last.accel_limit[0], 0.3, 0.2 * 0.3) << nasmc_robot_name(id);
    EXPECT_TRUE(last.status & NASMC_STATUS_LIMIT_OBSERVED) << nasmc_robot_name(id);
    EXPECT_EQ(last.accel_limit[1], s.max_accel[1]);
  }
}

// The limit detector judges the linear limit in effect once the robot has
// followed a ramp of the model's command as a lag does, DETECT_RUN (5)
// samples in a row, or once it lowers or raises the limit; a new
// configured limit is judged afresh. On the P2 at the 1.0 m/s^2 it was
// told, the start of the pentagon at 0.4 m/s shows it within 2 s (9
// samples measured); at 0.2 m/s no ramp of 30 s is steep enough, and the
// linear command keeps (16) as printed.
TEST(LimitDetector, JudgesTheLinearLimitAtTheFirstRampsAndAfreshOnANewLimit) {
  const nasmc_settings s = controller_defaults();
  const nasmc_plant_settings ps = robot(NASMC_ROBOT_P2_WITH_COMPUTER, 1.0, 5.0, 0);
  ClosedLoop run(s, ps, pentagon(0.4));
  EXPECT_EQ(run.ctl.state.fw.limit_judged[0], 0);
  long judged_at = -1;
  run.steps(300, [&](long k, const nasmc_output&) {
    if (judged_at < 0 && run.ctl.state.fw.limit_judged[0]) judged_at = k;
  });
  ASSERT_GE(judged_at, 0);
  EXPECT_LE(judged_at, 20);
  ClosedLoop slow(s, ps, pentagon(0.2));
  slow.steps(300, nullptr);
  EXPECT_EQ(slow.ctl.state.fw.limit_judged[0], 0);
  EXPECT_EQ(run.ctl.state.fw.accel_limit[0], s.max_accel[0]);  // judged, not lowered
  nasmc_settings lower = run.ctl.settings;
  lower.max_accel[0] = 0.5;
  ASSERT_EQ(nasmc_controller_set_limits(&run.ctl, lower.max_speed, lower.max_accel, nullptr),
            NASMC_OK);
  EXPECT_EQ(run.ctl.state.fw.limit_judged[0], 0);
}

// A robot whose firmware allows what the controller assumes keeps that
// limit, on every identified robot, with a speed bias, slip and a load
// change that make its speeds lag its commands.
TEST(LimitDetector, LeavesAFastEnoughRobotAlone) {
  for (int id = 0; id < NASMC_ROBOT_COUNT; ++id) {
    const nasmc_settings s = controller_defaults();
    nasmc_plant_settings ps = robot(static_cast<nasmc_robot_id>(id), 1.0, 5.0, 0);
    ps.speed_bias[0] = 0.01;
    ps.speed_bias[1] = 0.01;
    ps.slip_std = 0.0005;
    ps.load_change_count = 1;
    ps.load_changes[0].time = 60.0;
    for (double& v : ps.load_changes[0].theta_scale) v = 1.0;
    ps.load_changes[0].theta_scale[0] = ps.load_changes[0].theta_scale[1] = 1.5;
    ClosedLoop run(s, ps, pentagon(0.2));
    double lowest[2] = {1e9, 1e9};
    run.steps(1500, [&](long, const nasmc_output& out) {
      for (int i = 0; i < 2; ++i) lowest[i] = std::fmin(lowest[i], out.accel_limit[i]);
    });
    EXPECT_GE(lowest[0], 0.8 * s.max_accel[0]) << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
    EXPECT_GE(lowest[1], 0.8 * s.max_accel[1]) << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
  }
}

// A limit in effect below what the robot does (an old observation, a
// firmware setting raised since) climbs back, by 10 % each time the robot
// keeps up with a ramp at the limit for 5 samples: slowly, since it takes
// ramps that the path asks for.
TEST(LimitDetector, RaisesTheLimitWhenTheRobotKeepsUp) {
  const nasmc_settings s = controller_defaults();
  ClosedLoop run(s, robot(NASMC_ROBOT_P3DX_WITH_LASER, 1.0, 5.0, 0), pentagon(0.3));
  run.ctl.state.fw.accel_limit[0] = 0.2;
  nasmc_output last{};
  run.steps(1200, [&](long, const nasmc_output& out) { last = out; });
  EXPECT_GE(last.accel_limit[0], 0.2 * 1.1 * 1.1 - 1e-12);  // two raises at least
  EXPECT_LE(last.accel_limit[0], s.max_accel[0]);
  EXPECT_EQ(run.ctl.state.fw.limit_judged[0], 1);
}

// A heavily loaded robot lags a ramp as a lower firmware limit does: the
// Pioneer 3DX without laser (theta1 0.53 s) at 2.2 times its inertia, told
// its firmware's 0.65 m/s^2, as on seed 1 case 152 of the sweep. Without
// the candidate limits the detector lowered it to the floor, 0.25, here.
// The candidate with the limit told explains its speeds best: kept.
TEST(LimitDetector, CandidateLimitsKeepAToldLimitOnALoadedRobot) {
  nasmc_settings s = controller_defaults();
  s.max_accel[0] = 0.65;
  nasmc_plant_settings ps = robot(NASMC_ROBOT_P3DX_WITHOUT_LASER, 0.65, 5.0, 0);
  ps.load_change_count = 1;
  ps.load_changes[0].time = 20.0;
  for (double& v : ps.load_changes[0].theta_scale) v = 1.0;
  ps.load_changes[0].theta_scale[0] = 2.2;
  ps.load_changes[0].theta_scale[1] = 1.7;
  ClosedLoop run(s, ps, pentagon(0.385));
  double lowest = 1e9;
  run.steps(1500,
            [&](long, const nasmc_output& out) { lowest = std::fmin(lowest, out.accel_limit[0]); });
  std::printf("[ measured ] loaded 3DX told 0.65 m/s^2: lowest linear limit in effect %.3f\n",
              lowest);
  EXPECT_GE(lowest, 0.8 * s.max_accel[0]);
}

TEST(LimitDetector, OffKeepsTheConfiguredLimit) {
  nasmc_settings s = controller_defaults();
  s.detect_limits = 0;
  ClosedLoop run(s, robot(NASMC_ROBOT_P2_WITH_COMPUTER, 0.3, 5.0, 1), pentagon(0.2));
  run.steps(200, [&](long, const nasmc_output& out) {
    EXPECT_EQ(out.accel_limit[0], s.max_accel[0]);
    EXPECT_FALSE(out.status & NASMC_STATUS_LIMIT_OBSERVED);
  });
}

// --------------------------------------------------------------- delay

// delay_steps auto: the estimate settles on the robot's delay, for delays
// of 0 to 3 samples and at firmware-like and generous limits.
TEST(DelayEstimate, FindsTheRobotsDelay) {
  for (int delay = 0; delay <= 3; ++delay) {
    for (double accel : {0.3, 1.0}) {
      nasmc_settings s = controller_defaults();
      s.max_accel[0] = accel;  // told the limit: this test is about the delay
      s.max_accel[1] = 1.745;
      ClosedLoop run(s, robot(NASMC_ROBOT_P3DX_SECOND_ID, accel, 1.745, delay), pentagon(0.2));
      int last = -1, changes_late = 0;
      run.steps(600, [&](long k, const nasmc_output& out) {
        if (k > 300 && out.delay_steps != last) ++changes_late;
        last = out.delay_steps;
      });
      EXPECT_EQ(last, delay) << "accel " << accel;
      EXPECT_EQ(changes_late, 0) << "delay " << delay << " accel " << accel;
    }
  }
}

// A limit the controller was not told (0.3 m/s^2 against its 1.0) makes
// the robot's first ramp slower than the firmware model's, which a longer
// delay would explain. Once the limit is found, the candidates are judged
// afresh: the estimate settles on the robot's delay of 0 and keeps it.
TEST(DelayEstimate, SettlesOnTheDelayOnceAnUntoldLimitIsFound) {
  for (int id = 0; id < NASMC_ROBOT_COUNT; ++id) {
    const nasmc_settings s = controller_defaults();
    ClosedLoop run(s, robot(static_cast<nasmc_robot_id>(id), 0.3, 5.0, 0), pentagon(0.2));
    int last = -1, changes_late = 0;
    run.steps(900, [&](long k, const nasmc_output& out) {
      if (k > 300 && out.delay_steps != last) ++changes_late;
      last = out.delay_steps;
    });
    EXPECT_EQ(last, 0) << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
    EXPECT_EQ(changes_late, 0) << nasmc_robot_name(static_cast<nasmc_robot_id>(id));
  }
}

TEST(DelayEstimate, AFixedDelayIsKept) {
  nasmc_settings s = controller_defaults();
  s.delay_steps = 2;
  ClosedLoop run(s, robot(NASMC_ROBOT_P2_WITH_COMPUTER, 1.0, 5.0, 0), pentagon(0.2));
  run.steps(300, [&](long, const nasmc_output& out) { EXPECT_EQ(out.delay_steps, 2); });
}

// -------------------------------------------------------------- governor

// An infeasible corner (0.5 m/s into a 72 degree turn at 1.745 rad/s^2):
// the clock never lags more than max_lag, never runs ahead of time, its
// rate stays in [min_rate, max_rate], and the lag is made up after the
// corner.
TEST(Governor, LagIsBoundedAndMadeUp) {
  nasmc_settings s = controller_defaults();
  s.governor_enabled = 1;
  nasmc_trajectory corners = pentagon(0.5);
  corners.size = 4.0;  // 8 s a side: time to make up each corner's lag
  ClosedLoop run(s, robot(NASMC_ROBOT_P3DX_WITH_LASER, 0.3, 1.745, 1), corners);
  double lag_max = 0;
  int slowed = 0, back_to_zero = 0;
  double prev_lag = 0;
  run.steps(1200, [&](long, const nasmc_output& out) {
    EXPECT_GE(out.reference_lag, 0.0);
    EXPECT_LE(out.reference_lag, s.governor_max_lag + 1e-12);
    EXPECT_GE(out.reference_rate, s.governor_min_rate - 1e-12);
    EXPECT_LE(out.reference_rate, s.governor_max_rate + 1e-12);
    EXPECT_TRUE(std::isfinite(out.u[0]) && std::isfinite(out.u[1]));
    if (out.reference_rate < 1.0) ++slowed;
    if (prev_lag > 0 && out.reference_lag == 0) ++back_to_zero;
    prev_lag = out.reference_lag;
    lag_max = std::fmax(lag_max, out.reference_lag);
  });
  EXPECT_GT(slowed, 0);
  EXPECT_GT(lag_max, 0.0);
  EXPECT_GE(back_to_zero, 2);  // made up after corners
}

TEST(Governor, OffLeavesTheClockAlone) {
  nasmc_settings s = controller_defaults();  // off by default
  ClosedLoop run(s, robot(NASMC_ROBOT_P3DX_WITH_LASER, 0.3, 1.745, 1), pentagon(0.5));
  run.steps(400, [&](long, const nasmc_output& out) {
    EXPECT_EQ(out.reference_rate, 1.0);
    EXPECT_EQ(out.reference_lag, 0.0);
    EXPECT_FALSE(out.status & NASMC_STATUS_GOVERNOR_ACTIVE);
  });
}

// ------------------------------------------- what the robot applied

// After a rejected input the zero goes to the firmware like any command:
// the next command is one rate step from where the firmware's ramp down
// is, and the channel learns nothing until the ramp has shown.
TEST(AppliedCommand, ARejectedInputRampsDownAtTheLimitAndTeachesNothing) {
  nasmc_settings s = controller_defaults();
  s.delay_steps = 0;
  ClosedLoop run(s, robot(NASMC_ROBOT_P2_WITH_COMPUTER, 1.0, 5.0, 0), pentagon(0.2));
  run.steps(80, nullptr);
  const double before = run.ctl.state.fw.applied[0];
  ASSERT_GT(before, 0.15);
  nasmc_input bad;
  std::memset(&bad, 0, sizeof bad);
  bad.speed[0] = NAN;
  nasmc_output out;
  nasmc_controller_step(&run.ctl, &bad, &out);
  EXPECT_EQ(out.u[0], 0.0);
  const double ramped = run.ctl.state.fw.applied[0];
  EXPECT_NEAR(ramped, before - s.max_accel[0] * kT0, 1e-12);
  const nasmc_state held = run.ctl.state;
  nasmc_plant_step(&run.plant, out.u);
  run.steps(1, [&](long, const nasmc_output& o) {
    EXPECT_LE(std::fabs(o.u[0] - ramped), s.max_accel[0] * kT0 + 1e-12);
    EXPECT_TRUE(o.status & NASMC_STATUS_ADAPTATION_FROZEN);
  });
  EXPECT_EQ(std::memcmp(run.ctl.state.w_f, held.w_f, sizeof held.w_f), 0);
  EXPECT_EQ(std::memcmp(run.ctl.state.w_g, held.w_g, sizeof held.w_g), 0);
}

// set_limits: validated, the learned state kept, the limit in effect
// restarts from the new max_accel.
TEST(AppliedCommand, SetLimitsKeepsWhatWasLearned) {
  const nasmc_settings s = controller_defaults();
  ClosedLoop run(s, robot(NASMC_ROBOT_P2_WITH_COMPUTER, 0.3, 5.0, 1), pentagon(0.2));
  run.steps(300, nullptr);
  const nasmc_state learned = run.ctl.state;
  const double speed[2] = {0.5, 1.0}, accel[2] = {0.4, 2.0};
  nasmc_error_info info;
  ASSERT_EQ(nasmc_controller_set_limits(&run.ctl, speed, accel, &info), NASMC_OK);
  EXPECT_EQ(std::memcmp(run.ctl.state.w_f, learned.w_f, sizeof learned.w_f), 0);
  EXPECT_EQ(std::memcmp(run.ctl.state.rls_cov, learned.rls_cov, sizeof learned.rls_cov), 0);
  EXPECT_EQ(run.ctl.state.fw.accel_limit[0], 0.4);
  EXPECT_EQ(run.ctl.settings.max_speed[0], 0.5);
  const double bad[2] = {-1.0, 2.0};
  EXPECT_EQ(nasmc_controller_set_limits(&run.ctl, speed, bad, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_NE(std::string(info.message).find("max_accel"), std::string::npos) << info.message;
  EXPECT_EQ(run.ctl.settings.max_accel[0], 0.4);  // refused: unchanged
  EXPECT_EQ(nasmc_controller_set_limits(nullptr, speed, accel, &info), NASMC_ERR_NULL);
}

// With a delay the command meets the state d samples on: the NA-SMC and
// the oracle predict it from their commands in flight, and track a
// delayed robot almost as well as an undelayed one.
TEST(Predictor, DelayCostsLittleWhenPredicted) {
  for (nasmc_controller_type type : {NASMC_NASMC, NASMC_ORACLE}) {
    double rms[2];
    for (int delay : {0, 2}) {
      nasmc_settings s = controller_defaults();
      s.type = type;
      s.delay_steps = delay;
      ClosedLoop run(s, robot(NASMC_ROBOT_P3DX_WITH_LASER, 1.0, 5.0, delay), pentagon(0.2));
      rms[delay == 0 ? 0 : 1] = run.rms_error(1500, 500);
    }
    EXPECT_LT(rms[1], 2.0 * rms[0] + 0.002)
        << nasmc_controller_type_name(type) << " " << rms[0] << " " << rms[1];
  }
}

// A speed bias (a drag the model does not know) through a delay of 2: the
// prediction across the delay carries the model's error twice, and an
// integral of the predicted error would leave it as an offset (sweep seed
// 3 case 45: the oracle 42 mm, smc and pid 137 mm). The integrals add the
// mean error of the predictions, so every law with an integral holds the
// circle as closely as the noise lets it.
TEST(Predictor, ASpeedBiasThroughTheDelayLeavesNoOffset) {
  for (nasmc_controller_type type : {NASMC_NASMC, NASMC_ORACLE, NASMC_SMC, NASMC_PID}) {
    nasmc_settings s = controller_defaults();
    s.type = type;
    s.max_accel[0] = 0.35;
    s.max_accel[1] = 4.4;
    s.delay_steps = 2;
    nasmc_plant_settings p = robot(NASMC_ROBOT_P3DX_WITHOUT_LASER, 0.35, 4.4, 2);
    p.speed_bias[0] = -0.019;
    p.speed_bias[1] = -0.0043;
    p.initial_pose[0] = 0.0;
    nasmc_trajectory t;
    nasmc_trajectory_default(&t);
    t.type = NASMC_TRAJ_CIRCLE;
    t.radius = 1.5;
    t.center[0] = 0.0;
    t.center[1] = 1.5;
    t.speed = 0.4;
    ClosedLoop run(s, p, t);
    const double rms = run.rms_error(1000, 500);
    std::printf("[ measured ] %s: RMS %.1f mm after 50 s\n", nasmc_controller_type_name(type),
                1e3 * rms);
    EXPECT_LT(rms, 0.01) << nasmc_controller_type_name(type);
  }
}

}  // namespace
