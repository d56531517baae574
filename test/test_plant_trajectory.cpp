// test_plant_trajectory.cpp - the simulated Pioneer (plant.h) and the
// reference trajectories (trajectory.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nasmc/model.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"
#include "reference_eigen.hpp"

namespace {

constexpr double kT0 = 0.1;  // [s]
constexpr double kA = 0.2;   // [m]
constexpr double kTight = 1e-12;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg72 = 72.0 * kPi / 180.0;

Eigen::VectorXd to_vec(const double* v, int n) {
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) r(i) = v[i];
  return r;
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

nasmc_plant make_plant(const nasmc_plant_settings& s) {
  nasmc_plant p;
  char msg[256] = {0};
  EXPECT_EQ(nasmc_plant_init(&p, &s, msg, sizeof msg), 0) << msg;
  return p;
}

// ---------------------------------------------------------------- plant

TEST(Plant, DefaultsAreThePioneer2WithComputerWithoutDisturbance) {
  // plant.h: speed limits 0.75 m/s, 1.745 rad/s; firmware acceleration
  // limits 1 m/s^2 and 5 rad/s^2.
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  const nasmc_theta* p2 = nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(s.theta.theta[i], p2->theta[i]);
  EXPECT_DOUBLE_EQ(s.t0, kT0);
  EXPECT_DOUBLE_EQ(s.a, kA);
  EXPECT_DOUBLE_EQ(s.max_speed[0], 0.75);
  EXPECT_NEAR(s.max_speed[1], 1.745, 1e-3);
  EXPECT_DOUBLE_EQ(s.max_accel[0], 1.0);
  EXPECT_DOUBLE_EQ(s.max_accel[1], 5.0);
  EXPECT_EQ(s.delay_steps, 0);
  EXPECT_EQ(s.slip_std, 0.0);
  EXPECT_EQ(s.speed_noise_std[0], 0.0);
  EXPECT_EQ(s.speed_bias[0], 0.0);
  EXPECT_EQ(s.odometry_noise_std[0], 0.0);
  EXPECT_EQ(s.load_change_count, 0);
  EXPECT_EQ(s.seed, 1u);
}

TEST(Plant, InitRejectsBadSettingsWithAMessage) {
  nasmc_plant_settings good;
  nasmc_plant_settings_default(&good);
  std::vector<nasmc_plant_settings> bad(5, good);
  bad[0].t0 = 0.0;
  bad[1].t0 = -0.1;
  bad[2].delay_steps = NASMC_PLANT_MAX_DELAY + 1;
  bad[3].delay_steps = -1;
  bad[4].max_speed[0] = 0.0;
  for (size_t i = 0; i < bad.size(); ++i) {
    nasmc_plant p;
    char msg[256] = {0};
    EXPECT_EQ(nasmc_plant_init(&p, &bad[i], msg, sizeof msg), -1) << i;
    EXPECT_GT(std::strlen(msg), 0u) << i;
  }
  nasmc_plant p;
  char msg[256] = {0};
  EXPECT_EQ(nasmc_plant_init(&p, &good, msg, sizeof msg), 0) << msg;
}

TEST(Plant, FollowsEquationsTwoAndOneWithoutDisturbance) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.initial_pose[0] = 0.5;
  s.initial_pose[1] = -0.25;
  s.initial_pose[2] = 0.3;
  s.max_accel[0] = s.max_accel[1] = 100.0;  // no rate clamp here
  nasmc_plant p = make_plant(s);
  const Eigen::VectorXd kappa = nasmc_ref::kappa_from_theta(to_vec(s.theta.theta, 6), kT0);
  Eigen::VectorXd point = nasmc_ref::base_to_point(to_vec(s.initial_pose, 3), kA);
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.point[i], point(i), kTight);
  for (int k = 0; k < 100; ++k) {
    const double cmd[2] = {0.4 + 0.2 * std::sin(0.1 * k), 0.8 * std::cos(0.07 * k)};
    nasmc_plant_step(&p, cmd);
    // (1) moves the point with the speeds of step k, then (2) updates them.
    point = nasmc_ref::kinematics_step(point, speed, kA, kT0, Eigen::VectorXd());
    speed = nasmc_ref::dynamics_step(kappa, speed, to_vec(cmd, 2), Eigen::VectorXd());
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(p.point[i], point(i), 1e-10) << k;
    for (int i = 0; i < 2; ++i) ASSERT_NEAR(p.speed[i], speed(i), 1e-10) << k;
    EXPECT_NEAR(nasmc_plant_time(&p), (k + 1) * kT0, 1e-9);
    nasmc_odometry odom;
    nasmc_plant_measure(&p, &odom);
    const Eigen::VectorXd base = nasmc_ref::point_to_base(point, kA);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(odom.pose[i], base(i), 1e-10);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(odom.speed[i], speed(i), 1e-10);
  }
}

