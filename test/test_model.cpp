// test_model.cpp - eqs. (1), (2) and the theta -> kappa map (model.h)
// against numbers worked by hand and against the Eigen reference.
#include <cmath>

#include <gtest/gtest.h>

#include "nasmc/model.h"
#include "reference_eigen.hpp"

namespace {

constexpr double kT0 = 0.1;  // [s]
constexpr double kA = 0.2;   // [m]
constexpr double kTight = 1e-12;
constexpr double kHand = 1e-9;  // hand values carry ~12 digits
constexpr double kPi = 3.14159265358979323846;

// Pioneer 2 with on-board computer, as identified by the same group
// (De La Cruz and Carelli 2008; Martins et al. 2008).
const double kP2Theta[6] = {0.3037, 0.2768, -0.0004018, 0.9835, 0.003818, 1.0725};

nasmc_theta theta_of(const double th[6]) {
  nasmc_theta t;
  for (int i = 0; i < 6; ++i) t.theta[i] = th[i];
  return t;
}

Eigen::VectorXd to_vec(const double* v, int n) {
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) r(i) = v[i];
  return r;
}

TEST(Model, KappaFromThetaOfPioneer2WithComputerAtT0Tenth) {
  // kappa1 = 0.3037 / 0.1          = 3.037
  // kappa2 = 0.2768 / 0.1          = 2.768
  // kappa3 = th3                   = -0.0004018
  // kappa4 = 3.037 - 0.9835        = 2.0535
  // kappa5 = th5                   = 0.003818
  // kappa6 = 2.768 - 1.0725        = 1.6955
  const nasmc_theta th = theta_of(kP2Theta);
  const nasmc_kappa k = nasmc_kappa_from_theta(&th, kT0);
  EXPECT_NEAR(k.kappa[0], 3.037, kHand);
  EXPECT_NEAR(k.kappa[1], 2.768, kHand);
  EXPECT_NEAR(k.kappa[2], -0.0004018, kHand);
  EXPECT_NEAR(k.kappa[3], 2.0535, kHand);
  EXPECT_NEAR(k.kappa[4], 0.003818, kHand);
  EXPECT_NEAR(k.kappa[5], 1.6955, kHand);
}

TEST(Model, KappaScalesWithSampleTime) {
  // At T0 = 0.05: kappa1 = 0.3037/0.05 = 6.074, kappa4 = 6.074 - 0.9835 =
  // 5.0905; kappa3 and kappa5 do not depend on T0.
  const nasmc_theta th = theta_of(kP2Theta);
  const nasmc_kappa k = nasmc_kappa_from_theta(&th, 0.05);
  EXPECT_NEAR(k.kappa[0], 6.074, kHand);
  EXPECT_NEAR(k.kappa[3], 5.0905, kHand);
  EXPECT_NEAR(k.kappa[2], kP2Theta[2], kTight);
  EXPECT_NEAR(k.kappa[4], kP2Theta[4], kTight);
}

TEST(Model, FAndGOfPioneer2WithComputerMatchHandArithmetic) {
  // x = (0.5 m/s, 0.4 rad/s):
  // f1 = (k3 x2^2 + k4 x1)/k1 = (-0.0004018*0.16 + 2.0535*0.5)/3.037
  //    = (-0.000064288 + 1.02675)/3.037 = 1.026685712/3.037
  //    = 0.338059174185...
  // f2 = (-k5 x1 x2 + k6 x2)/k2 = (-0.003818*0.2 + 1.6955*0.4)/2.768
  //    = (-0.0007636 + 0.6782)/2.768 = 0.6774364/2.768 = 0.244738583815...
  // g1 = 1/3.037 = 0.329272308199..., g2 = 1/2.768 = 0.361271676301...
  const nasmc_theta th = theta_of(kP2Theta);
  const nasmc_kappa k = nasmc_kappa_from_theta(&th, kT0);
  const double x[2] = {0.5, 0.4};
  double f[2], g[2];
  nasmc_dynamics_f(&k, x, f);
  nasmc_dynamics_g(&k, g);
  EXPECT_NEAR(f[0], 0.338059174185, kHand);
  EXPECT_NEAR(f[1], 0.244738583815, kHand);
  EXPECT_NEAR(g[0], 0.329272308199, kHand);
  EXPECT_NEAR(g[1], 0.361271676301, kHand);
}

