// test_controller_stability.cpp - the guarantees of controller.h over long
// runs: commands within the speed and rate limits, weights in the
// projection set, S driven to zero with a falling Lyapunov function (31),
// and the sign law's quasi-sliding band.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "controller_test_support.hpp"

namespace {

using namespace nasmc_test;

TEST(ControllerStep, CommandsStayWithinSpeedAndRateLimitsForEveryType) {
  for (nasmc_controller_type type :
       {NASMC_NASMC, NASMC_SMC, NASMC_PID, NASMC_KINEMATIC, NASMC_ORACLE, NASMC_ADAPTIVE}) {
    nasmc_settings s = default_settings(type);
    s.eta[0] *= 20;  // an aggressive reaching law, to hit the limits
    s.eta[1] *= 20;
    nasmc_plant_settings ps = disturbed_plant();
    ps.speed_noise_std[0] = 0.05;
    ps.speed_noise_std[1] = 0.2;
    ps.odometry_noise_std[2] = 0.05;
    Loop loop(s, ps, pentagon());
    double prev[2] = {0.0, 0.0};
    unsigned seen = 0;
    loop.run(2000, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
      seen |= out.status;
      for (int i = 0; i < 2; ++i) {
        ASSERT_TRUE(std::isfinite(out.u[i])) << type << " " << k;
        ASSERT_LE(std::fabs(out.u[i]), s.max_speed[i] + kLimitTol) << type << " " << k;
        ASSERT_LE(std::fabs(out.u[i] - prev[i]), s.max_accel[i] * kT0 + kLimitTol)
            << nasmc_controller_type_name(type) << " step " << k << " channel " << i;
        ASSERT_LE(std::fabs(out.x_ref[i]), s.max_speed[i] + kLimitTol);
        prev[i] = out.u[i];
      }
    });
    EXPECT_TRUE(seen & (NASMC_STATUS_ACCEL_LIMITED | NASMC_STATUS_SPEED_LIMITED))
        << nasmc_controller_type_name(type) << ": the limits were never active";
  }
}

// ------------------------------------------------------------- projection

TEST(ControllerStep, WeightsStayInTheCompactSetUnderPersistentDisturbance) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.gamma_f *= 50;
  s.gamma_g *= 50;
  s.gamma_delta *= 50;
  s.bound_f = 0.05;
  s.bound_delta = 0.02;
  nasmc_plant_settings ps = disturbed_plant();
  ps.speed_bias[0] = 0.08;  // persistent, large
  ps.speed_bias[1] = -0.2;
  Loop loop(s, ps, pentagon());
  unsigned seen = 0;
  loop.run(3000, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    seen |= out.status;
    const nasmc_state& st = loop.ctl.state;
    for (int i = 0; i < 2; ++i) {
      double nf = 0, nd = 0;
      for (int j = 0; j < NASMC_NEURONS; ++j) {
        nf += st.w_f[i][j] * st.w_f[i][j];
        nd += st.w_delta[i][j] * st.w_delta[i][j];
      }
      ASSERT_LE(std::sqrt(nf), s.bound_f * (1 + 1e-12)) << k;
      ASSERT_LE(std::sqrt(nd), s.bound_delta * (1 + 1e-12)) << k;
      ASSERT_GE(st.w_g[i], s.g_min) << k;
      ASSERT_LE(st.w_g[i], s.g_max) << k;
      ASSERT_TRUE(std::isfinite(out.u[i])) << k;
    }
  });
  EXPECT_TRUE(seen & NASMC_STATUS_WEIGHTS_PROJECTED) << "projection never acted";
  EXPECT_TRUE(seen & NASMC_STATUS_G_CLAMPED) << "g_hat never reached its bounds";
}

// --------------------------------------------------- convergence, eq. (31)