// A sample longer than twice the robot's time constant: one explicit step
// of (2) would flip the sign of w and grow it (1 - 0.2 * 0.9866 / 0.0975 =
// -1.02 for a Pioneer 2 without computer, theta2 x0.71). In steps of 0.1 s
// the speed decays to the command without changing sign, as the robot's
// lag does, and the sample is two of the one-step model at T0 / 2.
TEST(Plant, LongSampleTimesIntegrateInSubsteps) {
  EXPECT_EQ(1, nasmc_plant_substeps(0.05));
  EXPECT_EQ(1, nasmc_plant_substeps(0.1));
  EXPECT_EQ(2, nasmc_plant_substeps(0.2));
  EXPECT_EQ(3, nasmc_plant_substeps(0.25));
  EXPECT_EQ(NASMC_PLANT_MAX_SUBSTEPS, nasmc_plant_substeps(1e6));
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITHOUT_COMPUTER);
  s.theta.theta[1] *= 0.71;
  s.t0 = 0.2;
  s.max_accel[0] = s.max_accel[1] = 100.0;
  ASSERT_LT(1.0 - s.t0 * s.theta.theta[5] / s.theta.theta[1], -1.0);
  nasmc_plant p = make_plant(s);
  EXPECT_EQ(2, p.substeps);
  p.speed[1] = 1.0;
  const Eigen::VectorXd kappa = nasmc_ref::kappa_from_theta(to_vec(s.theta.theta, 6), 0.1);
  Eigen::VectorXd speed(2);
  speed << 0.0, 1.0;
  double previous = p.speed[1];
  for (int k = 0; k < 750; ++k) {
    const double cmd[2] = {0.0, 0.0};
    nasmc_plant_step(&p, cmd);
    for (int j = 0; j < 2; ++j)
      speed = nasmc_ref::dynamics_step(kappa, speed, to_vec(cmd, 2), Eigen::VectorXd());
    ASSERT_NEAR(p.speed[1], speed(1), 1e-12) << k;
    ASSERT_GE(p.speed[1], 0.0) << k;
    ASSERT_LE(p.speed[1], previous) << k;
    previous = p.speed[1];
  }
  EXPECT_LT(previous, 1e-6);
}

TEST(Plant, PoseFromNewSpeedMovesWithTheSpeedOfTheSameSample) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.initial_pose[2] = 0.3;
  s.max_accel[0] = s.max_accel[1] = 100.0;
  s.pose_from_new_speed = 1;
  nasmc_plant p = make_plant(s);
  const Eigen::VectorXd kappa = nasmc_ref::kappa_from_theta(to_vec(s.theta.theta, 6), kT0);
  Eigen::VectorXd point = nasmc_ref::base_to_point(to_vec(s.initial_pose, 3), kA);
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(2);
  for (int k = 0; k < 50; ++k) {
    const double cmd[2] = {0.3 + 0.1 * std::sin(0.2 * k), 0.6 * std::cos(0.1 * k)};
    nasmc_plant_step(&p, cmd);
    // (2) first, then (1) with the new speeds: the odometry's pose and speed
    // describe the same sample.
    speed = nasmc_ref::dynamics_step(kappa, speed, to_vec(cmd, 2), Eigen::VectorXd());
    point = nasmc_ref::kinematics_step(point, speed, kA, kT0, Eigen::VectorXd());
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(p.point[i], point(i), 1e-10) << k;
    for (int i = 0; i < 2; ++i) ASSERT_NEAR(p.speed[i], speed(i), 1e-10) << k;
  }
  // The paper's order from the same start: after one step from rest the
  // point has not moved yet; with the new speed it has.
  s.pose_from_new_speed = 0;
  nasmc_plant paper = make_plant(s);
  s.pose_from_new_speed = 1;
  nasmc_plant now = make_plant(s);
  const double go[2] = {0.3, 0.0};
  nasmc_plant_step(&paper, go);
  nasmc_plant_step(&now, go);
  const Eigen::VectorXd start = nasmc_ref::base_to_point(to_vec(s.initial_pose, 3), kA);
  EXPECT_NEAR(paper.point[0], start(0), 1e-12);
  EXPECT_GT(std::hypot(now.point[0] - start(0), now.point[1] - start(1)), 1e-3);
}