TEST(Model, DynamicsStepMatchesHandArithmetic) {
  // u = (0.6, 0.3): x1' = (1.026685712 + 0.6)/3.037 = 1.626685712/3.037
  //   = 0.535622559104...;  x2' = (0.6774364 + 0.3)/2.768 = 0.9774364/2.768
  //   = 0.353120086705...; a delta_x of (0.01, -0.02) adds as it is.
  const nasmc_theta th = theta_of(kP2Theta);
  const nasmc_kappa k = nasmc_kappa_from_theta(&th, kT0);
  const double x[2] = {0.5, 0.4}, u[2] = {0.6, 0.3};
  double next[2];
  nasmc_dynamics_step(&k, x, u, nullptr, next);
  EXPECT_NEAR(next[0], 0.535622559104, kHand);
  EXPECT_NEAR(next[1], 0.353120086705, kHand);
  const double delta[2] = {0.01, -0.02};
  nasmc_dynamics_step(&k, x, u, delta, next);
  EXPECT_NEAR(next[0], 0.545622559104, kHand);
  EXPECT_NEAR(next[1], 0.333120086705, kHand);
}

TEST(Model, DynamicsStepIsEulerOfTheContinuousModel) {
  // x(k+1) = x + T0 [(th3/th1) w^2 - (th4/th1) u + u_ref/th1,
  //                  -(th5/th2) u w - (th6/th2) w + w_ref/th2].
  for (int robot = 0; robot < NASMC_ROBOT_COUNT; ++robot) {
    const nasmc_theta* th = nasmc_robot_theta(static_cast<nasmc_robot_id>(robot));
    ASSERT_NE(th, nullptr);
    const double* t = th->theta;
    const nasmc_kappa k = nasmc_kappa_from_theta(th, kT0);
    const double x[2] = {0.31, -0.7}, u[2] = {0.25, 0.9};
    double next[2];
    nasmc_dynamics_step(&k, x, u, nullptr, next);
    const double e1 = x[0] + kT0 * (t[2] / t[0] * x[1] * x[1] - t[3] / t[0] * x[0] + u[0] / t[0]);
    const double e2 = x[1] + kT0 * (-t[4] / t[1] * x[0] * x[1] - t[5] / t[1] * x[1] + u[1] / t[1]);
    EXPECT_NEAR(next[0], e1, kTight) << nasmc_robot_name(static_cast<nasmc_robot_id>(robot));
    EXPECT_NEAR(next[1], e2, kTight) << nasmc_robot_name(static_cast<nasmc_robot_id>(robot));
  }
}

TEST(Model, RobotTableHoldsTheIdentifiedSets) {
  const nasmc_theta* p2 = nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  ASSERT_NE(p2, nullptr);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(p2->theta[i], kP2Theta[i]);
  const double p3_no_laser[6] = {0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590};
  const nasmc_theta* p3 = nasmc_robot_theta(NASMC_ROBOT_P3DX_WITHOUT_LASER);
  ASSERT_NE(p3, nullptr);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(p3->theta[i], p3_no_laser[i]);
  const double p2_no_pc[6] = {0.1992, 0.13736, 0.001954, 0.9907, 0.01554, 0.9866};
  const nasmc_theta* p2b = nasmc_robot_theta(NASMC_ROBOT_P2_WITHOUT_COMPUTER);
  ASSERT_NE(p2b, nullptr);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(p2b->theta[i], p2_no_pc[i]);
  EXPECT_EQ(nasmc_robot_theta(NASMC_ROBOT_COUNT), nullptr);
  EXPECT_EQ(nasmc_robot_name(NASMC_ROBOT_COUNT), nullptr);
  EXPECT_STREQ(nasmc_robot_name(NASMC_ROBOT_P2_WITH_COMPUTER), "p2_with_computer");
}