TEST(ControllerStep, NominalModelDrivesSToZeroAndLyapunovDecreases) {
  constexpr int kSteps = 3000;
  nasmc_settings s = default_settings(NASMC_NASMC);
  // The Lyapunov argument (31)-(48) is the gradient law's, with the
  // printed reaching law, g_hat multiplying u as in (18), and no leakage.
  s.adaptation_law = NASMC_LAW_GRADIENT;
  s.f_structure = NASMC_F_INCREMENT;
  s.leakage = 0.0;
  s.gamma_delta = 0.1;
  s.g_init[0] = s.g_init[1] = 1.0;
  s.alpha[0] = s.alpha[1] = 2.0;
  s.lambda[0] = s.lambda[1] = 1.0;
  // A continuous switching term: with sign(S) a discrete-time law can only
  // hold S in a band of width ~eta T0 (see the next test), not at zero.
  s.boundary_layer[0] = s.boundary_layer[1] = 0.05;
  s.robust_enabled = 0;
  nasmc_plant_settings ps = nominal_plant();
  // Start on the circle's first point, heading along it (base behind r).
  ps.initial_pose[0] = -kA;
  ps.initial_pose[1] = 0.0;
  ps.initial_pose[2] = 0.0;
  Loop loop(s, ps, circle());
  std::vector<Eigen::VectorXd> s_hist, g_hist;
  std::vector<Eigen::MatrixXd> wf_hist, wd_hist;
  loop.run(kSteps, nullptr, [&](long, const nasmc_input&, const nasmc_output& out) {
    const nasmc_state& st = loop.ctl.state;
    Eigen::VectorXd sv(2), g(2);
    sv << out.s[0], out.s[1];
    g << st.w_g[0], st.w_g[1];
    Eigen::MatrixXd wf(2, NASMC_NEURONS), wd(2, NASMC_NEURONS);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < NASMC_NEURONS; ++j) {
        wf(i, j) = st.w_f[i][j];
        wd(i, j) = st.w_delta[i][j];
      }
    }
    s_hist.push_back(sv);
    g_hist.push_back(g);
    wf_hist.push_back(wf);
    wd_hist.push_back(wd);
  });
  auto mean_abs_s = [&](int from, int to) {
    double m = 0;
    for (int k = from; k < to; ++k) m += s_hist[k].cwiseAbs().sum();
    return m / (to - from);
  };
  const double early = mean_abs_s(0, 100), late = mean_abs_s(kSteps - 100, kSteps);
  EXPECT_LT(late, 1e-3) << "S does not settle to zero";
  EXPECT_LT(late, 0.05 * early);

  // L(k) of (31) with W* = the final weights.
  const Eigen::MatrixXd& wf_star = wf_hist.back();
  const Eigen::MatrixXd& wd_star = wd_hist.back();
  const Eigen::VectorXd& g_star = g_hist.back();
  std::vector<double> lyap(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    double l = s_hist[k].squaredNorm();
    if (s.gamma_f > 0) l += (wf_star - wf_hist[k]).squaredNorm() / s.gamma_f;
    if (s.gamma_g > 0) l += (g_star - g_hist[k]).squaredNorm() / s.gamma_g;
    if (s.gamma_delta > 0) l += (wd_star - wd_hist[k]).squaredNorm() / s.gamma_delta;
    lyap[k] = 0.5 * l;
  }
  // L falls window by window (after the first, where the weights move),
  // down to the rounding floor of S ~ 1e-10.
  constexpr double kFloor = 1e-20;
  constexpr int kWindow = 100;
  double prev_max = std::numeric_limits<double>::infinity();
  for (int from = 0; from + kWindow <= kSteps; from += kWindow) {
    const double m = *std::max_element(lyap.begin() + from, lyap.begin() + from + kWindow);
    if (prev_max > kFloor) {
      EXPECT_LE(m, prev_max) << "L rises in the window from step " << from;
    }
    prev_max = m;
  }
  EXPECT_LT(lyap[kSteps - 1], 1e-12 * lyap[0]);
}

TEST(ControllerStep, PaperSignLawHoldsSInAQuasiSlidingBand) {
  // boundary_layer = 0: the reaching law (11) with sign(S) moves S by
  // about eta T0 per sample near S = 0, so S stays in a band of a few
  // eta T0 (plus the robust term's share) instead of reaching zero.
  constexpr int kSteps = 3000;
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.boundary_layer[0] = s.boundary_layer[1] = 0.0;
  s.robust_enabled = 0;
  nasmc_plant_settings ps = nominal_plant();
  ps.initial_pose[0] = -kA;
  Loop loop(s, ps, circle());
  double early = 0, late = 0;
  loop.run(kSteps, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    for (int i = 0; i < 2; ++i) {
      if (k < 100) early = std::max(early, std::fabs(out.s[i]));
      if (k >= kSteps - 500) late = std::max(late, std::fabs(out.s[i] / (s.eta[i] * kT0)));
    }
  });
  EXPECT_LT(late, 3.0) << "max |S_i| / (eta_i T0) in the last 50 s";
  EXPECT_GT(early, 10 * std::max(s.eta[0], s.eta[1]) * kT0);
}

}  // namespace