TEST(Plant, CommandIsDelayedByDelaySteps) {
  constexpr int kDelay = 3;
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.delay_steps = kDelay;
  s.max_accel[0] = s.max_accel[1] = 100.0;
  nasmc_plant p = make_plant(s);
  for (int k = 0; k < 10; ++k) {
    const double cmd[2] = {0.01 * (k + 1), -0.02 * (k + 1)};
    nasmc_plant_step(&p, cmd);
    // Command k leaves the queue at call k + kDelay.
    const int sent = k - kDelay;
    const double want0 = sent >= 0 ? 0.01 * (sent + 1) : 0.0;
    const double want1 = sent >= 0 ? -0.02 * (sent + 1) : 0.0;
    EXPECT_NEAR(p.applied[0], want0, kTight) << k;
    EXPECT_NEAR(p.applied[1], want1, kTight) << k;
  }
}

TEST(Plant, FirmwareClampsSpeedAndRate) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  const double step0 = s.max_accel[0] * kT0, step1 = s.max_accel[1] * kT0;
  nasmc_plant p = make_plant(s);
  const double cmd[2] = {10.0, -10.0};
  for (int k = 0; k < 40; ++k) {
    nasmc_plant_step(&p, cmd);
    EXPECT_NEAR(p.applied[0], std::min((k + 1) * step0, s.max_speed[0]), 1e-12) << k;
    EXPECT_NEAR(p.applied[1], std::max(-(k + 1) * step1, -s.max_speed[1]), 1e-12) << k;
  }
  // Back down: the rate limit applies on the way down too.
  const double stop[2] = {0.0, 0.0};
  nasmc_plant_step(&p, stop);
  EXPECT_NEAR(p.applied[0], s.max_speed[0] - step0, 1e-12);
  EXPECT_NEAR(p.applied[1], -s.max_speed[1] + step1, 1e-12);
}

TEST(Plant, LoadChangeScalesBaseThetaFromItsTime) {
  constexpr double kChange1 = 1.05, kChange2 = 2.05;  // [s], between samples
  const double scale1[6] = {1.5, 1.2, 1.0, 1.0, 1.0, 1.1};
  const double scale2[6] = {0.8, 1.0, 1.0, 0.9, 1.0, 1.0};
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.max_accel[0] = s.max_accel[1] = 100.0;
  s.load_change_count = 2;
  s.load_changes[0].time = kChange1;
  s.load_changes[1].time = kChange2;
  for (int i = 0; i < 6; ++i) {
    s.load_changes[0].theta_scale[i] = scale1[i];
    s.load_changes[1].theta_scale[i] = scale2[i];
  }
  nasmc_plant p = make_plant(s);
  Eigen::VectorXd base = to_vec(s.theta.theta, 6), th1 = base, th2 = base;
  for (int i = 0; i < 6; ++i) {
    th1(i) *= scale1[i];
    th2(i) *= scale2[i];  // from the base theta, not from th1
  }
  const Eigen::VectorXd k0 = nasmc_ref::kappa_from_theta(base, kT0);
  const Eigen::VectorXd k1 = nasmc_ref::kappa_from_theta(th1, kT0);
  const Eigen::VectorXd k2 = nasmc_ref::kappa_from_theta(th2, kT0);
  const double cmd[2] = {0.3, 0.6};
  for (int k = 0; k < 30; ++k) {
    const double t_start = k * kT0;
    const Eigen::VectorXd speed = to_vec(p.speed, 2);
    nasmc_plant_step(&p, cmd);
    const Eigen::VectorXd got = to_vec(p.speed, 2);
    const Eigen::VectorXd none;
    // A step wholly before a change time uses the older theta, one that
    // starts after it the newer. (The step across the time is left open.)
    if (t_start + kT0 < kChange1 - 1e-9) {
      EXPECT_LT((got - nasmc_ref::dynamics_step(k0, speed, to_vec(cmd, 2), none)).norm(), 1e-12)
          << k;
    } else if (t_start > kChange1 && t_start + kT0 < kChange2 - 1e-9) {
      EXPECT_LT((got - nasmc_ref::dynamics_step(k1, speed, to_vec(cmd, 2), none)).norm(), 1e-12)
          << k;
    } else if (t_start > kChange2) {
      EXPECT_LT((got - nasmc_ref::dynamics_step(k2, speed, to_vec(cmd, 2), none)).norm(), 1e-12)
          << k;
    }
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p.theta_now.theta[i], th2(i), kTight);
}

