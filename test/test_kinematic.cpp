// test_kinematic.cpp - the kinematic controller, eq. (3) in the corrected
// form of kinematic.h.
#include <cmath>

#include <gtest/gtest.h>

#include "nasmc/kinematic.h"
#include "nasmc/model.h"
#include "reference_eigen.hpp"

namespace {

constexpr double kT0 = 0.1;    // [s]
constexpr double kA = 0.2;     // [m]
constexpr double kGain = 0.3;  // k_x = k_y [-]
constexpr double kSat = 0.2;   // b_x = b_y [m]
constexpr double kTight = 1e-12;
constexpr double kPi = 3.14159265358979323846;

nasmc_kinematic_params params(double gain = kGain, double sat = kSat) {
  nasmc_kinematic_params p;
  p.gain[0] = p.gain[1] = gain;
  p.saturation[0] = p.saturation[1] = sat;
  p.a = kA;
  p.t0 = kT0;
  return p;
}

// A circle of 1 m at 0.2 m/s, centre (0, 1).
void circle_ref(double t, double r[2]) {
  const double w = 0.2;
  r[0] = std::sin(w * t);
  r[1] = 1.0 - std::cos(w * t);
}

TEST(Kinematic, PerfectSpeedTrackingGivesTheTanhErrorMap) {
  // With x = x_ref(k) fed to eq. (1), each axis obeys
  // r~(k+1) = r~(k) - b tanh(k r~(k)/b).
  const nasmc_kinematic_params p = params();
  double point[3] = {-0.4, 0.5, 0.3};
  for (int k = 0; k < 300; ++k) {
    double ref_now[2], ref_next[2], ref_after[2];
    circle_ref(k * kT0, ref_now);
    circle_ref((k + 1) * kT0, ref_next);
    circle_ref((k + 2) * kT0, ref_after);
    double x_ref[2], err[2];
    nasmc_kinematic_control(&p, point, ref_now, ref_next, x_ref, err);
    EXPECT_NEAR(err[0], ref_now[0] - point[0], kTight);
    EXPECT_NEAR(err[1], ref_now[1] - point[1], kTight);
    double next[3];
    nasmc_kinematics_step(point, x_ref, kA, kT0, nullptr, next);
    for (int i = 0; i < 2; ++i) {
      const double expected = err[i] - kSat * std::tanh(kGain * err[i] / kSat);
      EXPECT_NEAR(ref_next[i] - next[i], expected, 1e-11) << "k=" << k;
    }
    for (int i = 0; i < 3; ++i) point[i] = next[i];
  }
  // After 300 samples the error has contracted to nothing.
  double ref_now[2];
  circle_ref(300 * kT0, ref_now);
  EXPECT_LT(std::hypot(ref_now[0] - point[0], ref_now[1] - point[1]), 1e-9);
}

TEST(Kinematic, CommandInvertsTheJacobian) {
  // T0 J(psi) x_ref = r_ref(k+1) - r_ref(k) + b tanh(k r~/b) for any psi.
  const nasmc_kinematic_params p = params();
  const double ref_now[2] = {0.3, -0.1}, ref_next[2] = {0.32, -0.09};
  for (double psi = -3.0; psi <= 3.0; psi += 0.25) {
    const double point[3] = {0.1, 0.05, psi};
    double x_ref[2];
    nasmc_kinematic_control(&p, point, ref_now, ref_next, x_ref, nullptr);
    const double c = std::cos(psi), s = std::sin(psi);
    const double move[2] = {kT0 * (c * x_ref[0] - kA * s * x_ref[1]),
                            kT0 * (s * x_ref[0] + kA * c * x_ref[1])};
    for (int i = 0; i < 2; ++i) {
      const double err = ref_now[i] - point[i];
      const double want = ref_next[i] - ref_now[i] + kSat * std::tanh(kGain * err / kSat);
      EXPECT_NEAR(move[i], want, kTight) << "psi=" << psi;
    }
  }
}

TEST(Kinematic, HandWorkedCommandAtHeadingZero) {
  // psi = 0: (T0 J)^-1 = [1/T0, 0; 0, 1/(a T0)].
  // r~ = (0.1, 0), still reference: move = (0.2 tanh(0.3*0.1/0.2), 0)
  //    = (0.2 tanh(0.15), 0) = (0.2 * 0.148885033, 0) = (0.0297770066, 0)
  // x_ref = (0.297770066 m/s, 0).
  // r~ = (0, 0.1): move = (0, 0.0297770066), x_ref = (0, 0.0297770066/0.02)
  //    = (0, 1.48885033 rad/s).
  const nasmc_kinematic_params p = params();
  const double point[3] = {0.0, 0.0, 0.0};
  const double ref_x[2] = {0.1, 0.0}, ref_y[2] = {0.0, 0.1};
  double x_ref[2];
  nasmc_kinematic_control(&p, point, ref_x, ref_x, x_ref, nullptr);
  EXPECT_NEAR(x_ref[0], 0.297770066, 1e-8);
  EXPECT_NEAR(x_ref[1], 0.0, kTight);
  nasmc_kinematic_control(&p, point, ref_y, ref_y, x_ref, nullptr);
  EXPECT_NEAR(x_ref[0], 0.0, kTight);
  EXPECT_NEAR(x_ref[1], 1.48885033, 1e-7);
}

TEST(Kinematic, LargeErrorClosesAtMostTheSaturationPerSample) {
  // A still reference 50 m away: each axis moves by b tanh(.) <= b, and by
  // nearly b when the error is large.
  const nasmc_kinematic_params p = params();
  const double ref[2] = {50.0, -30.0};
  const double point[3] = {0.0, 0.0, 1.1};
  double x_ref[2];
  nasmc_kinematic_control(&p, point, ref, ref, x_ref, nullptr);
  double next[3];
  nasmc_kinematics_step(point, x_ref, kA, kT0, nullptr, next);
  EXPECT_LE(std::fabs(next[0] - point[0]), kSat + kTight);
  EXPECT_LE(std::fabs(next[1] - point[1]), kSat + kTight);
  EXPECT_NEAR(next[0] - point[0], kSat, 1e-9);
  EXPECT_NEAR(next[1] - point[1], -kSat, 1e-9);
}

TEST(Kinematic, SmallErrorContractsByOneMinusGain) {
  // |r~| << b: r~(k+1) ~ (1 - k) r~(k).
  const nasmc_kinematic_params p = params();
  const double ref[2] = {1e-6, -2e-6};
  const double point[3] = {0.0, 0.0, 0.4};
  double x_ref[2], err[2], next[3];
  nasmc_kinematic_control(&p, point, ref, ref, x_ref, err);
  nasmc_kinematics_step(point, x_ref, kA, kT0, nullptr, next);
  EXPECT_NEAR((ref[0] - next[0]) / err[0], 1.0 - kGain, 1e-9);
  EXPECT_NEAR((ref[1] - next[1]) / err[1], 1.0 - kGain, 1e-9);
}

TEST(Kinematic, ErrorNeverChangesSignForUnitGain) {
  // 0 < k <= 1: b tanh(k s/b) <= k s <= s, so the error keeps its sign.
  const nasmc_kinematic_params p = params(1.0, 0.05);
  double point[3] = {0.0, 0.0, -0.6};
  const double ref[2] = {0.7, -0.4};
  for (int k = 0; k < 200; ++k) {
    double x_ref[2], err[2], next[3];
    nasmc_kinematic_control(&p, point, ref, ref, x_ref, err);
    nasmc_kinematics_step(point, x_ref, kA, kT0, nullptr, next);
    EXPECT_GE(ref[0] - next[0], -kTight);
    EXPECT_LE(ref[1] - next[1], kTight);
    for (int i = 0; i < 3; ++i) point[i] = next[i];
  }
}

TEST(Kinematic, CoreAgreesWithEigenReference) {
  const nasmc_kinematic_params p = params(0.45, 0.15);
  Eigen::VectorXd gain(2), sat(2);
  gain << 0.45, 0.45;
  sat << 0.15, 0.15;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.37 * k;
    const double point[3] = {std::cos(t), 0.5 * std::sin(2 * t), std::fmod(t, 2 * kPi) - kPi};
    const double ref_now[2] = {std::cos(t) + 0.3 * std::sin(5 * t), 0.1 * k};
    const double ref_next[2] = {ref_now[0] + 0.02, ref_now[1] - 0.01};
    double x_ref[2], err[2];
    nasmc_kinematic_control(&p, point, ref_now, ref_next, x_ref, err);
    Eigen::VectorXd pt(3), rn(2), rx(2);
    pt << point[0], point[1], point[2];
    rn << ref_now[0], ref_now[1];
    rx << ref_next[0], ref_next[1];
    const nasmc_ref::KinematicResult r =
        nasmc_ref::kinematic_control(gain, sat, kA, kT0, pt, rn, rx);
    EXPECT_NEAR(x_ref[0], r.x_ref(0), 1e-10);
    EXPECT_NEAR(x_ref[1], r.x_ref(1), 1e-10);
    EXPECT_NEAR(err[0], r.pose_error(0), kTight);
    EXPECT_NEAR(err[1], r.pose_error(1), kTight);
  }
}

}  // namespace