TEST(Model, KinematicsStepMatchesHandArithmetic) {
  // pose (1, 2, 30 deg), x = (0.5, 0.4), a = 0.2, T0 = 0.1:
  // rx' = 1 + 0.1 (0.5 cos30 - 0.2*0.4 sin30) = 1 + 0.1 (0.4330127019 - 0.04)
  //     = 1.03930127019
  // ry' = 2 + 0.1 (0.5 sin30 + 0.2*0.4 cos30) = 2 + 0.1 (0.25 + 0.0692820323)
  //     = 2.03192820323
  // psi' = 0.5235987756 + 0.1*0.4 = 0.5635987756
  const double pose[3] = {1.0, 2.0, kPi / 6.0}, x[2] = {0.5, 0.4};
  double next[3];
  nasmc_kinematics_step(pose, x, kA, kT0, nullptr, next);
  EXPECT_NEAR(next[0], 1.03930127019, kHand);
  EXPECT_NEAR(next[1], 2.03192820323, kHand);
  EXPECT_NEAR(next[2], 0.5635987756, kHand);
  const double slip[2] = {0.003, -0.004};
  nasmc_kinematics_step(pose, x, kA, kT0, slip, next);
  EXPECT_NEAR(next[0], 1.04230127019, kHand);
  EXPECT_NEAR(next[1], 2.02792820323, kHand);
  EXPECT_NEAR(next[2], 0.5635987756, kHand);  // slip leaves psi alone
}

TEST(Model, ControlPointAndBaseAreInverse) {
  // Base (1, 1, 90 deg), a = 0.2: control point (1, 1.2, 90 deg).
  const double base[3] = {1.0, 1.0, kPi / 2.0};
  double point[3], back[3];
  nasmc_base_to_control_point(base, kA, point);
  EXPECT_NEAR(point[0], 1.0, kTight);
  EXPECT_NEAR(point[1], 1.2, kTight);
  EXPECT_NEAR(point[2], kPi / 2.0, kTight);
  nasmc_control_point_to_base(point, kA, back);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], base[i], kTight);
}

TEST(Model, CoreAgreesWithEigenReferenceOverAGrid) {
  for (int robot = 0; robot < NASMC_ROBOT_COUNT; ++robot) {
    const nasmc_theta* th = nasmc_robot_theta(static_cast<nasmc_robot_id>(robot));
    ASSERT_NE(th, nullptr);
    const nasmc_kappa k = nasmc_kappa_from_theta(th, kT0);
    const Eigen::VectorXd kr = nasmc_ref::kappa_from_theta(to_vec(th->theta, 6), kT0);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(k.kappa[i], kr(i), kTight);
    for (double x1 = -0.8; x1 <= 0.8; x1 += 0.4) {
      for (double x2 = -1.6; x2 <= 1.6; x2 += 0.8) {
        const double x[2] = {x1, x2}, u[2] = {0.3 - x2, 0.2 + x1};
        const double d[2] = {0.01 * x1, -0.02 * x2};
        double next[2];
        nasmc_dynamics_step(&k, x, u, d, next);
        const Eigen::VectorXd nr =
            nasmc_ref::dynamics_step(kr, to_vec(x, 2), to_vec(u, 2), to_vec(d, 2));
        EXPECT_NEAR(next[0], nr(0), kTight);
        EXPECT_NEAR(next[1], nr(1), kTight);
        const double pose[3] = {x1, x2, 0.7 * x1 + x2};
        double pn[3];
        nasmc_kinematics_step(pose, x, kA, kT0, d, pn);
        const Eigen::VectorXd pr =
            nasmc_ref::kinematics_step(to_vec(pose, 3), to_vec(x, 2), kA, kT0, to_vec(d, 2));
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(pn[i], pr(i), kTight);
      }
    }
  }
}

}  // namespace