nasmc_plant_settings noisy_settings(uint64_t seed) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.slip_std = 0.002;
  s.speed_noise_std[0] = 0.01;
  s.speed_noise_std[1] = 0.02;
  s.speed_bias[0] = 0.005;
  s.odometry_noise_std[0] = 0.003;
  s.odometry_noise_std[1] = 0.003;
  s.odometry_noise_std[2] = 0.01;
  s.seed = seed;
  return s;
}

std::vector<double> noisy_run(uint64_t seed) {
  nasmc_plant p = make_plant(noisy_settings(seed));
  std::vector<double> trace;
  for (int k = 0; k < 200; ++k) {
    const double cmd[2] = {0.3, 0.2};
    nasmc_plant_step(&p, cmd);
    nasmc_odometry o;
    nasmc_plant_measure(&p, &o);
    trace.insert(trace.end(), {o.pose[0], o.pose[1], o.pose[2], o.speed[0], o.speed[1]});
  }
  return trace;
}

TEST(Plant, SameSeedSameRunOtherSeedOtherRun) {
  const std::vector<double> a = noisy_run(7), b = noisy_run(7), c = noisy_run(8);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  double diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff += std::fabs(a[i] - c[i]);
  EXPECT_GT(diff, 1e-3);
}

TEST(Plant, OdometryNoiseHasTheRequestedSpread) {
  // odometry_noise_std = [position (x and y) m, heading rad, speeds].
  constexpr double kPos = 0.01, kHeading = 0.05, kSpeed = 0.02;
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.odometry_noise_std[0] = kPos;
  s.odometry_noise_std[1] = kHeading;
  s.odometry_noise_std[2] = kSpeed;
  nasmc_plant p = make_plant(s);
  const Eigen::VectorXd base = nasmc_ref::point_to_base(to_vec(p.point, 3), kA);
  const double want[5] = {kPos, kPos, kHeading, kSpeed, kSpeed};
  constexpr int kN = 20000;
  double sum[5] = {0, 0, 0, 0, 0}, sq[5] = {0, 0, 0, 0, 0};
  for (int n = 0; n < kN; ++n) {
    nasmc_odometry o;
    nasmc_plant_measure(&p, &o);
    const double d[5] = {o.pose[0] - base(0), o.pose[1] - base(1), o.pose[2] - base(2),
                         o.speed[0] - p.speed[0], o.speed[1] - p.speed[1]};
    for (int i = 0; i < 5; ++i) {
      sum[i] += d[i];
      sq[i] += d[i] * d[i];
    }
  }
  for (int i = 0; i < 5; ++i) {
    const double mean = sum[i] / kN;
    const double sd = std::sqrt(sq[i] / kN - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4 * want[i] / std::sqrt(kN)) << i;
    EXPECT_NEAR(sd, want[i], 0.05 * want[i]) << i;
  }
}

TEST(Plant, SpeedBiasAddsToEquationTwo) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.speed_bias[0] = 0.01;
  s.speed_bias[1] = -0.03;
  s.max_accel[0] = s.max_accel[1] = 100.0;
  nasmc_plant p = make_plant(s);
  const Eigen::VectorXd kappa = nasmc_ref::kappa_from_theta(to_vec(s.theta.theta, 6), kT0);
  for (int k = 0; k < 20; ++k) {
    const double cmd[2] = {0.2, 0.1};
    const Eigen::VectorXd speed = to_vec(p.speed, 2);
    nasmc_plant_step(&p, cmd);
    const Eigen::VectorXd want =
        nasmc_ref::dynamics_step(kappa, speed, to_vec(cmd, 2), to_vec(s.speed_bias, 2));
    EXPECT_NEAR(p.speed[0], want(0), kTight);
    EXPECT_NEAR(p.speed[1], want(1), kTight);
  }
}

// ------------------------------------------------------------------ rng

TEST(Rng, NextIsSplitmix64) {
  // Published splitmix64 outputs for state 0.
  uint64_t st = 0;
  EXPECT_EQ(nasmc_rng_next(&st), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(nasmc_rng_next(&st), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(nasmc_rng_next(&st), 0x06C45D188009454Full);
  uint64_t a = 123456789, b = 123456789;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(nasmc_rng_next(&a), nasmc_ref::splitmix64_next(&b));
  }
}

TEST(Rng, UniformAndNormalHaveTheirMoments) {
  uint64_t st = 42;
  constexpr int kN = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = nasmc_rng_uniform(&st);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double n = nasmc_rng_normal(&st);
    ASSERT_TRUE(std::isfinite(n));
    sn += n;
    sn2 += n * n;
  }
  EXPECT_NEAR(su / kN, 0.5, 0.005);
  EXPECT_NEAR(su2 / kN - 0.25, 1.0 / 12.0, 0.005);
  EXPECT_NEAR(sn / kN, 0.0, 0.01);
  EXPECT_NEAR(sn2 / kN, 1.0, 0.02);
}

// ----------------------------------------------------------- trajectory

nasmc_trajectory polygon(nasmc_trajectory_type type) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = type;
  t.size = 2.0;
  t.speed = 0.2;
  t.start[0] = t.start[1] = 0.0;
  t.heading = 0.0;
  return t;
}

TEST(Trajectory, DefaultIsTheTwoMetrePentagonFromOrigin) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  EXPECT_EQ(t.type, NASMC_TRAJ_PENTAGON);
  EXPECT_DOUBLE_EQ(t.size, 2.0);
  EXPECT_DOUBLE_EQ(t.speed, 0.2);
  EXPECT_DOUBLE_EQ(t.start[0], 0.0);
  EXPECT_DOUBLE_EQ(t.start[1], 0.0);
  char msg[128];
  EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), 0) << msg;
}

TEST(Trajectory, PentagonVisitsItsVerticesWithLeftTurnsOf72Degrees) {
  constexpr double kSide = 2.0, kSpeed = 0.2, kSideTime = kSide / kSpeed;
  const nasmc_trajectory t = polygon(NASMC_TRAJ_PENTAGON);
  double vx = 0, vy = 0;
  for (int j = 0; j <= 7; ++j) {
    double p[2];
    nasmc_trajectory_eval(&t, j * kSideTime, p);
    EXPECT_NEAR(p[0], vx, 1e-9) << "vertex " << j;
    EXPECT_NEAR(p[1], vy, 1e-9) << "vertex " << j;
    // Side j runs along 72 j degrees; the vertex after it is 2 m away.
    const double h = nasmc_trajectory_heading(&t, (j + 0.5) * kSideTime);
    EXPECT_NEAR(wrap(h - j * kDeg72), 0.0, 1e-9) << "side " << j;
    vx += kSide * std::cos(j * kDeg72);
    vy += kSide * std::sin(j * kDeg72);
  }
  // The fifth vertex is the start again (closed polygon).
  double p[2];
  nasmc_trajectory_eval(&t, 5 * kSideTime, p);
  EXPECT_NEAR(p[0], 0.0, 1e-9);
  EXPECT_NEAR(p[1], 0.0, 1e-9);
}

TEST(Trajectory, PolygonsRunAtConstantSpeedAlongTheirSides) {
  constexpr double kDt = 0.1;
  for (nasmc_trajectory_type type : {NASMC_TRAJ_PENTAGON, NASMC_TRAJ_SQUARE}) {
    const nasmc_trajectory t = polygon(type);
    for (int k = 0; k < 1200; ++k) {
      const double t0 = k * kDt + 0.013;
      const double side0 = std::floor(t0 / 10.0), side1 = std::floor((t0 + kDt) / 10.0);
      if (side0 != side1) continue;  // across a corner
      double a[2], b[2];
      nasmc_trajectory_eval(&t, t0, a);
      nasmc_trajectory_eval(&t, t0 + kDt, b);
      EXPECT_NEAR(std::hypot(b[0] - a[0], b[1] - a[1]) / kDt, 0.2, 1e-9) << k;
    }
  }
}

TEST(Trajectory, SquareTurns90Degrees) {
  const nasmc_trajectory t = polygon(NASMC_TRAJ_SQUARE);
  const double want[5][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}};
  for (int j = 0; j < 5; ++j) {
    double p[2];
    nasmc_trajectory_eval(&t, j * 10.0, p);
    EXPECT_NEAR(p[0], want[j][0], 1e-9) << j;
    EXPECT_NEAR(p[1], want[j][1], 1e-9) << j;
  }
}

TEST(Trajectory, CircleKeepsItsRadiusAndTurnsCounterClockwise) {
  constexpr double kRadius = 1.5, kSpeed = 0.3;
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_CIRCLE;
  t.radius = kRadius;
  t.speed = kSpeed;
  t.center[0] = 1.0;
  t.center[1] = 2.0;
  char msg[128];
  ASSERT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), 0) << msg;
  double p[2];
  nasmc_trajectory_eval(&t, 0.0, p);
  EXPECT_NEAR(p[0], 1.0, 1e-9);  // centre - (0, R)
  EXPECT_NEAR(p[1], 2.0 - kRadius, 1e-9);
  EXPECT_NEAR(wrap(nasmc_trajectory_heading(&t, 0.0)), 0.0, 1e-9);
  // A quarter turn later it is at centre + (R, 0).
  const double quarter = 0.5 * kPi * kRadius / kSpeed;
  nasmc_trajectory_eval(&t, quarter, p);
  EXPECT_NEAR(p[0], 1.0 + kRadius, 1e-9);
  EXPECT_NEAR(p[1], 2.0, 1e-9);
  EXPECT_NEAR(wrap(nasmc_trajectory_heading(&t, quarter) - kPi / 2), 0.0, 1e-9);
  for (int k = 0; k < 500; ++k) {
    double a[2], b[2];
    nasmc_trajectory_eval(&t, 0.1 * k, a);
    nasmc_trajectory_eval(&t, 0.1 * k + 1e-4, b);
    EXPECT_NEAR(std::hypot(a[0] - 1.0, a[1] - 2.0), kRadius, 1e-9);
    EXPECT_NEAR(std::hypot(b[0] - a[0], b[1] - a[1]) / 1e-4, kSpeed, 1e-5);
  }
}

TEST(Trajectory, LemniscateOfGeronoFollowsItsFormula) {
  constexpr double kSize = 1.2, kPeriod = 60.0;
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_LEMNISCATE;
  t.size = kSize;
  t.period = kPeriod;
  t.center[0] = -0.5;
  t.center[1] = 0.25;
  const double w = 2 * kPi / kPeriod;
  for (int k = 0; k < 700; ++k) {
    const double time = 0.1 * k;
    double p[2];
    nasmc_trajectory_eval(&t, time, p);
    EXPECT_NEAR(p[0], -0.5 + kSize * std::sin(w * time), 1e-9);
    EXPECT_NEAR(p[1], 0.25 + 0.5 * kSize * std::sin(2 * w * time), 1e-9);
    const double dx = kSize * w * std::cos(w * time);
    const double dy = kSize * w * std::cos(2 * w * time);
    EXPECT_NEAR(wrap(nasmc_trajectory_heading(&t, time) - std::atan2(dy, dx)), 0.0, 1e-6);
  }
}

nasmc_trajectory identification_path() {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_IDENTIFICATION;
  t.size = 2.0;
  t.center[0] = 0.2;
  t.center[1] = -1.0;
  t.speed = 0.5;
  t.accel = 0.3;
  t.turn_rate = 1.745;
  t.turn_accel = 1.745;
  return t;
}

// Path speed, acceleration, heading rate and heading acceleration by
// central differences, at every 10 ms over `duration` from `from`.
struct PathPeaks {
  double speed = 0, accel = 0, turn = 0, turn_accel = 0, min_speed = 1e9;
  double max_abs_offset[2] = {0, 0};
};

PathPeaks path_peaks(const nasmc_trajectory& t, double from, double duration) {
  PathPeaks peaks;
  const double h = 1e-3;
  for (double time = from; time < from + duration; time += 0.01) {
    double p[5][2];
    for (int j = 0; j < 5; ++j) nasmc_trajectory_eval(&t, time + (j - 2) * h, p[j]);
    double v[3][2], a[2];
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i) v[j][i] = (p[j + 2][i] - p[j][i]) / (2 * h);
    for (int i = 0; i < 2; ++i) a[i] = (p[3][i] - 2 * p[2][i] + p[1][i]) / (h * h);
    const double speed = std::hypot(v[1][0], v[1][1]);
    double heading[3];
    for (int j = 0; j < 3; ++j) heading[j] = std::atan2(v[j][1], v[j][0]);
    const double turn = wrap(heading[2] - heading[0]) / (2 * h);
    const double turn_accel =
        (wrap(heading[2] - heading[1]) - wrap(heading[1] - heading[0])) / (h * h);
    peaks.speed = std::max(peaks.speed, speed);
    peaks.min_speed = std::min(peaks.min_speed, speed);
    peaks.accel = std::max(peaks.accel, std::hypot(a[0], a[1]));
    if (speed > 1e-3) {
      peaks.turn = std::max(peaks.turn, std::fabs(turn));
      peaks.turn_accel = std::max(peaks.turn_accel, std::fabs(turn_accel));
    }
    for (int i = 0; i < 2; ++i)
      peaks.max_abs_offset[i] = std::max(peaks.max_abs_offset[i], std::fabs(p[2][i] - t.center[i]));
  }
  return peaks;
}

// It stays inside the square and within every limit it is given, from
// rest at the centre through the start ramp and over two periods; the
// limit that binds is reached to within 5 % (the rate is the largest
// allowed, not just a safe one).
TEST(Trajectory, IdentificationStaysInItsSquareAndLimits) {
  nasmc_trajectory t = identification_path();
  char msg[128];
  ASSERT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), 0) << msg;
  double p[2];
  nasmc_trajectory_eval(&t, 0.0, p);
  EXPECT_NEAR(p[0], 0.2, kTight);
  EXPECT_NEAR(p[1], -1.0, kTight);
  const double w = nasmc_identification_phase_rate(&t);
  const double ramp = nasmc_identification_ramp_time(&t);
  ASSERT_GT(w, 0.0);
  ASSERT_GT(ramp, 0.0);
  const double period = 2 * kPi / w;
  struct Case {
    const char* what;
    double nasmc_trajectory::*field;
    double value;
  };
  for (const Case& c : {Case{"as given", &nasmc_trajectory::speed, 0.5},
                        Case{"slow", &nasmc_trajectory::speed, 0.1},
                        Case{"gentle turns", &nasmc_trajectory::turn_accel, 0.3},
                        Case{"low accel", &nasmc_trajectory::accel, 0.05},
                        Case{"slow turns", &nasmc_trajectory::turn_rate, 0.5}}) {
    nasmc_trajectory u = identification_path();
    u.*c.field = c.value;
    const double wu = nasmc_identification_phase_rate(&u);
    const double ramp_u = nasmc_identification_ramp_time(&u);
    const PathPeaks start = path_peaks(u, 0.0, ramp_u + 1.0);
    const PathPeaks steady = path_peaks(u, ramp_u, 2 * (2 * kPi / wu));
    for (const PathPeaks& k : {start, steady}) {
      EXPECT_LE(k.speed, u.speed * 1.001) << c.what;
      EXPECT_LE(k.accel, u.accel * 1.001) << c.what;
      EXPECT_LE(k.turn, u.turn_rate * 1.001) << c.what;
      EXPECT_LE(k.turn_accel, u.turn_accel * 1.001) << c.what;
      for (int i = 0; i < 2; ++i) EXPECT_LE(k.max_abs_offset[i], 0.4 * u.size + 1e-9) << c.what;
    }
    EXPECT_GT(steady.min_speed, 0.0) << c.what;
    // one limit binds: the rate is as high as the limits allow
    const double share =
        std::max({steady.speed / u.speed, steady.accel / (0.8 * u.accel), steady.turn / u.turn_rate,
                  steady.turn_accel / (0.8 * u.turn_accel)});
    EXPECT_GT(share, 0.95) << c.what;
    EXPECT_LE(share, 1.001) << c.what;
  }
  // the reference uses the square's 80 % in both axes
  const PathPeaks steady = path_peaks(t, ramp, period);
  EXPECT_GT(steady.max_abs_offset[0], 0.39 * t.size);
  EXPECT_GT(steady.max_abs_offset[1], 0.39 * t.size);
  // heading is the path's direction
  for (double time : {1.0, ramp + 3.0, ramp + 17.5}) {
    double a[2], b[2];
    nasmc_trajectory_eval(&t, time - 1e-5, a);
    nasmc_trajectory_eval(&t, time + 1e-5, b);
    EXPECT_NEAR(wrap(nasmc_trajectory_heading(&t, time) - std::atan2(b[1] - a[1], b[0] - a[0])),
                0.0, 1e-5);
  }
}

TEST(Trajectory, IdentificationRefusesEachBadLimitByName) {
  char msg[128];
  for (const char* key : {"size", "speed", "accel", "turn_rate", "turn_accel"}) {
    for (double bad : {0.0, -1.0, std::nan("")}) {
      nasmc_trajectory t = identification_path();
      const std::string k = key;
      if (k == "size") t.size = bad;
      if (k == "speed") t.speed = bad;
      if (k == "accel") t.accel = bad;
      if (k == "turn_rate") t.turn_rate = bad;
      if (k == "turn_accel") t.turn_accel = bad;
      EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), -1) << key;
      EXPECT_NE(std::string(msg).find(std::string("trajectory.") + key), std::string::npos) << msg;
    }
  }
}

TEST(Trajectory, WaypointsInterpolateLinearlyAndHoldTheLast) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_WAYPOINTS;
  t.waypoint_count = 3;
  const double times[3] = {0.0, 4.0, 10.0};
  const double pts[3][2] = {{0.0, 0.0}, {2.0, 1.0}, {2.0, -2.0}};
  for (int i = 0; i < 3; ++i) {
    t.waypoint_time[i] = times[i];
    t.waypoint[i][0] = pts[i][0];
    t.waypoint[i][1] = pts[i][1];
  }
  char msg[128];
  ASSERT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), 0) << msg;
  double p[2];
  nasmc_trajectory_eval(&t, 1.0, p);  // a quarter of the first leg
  EXPECT_NEAR(p[0], 0.5, 1e-12);
  EXPECT_NEAR(p[1], 0.25, 1e-12);
  nasmc_trajectory_eval(&t, 7.0, p);  // half of the second leg
  EXPECT_NEAR(p[0], 2.0, 1e-12);
  EXPECT_NEAR(p[1], -0.5, 1e-12);
  for (double time : {10.0, 11.0, 500.0}) {
    nasmc_trajectory_eval(&t, time, p);
    EXPECT_NEAR(p[0], 2.0, 1e-12) << time;
    EXPECT_NEAR(p[1], -2.0, 1e-12) << time;
  }
}

TEST(Trajectory, ValidateRejectsUnusableDefinitions) {
  char msg[128];
  nasmc_trajectory t = polygon(NASMC_TRAJ_PENTAGON);
  t.size = 0.0;
  EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), -1);
  t = polygon(NASMC_TRAJ_PENTAGON);
  t.speed = -0.1;
  EXPECT_EQ(nasmc_trajectory_validate(&t, msg, sizeof msg), -1);
  nasmc_trajectory w;
  nasmc_trajectory_default(&w);
  w.type = NASMC_TRAJ_WAYPOINTS;
  w.waypoint_count = 2;
  w.waypoint_time[0] = 1.0;
  w.waypoint_time[1] = 1.0;  // not strictly increasing
  w.waypoint[0][0] = w.waypoint[0][1] = w.waypoint[1][0] = w.waypoint[1][1] = 0;
  EXPECT_EQ(nasmc_trajectory_validate(&w, msg, sizeof msg), -1);
  EXPECT_GT(std::strlen(msg), 0u);
}

TEST(Trajectory, TypeNamesRoundTrip) {
  for (int i = 0; i < NASMC_TRAJ_TYPE_COUNT; ++i) {
    const auto type = static_cast<nasmc_trajectory_type>(i);
    const char* name = nasmc_trajectory_type_name(type);
    ASSERT_NE(name, nullptr);
    EXPECT_EQ(nasmc_trajectory_type_from_name(name), type) << name;
  }
  EXPECT_EQ(nasmc_trajectory_type_from_name("no_such_path"), NASMC_TRAJ_TYPE_COUNT);
}

}  // namespace
