// test_controller_laws.cpp - single steps checked by hand arithmetic and
// the exact properties of each law: the reference prediction, the adaptive
// compensation's contraction, the oracle's reaching law, least squares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "controller_test_support.hpp"

namespace {

using namespace nasmc_test;

TEST(ControllerStep, NasmcFirstStepMatchesHandArithmetic) {
  // Zero weights, increment form: f_hat = x, delta_hat = 0, g_hat = g_init.
  // Control point at the origin, heading 0, at rest; the reference moves
  // along x at 0.2 m/s: r_ref = (0, 0), (0.02, 0), (0.04, 0).
  //   x_ref(k)   = (T0 J)^-1 (0.02, 0) = (0.2, 0)            (r~ = 0)
  //   x_ref(k+1) = (0.02 + 0.2 tanh(0.3*0.02/0.2)) / 0.1
  //              = (0.02 + 0.2*0.0299910032) / 0.1 = 0.259982006 m/s
  //   e = S = (0 - 0.2, 0) = (-0.2, 0);   rho = 2*0.1 - 1 = -0.8
  //   u1 = (-0 + 0.259982006 - (-0.8)(-0.2) - 1*(-0.2)*0.1
  //         - 0.01*0.1*sign(-0.2)) / 0.33
  //      = (0.259982006 - 0.16 + 0.02 + 0.001) / 0.33 = 0.366612141 m/s
  //   u2 = 0 (S2 = 0, sign(0) = 0).
  // The NA-SMC's first step takes no update, so with zero weights it is
  // the sliding law on f_hat = x and g_hat = g_init.
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.f_structure = NASMC_F_INCREMENT;
  s.weight_init_std = 0.0;
  s.kinematic.gain[0] = s.kinematic.gain[1] = 0.3;
  s.kinematic.saturation[0] = s.kinematic.saturation[1] = 0.2;
  s.lambda[0] = s.lambda[1] = 2.0;
  s.alpha[0] = s.alpha[1] = 1.0;
  s.alpha_near_gain[0] = s.alpha_near_gain[1] = 1.0;  // alpha as printed, at every S
  s.eta[0] = s.eta[1] = 0.01;
  s.boundary_layer[0] = s.boundary_layer[1] = 0.0;
  s.robust_enabled = 0;
  s.g_min = 0.05;
  s.g_max = 1.0;
  s.g_init[0] = 0.33;
  s.g_init[1] = 0.36;
  s.max_accel[0] = s.max_accel[1] = 10.0;  // no rate clip in this step
  nasmc_controller c = make_controller(s);
  nasmc_input in;
  std::memset(&in, 0, sizeof in);
  in.pose[0] = -kA;  // base behind the control point
  in.ref[1][0] = 0.02;
  in.ref[2][0] = 0.04;
  nasmc_output out;
  nasmc_controller_step(&c, &in, &out);
  EXPECT_NEAR(out.x_ref[0], 0.2, 1e-12);
  EXPECT_NEAR(out.x_ref[1], 0.0, 1e-12);
  EXPECT_NEAR(out.x_ref_next[0], 0.259982006, 1e-9);
  EXPECT_NEAR(out.x_ref_next[1], 0.0, 1e-12);
  EXPECT_NEAR(out.s[0], -0.2, 1e-12);
  EXPECT_NEAR(out.u[0], 0.366612141, 1e-9);
  EXPECT_NEAR(out.u[1], 0.0, 1e-12);
  EXPECT_EQ(out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED), 0u);
  // Not clipped: e(0) T0 = -0.02 enters the integral of (6).
  EXPECT_NEAR(c.state.e_sum[0], -0.02, 1e-12);
}

TEST(ControllerStep, PredictedReferenceIsNextReferenceWithoutSlip) {
  // Step 2 predicts pose k+1 with (1) and the measured x(k); on a plant
  // without slip or noise that is the pose k+1, so x_ref_next(k) must be
  // the x_ref(k+1) the next step computes.
  nasmc_settings s = default_settings(NASMC_NASMC);
  nasmc_plant_settings ps = nominal_plant();
  ps.initial_pose[0] = -0.3;
  ps.initial_pose[1] = 0.2;
  ps.initial_pose[2] = -0.5;
  Loop loop(s, ps, pentagon());
  double prev_next[2] = {0, 0};
  loop.run(600, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    if (k > 0) {
      EXPECT_NEAR(out.x_ref[0], prev_next[0], 1e-9) << k;
      EXPECT_NEAR(out.x_ref[1], prev_next[1], 1e-9) << k;
    }
    prev_next[0] = out.x_ref_next[0];
    prev_next[1] = out.x_ref_next[1];
  });
}

TEST(ControllerStep, AdaptiveWithTrueThetaContractsSpeedErrorByOneMinusKT0) {
  // Adaptive compensation with the true theta and no adaptation is an
  // exact inverse of the Euler model: with sigma = dv_c/dt + K (v_c - v),
  // x(k+1) = x(k) + T0 sigma, so with dv_c/dt = (v_c(k+1) - v_c(k))/T0
  // the speed error obeys e(k+1) = (1 - K T0) e(k) while nothing clips.
  constexpr double kK = 3.0;
  nasmc_settings s = default_settings(NASMC_ADAPTIVE);
  s.adaptive_theta_init = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  for (double& g : s.adaptive_gamma) g = 0.0;
  s.adaptive_k[0] = s.adaptive_k[1] = kK;
  s.max_accel[0] = s.max_accel[1] = 100.0;
  s.max_speed[0] = s.max_speed[1] = 100.0;
  nasmc_plant_settings ps = nominal_plant();
  ps.max_accel[0] = ps.max_accel[1] = 100.0;
  ps.max_speed[0] = ps.max_speed[1] = 100.0;
  ps.initial_pose[0] = -kA;
  Loop loop(s, ps, circle());
  double prev_e[2] = {0, 0};
  int checked = 0;
  loop.run(300, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    ASSERT_EQ(out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED |
                            NASMC_STATUS_REF_LIMITED),
              0u)
        << k;
    if (k > 0) {
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(out.e[i], (1.0 - kK * kT0) * prev_e[i], 1e-9) << k << " " << i;
      }
      ++checked;
    }
    prev_e[0] = out.e[0];
    prev_e[1] = out.e[1];
  });
  EXPECT_EQ(checked, 299);
}

// alpha of (11) in effect: alpha (1 + (gain - 1) / (1 + (S/w)^2)).
double alpha_in_effect(const nasmc_settings& s, int i, double surface) {
  const double r = surface / s.alpha_near_width[i];
  return s.alpha[i] * (1.0 + (s.alpha_near_gain[i] - 1.0) / (1.0 + r * r));
}

TEST(ControllerStep, OracleFollowsTheReachingLawExactly) {
  // With the true f and g, no disturbance and nothing clipped, (13) makes
  // S(k+1) - S(k) = -alpha T0 S(k) - eta T0 sign(S(k)), eq. (11), with
  // the alpha in effect: larger near S = 0.
  nasmc_settings s = default_settings(NASMC_ORACLE);
  s.robust_enabled = 0;
  s.oracle_theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  s.max_accel[0] = s.max_accel[1] = 100.0;
  s.max_speed[0] = s.max_speed[1] = 100.0;
  nasmc_plant_settings ps = nominal_plant();
  ps.max_accel[0] = ps.max_accel[1] = 100.0;
  ps.max_speed[0] = ps.max_speed[1] = 100.0;
  ps.initial_pose[0] = -0.4;  // start off the path: S(0) far from zero
  ps.initial_pose[1] = 0.1;
  Loop loop(s, ps, circle());
  double prev_s[2] = {0, 0};
  int near = 0;
  loop.run(200, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    ASSERT_EQ(out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED |
                            NASMC_STATUS_REF_LIMITED),
              0u)
        << k;
    if (k > 0) {
      for (int i = 0; i < 2; ++i) {
        const double sg = (prev_s[i] > 0) - (prev_s[i] < 0);
        const double alpha = alpha_in_effect(s, i, prev_s[i]);
        near += alpha > 1.5 * s.alpha[i];
        const double want = prev_s[i] - alpha * kT0 * prev_s[i] - s.eta[i] * kT0 * sg;
        EXPECT_NEAR(out.s[i], want, 1e-9) << k << " " << i;
      }
    }
    prev_s[0] = out.s[0];
    prev_s[1] = out.s[1];
  });
  EXPECT_GT(near, 100);  // most samples near S = 0: the faster rate is tested
}

TEST(ControllerStep, TheFasterRateNearTheSurfaceActsAtEveryDelayWithinItsMargin) {
  // After 10 s, one more step from a copy of the controller with
  // alpha_near_gain 1: the commands differ by (alpha_eff - alpha) T0 S /
  // g_hat on the linear channel, alpha_eff = alpha (1 + (g - 1) /
  // (1 + (S/w)^2)) at most 0.5 * 2 sin(pi / (2 (2d + 1))) / T0 for the
  // delay d in effect (fixed here): 10/s at d = 0 (1/T0), 5/s at d = 1,
  // 2.2/s at d = 3, never below alpha.
  auto one_step_apart = [](int delay_steps, double* s_lin) {
    nasmc_settings s = default_settings(NASMC_ORACLE);
    s.robust_enabled = 0;  // Delta of (46) depends on alpha too
    s.delay_steps = delay_steps;
    s.alpha_near_gain[0] = 3.0;
    s.alpha_near_width[0] = 1.0;  // the whole loop inside the region
    nasmc_plant_settings ps = nominal_plant();
    ps.delay_steps = delay_steps;
    Loop loop(s, ps, circle());
    loop.run(100, nullptr, nullptr);
    nasmc_odometry o;
    nasmc_plant_measure(&loop.plant, &o);
    const nasmc_input in = make_input(o, loop.traj, 100);
    nasmc_controller faster = loop.ctl, plain = loop.ctl;
    plain.settings.alpha_near_gain[0] = 1.0;
    nasmc_output out_faster, out_plain;
    nasmc_controller_step(&faster, &in, &out_faster);
    nasmc_controller_step(&plain, &in, &out_plain);
    EXPECT_EQ(out_faster.s[0], out_plain.s[0]);
    *s_lin = out_plain.s[0];
    const double r = out_plain.s[0] / s.alpha_near_width[0];
    const double most = 0.5 * 2.0 * std::sin(M_PI / (2.0 * (2 * delay_steps + 1))) / kT0;
    const double near = s.alpha[0] * (1.0 + (3.0 - 1.0) / (1.0 + r * r));
    const double alpha = std::max(s.alpha[0], std::min({near, most, 1.0 / kT0}));
    const double want = -(alpha - s.alpha[0]) * kT0 * out_plain.s[0] / out_plain.g_hat[0];
    return std::make_pair(out_faster.u[0] - out_plain.u[0], want);
  };
  for (int delay : {0, 1, 3}) {
    double s_lin = 0.0;
    const auto d = one_step_apart(delay, &s_lin);
    ASSERT_GT(std::fabs(s_lin), 1e-4) << delay;
    EXPECT_NEAR(d.first, d.second, 1e-4 * std::fabs(d.second)) << delay;
    if (delay == 1) EXPECT_NE(d.first, 0.0);  // the faster rate acts through a delay
  }
}

TEST(ControllerStep, FarFromTheSurfaceASluggishRobotIsPushedAsIfFaster) {
  // The oracle on a robot twice as heavy as the P2 (g = T0/theta1 about
  // 0.16, below far_g_floor 0.3), one step from rest: with the floor off
  // the command is (16) as printed; with it, the speed change asked for
  // (u - x, x = 0 at rest) is divided by g_cmd = g + (0.3 - g) r^2 /
  // (1 + r^2), r = S / far_width, instead of g. A robot above the floor
  // gets (16) as printed either way. On the linear channel the floor waits
  // until the limit detector has put the limit in effect to the test
  // (limit_judged): until then (16) as printed. far_g_max_ratio caps the
  // floor at that many times g (0 here but where the test says).
  auto first_step = [](double theta1_scale, double floor, double ref_speed, bool judged = true,
                       bool detect = false, double ratio = 0.0) {
    nasmc_settings s = default_settings(NASMC_ORACLE);
    s.oracle_theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
    s.oracle_theta.theta[0] *= theta1_scale;
    s.far_g_floor[0] = floor;
    s.detect_limits = detect;
    s.far_g_max_ratio[0] = ratio;
    s.max_accel[0] = s.max_accel[1] = 100.0;  // nothing clipped
    s.max_speed[0] = s.max_speed[1] = 100.0;
    nasmc_controller c = make_controller(s);
    c.state.fw.limit_judged[0] = judged;
    nasmc_input in;
    std::memset(&in, 0, sizeof in);
    in.pose[0] = -kA;
    in.ref[1][0] = ref_speed * kT0;
    in.ref[2][0] = 2.0 * ref_speed * kT0;
    nasmc_output out;
    nasmc_controller_step(&c, &in, &out);
    EXPECT_EQ(out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED), 0u);
    return out;
  };
  const nasmc_settings s = default_settings(NASMC_ORACLE);
  const nasmc_output plain = first_step(2.0, 0.0, 0.3), floored = first_step(2.0, 0.3, 0.3);
  const double g = plain.g_hat[0];
  ASSERT_LT(g, 0.2);
  ASSERT_GT(std::fabs(plain.s[0]), s.far_width[0]);  // far: S about -0.3
  const double r = plain.s[0] / s.far_width[0];
  const double g_cmd = g + (0.3 - g) * r * r / (1.0 + r * r);
  EXPECT_NEAR(floored.u[0], plain.u[0] * g / g_cmd, 1e-12);
  EXPECT_LT(floored.u[0], 0.7 * plain.u[0]);
  // a robot faster than the floor (the P2 as it is, g about 0.33)
  EXPECT_EQ(first_step(1.0, 0.3, 0.3).u[0], first_step(1.0, 0.0, 0.3).u[0]);
  // near the surface the floor hardly acts: a 0.01 m/s reference
  const nasmc_output near_plain = first_step(2.0, 0.0, 0.01);
  const nasmc_output near_floored = first_step(2.0, 0.3, 0.01);
  EXPECT_NEAR(near_floored.u[0], near_plain.u[0], 0.02 * std::fabs(near_plain.u[0]));
  // a linear limit not yet put to the test: (16) as printed, unless the
  // detector is off (the configured limit is then the one in effect)
  EXPECT_EQ(first_step(2.0, 0.3, 0.3, false, true).u[0], first_step(2.0, 0.0, 0.3).u[0]);
  EXPECT_EQ(first_step(2.0, 0.3, 0.3, true, true).u[0], floored.u[0]);
  EXPECT_EQ(first_step(2.0, 0.3, 0.3, false, false).u[0], floored.u[0]);
  // the cap: at 1.5 g (0.24) below the floor, the floor in effect is 1.5 g
  const double g_capped = g + (1.5 * g - g) * r * r / (1.0 + r * r);
  EXPECT_NEAR(first_step(2.0, 0.3, 0.3, true, false, 1.5).u[0], plain.u[0] * g / g_capped, 1e-12);
  EXPECT_EQ(first_step(2.0, 0.3, 0.3, true, false, 3.0).u[0], floored.u[0]);
}

// One least squares step by hand: P = p0 I, weights zero, so
//   K = p0 q / (mu + p0 |q|^2),  [W_fi, g_hat_i] = g_init e_6 + K r,
//   P' = (p0 I - p0^2 q q^T / (mu + p0 |q|^2)) / mu.
TEST(ControllerStep, LeastSquaresStepMatchesHandArithmetic) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = NASMC_LAW_RLS;
  s.weight_init_std = 0.0;
  s.gamma_delta = 0.0;
  s.rls_forgetting = 0.9;
  s.rls_initial_covariance = 2.0;
  s.rls_max_trace = 1e6;
  s.g_max = 2.0;  // room above g_init for the update
  nasmc_controller c = make_controller(s);
  // Step k-1 as the state remembers it.
  const double phi[NASMC_NEURONS] = {0.5, 0.25, 0.125, 0.1, 0.05};
  const double u_prev[2] = {0.3, -0.2};
  const double x_pred[2] = {0.25, -0.1};
  std::memcpy(c.state.phi_prev, phi, sizeof phi);
  // v(k-1), the command the firmware applied; x(k-1) = 0, so the relative
  // form's regressor v - x(k-1) is v itself
  c.state.fw.applied[0] = u_prev[0];
  c.state.fw.applied[1] = u_prev[1];
  c.state.fw.quiet[0] = c.state.fw.quiet[1] = 0;
  c.state.x_pred[0] = x_pred[0];
  c.state.x_pred[1] = x_pred[1];
  c.state.have_prev = 1;
  nasmc_input in;
  std::memset(&in, 0, sizeof in);
  in.speed[0] = 0.27;   // r = +0.02
  in.speed[1] = -0.13;  // r = -0.03
  nasmc_output out;
  nasmc_controller_step(&c, &in, &out);
  ASSERT_EQ(out.status & NASMC_STATUS_INPUT_REJECTED, 0u);
  double qq = 0.0;
  for (double v : phi) qq += v * v;
  for (int i = 0; i < 2; ++i) {
    const double r = in.speed[i] - x_pred[i];
    const double q2 = qq + u_prev[i] * u_prev[i];
    const double k = 2.0 / (0.9 + 2.0 * q2);
    // the fit, then the leakage (1 - sigma)
    for (int j = 0; j < NASMC_NEURONS; ++j)
      EXPECT_NEAR(c.state.w_f[i][j], k * phi[j] * r * (1.0 - s.leakage), 1e-15) << i << " " << j;
    EXPECT_NEAR(c.state.w_g[i], s.g_init[i] + k * u_prev[i] * r, 1e-15) << i;
    for (int j = 0; j < NASMC_RLS_PARAMS; ++j) {
      const double qj = j < NASMC_NEURONS ? phi[j] : u_prev[i];
      for (int l = 0; l < NASMC_RLS_PARAMS; ++l) {
        const double ql = l < NASMC_NEURONS ? phi[l] : u_prev[i];
        const double want = ((j == l ? 2.0 : 0.0) - 4.0 * qj * ql / (0.9 + 2.0 * q2)) / 0.9;
        EXPECT_NEAR(c.state.rls_cov[i][j][l], want, 1e-13) << i << " " << j << " " << l;
      }
    }
  }
}

// The fit predicts the robot: on a figure eight (both speeds keep
// changing) from g_hat(0) = 1.95 and near-zero weights, the one-step
// prediction x_hat(k) made at k-1 is good to 1 mm/s after 40 s, several
// times better than the gradient law (28)-(29) on the same run, and
// g_hat lies within 50 % of the true T0/theta. g_hat alone is not pinned
// down: u(k-1) is also an input of phi, and u(k) ~ u(k-1).
double prediction_rms(nasmc_adaptation_law law, double g_hat_out[2]) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = law;
  if (law == NASMC_LAW_GRADIENT) s.gamma_delta = 0.1;
  nasmc_plant_settings ps = nominal_plant();
  nasmc_trajectory eight;
  nasmc_trajectory_default(&eight);
  eight.type = NASMC_TRAJ_LEMNISCATE;
  eight.size = 1.5;
  eight.period = 40.0;
  eight.center[0] = eight.center[1] = 0.0;
  ps.initial_pose[0] = -0.1414;
  ps.initial_pose[1] = -0.1414;
  ps.initial_pose[2] = 0.7854;
  Loop loop(s, ps, eight);
  double pred[2] = {0, 0}, sq = 0;
  int n = 0;
  loop.run(800, nullptr, [&](long k, const nasmc_input& in, const nasmc_output&) {
    if (k >= 400) {
      for (int i = 0; i < 2; ++i) sq += (in.speed[i] - pred[i]) * (in.speed[i] - pred[i]);
      ++n;
    }
    pred[0] = loop.ctl.state.x_pred[0];
    pred[1] = loop.ctl.state.x_pred[1];
  });
  g_hat_out[0] = loop.ctl.state.w_g[0];
  g_hat_out[1] = loop.ctl.state.w_g[1];
  return std::sqrt(sq / (2 * n));
}

TEST(ControllerStep, LeastSquaresPredictsTheRobot) {
  double g_rls[2], g_grad[2];
  const double rls = prediction_rms(NASMC_LAW_RLS, g_rls);
  const double grad = prediction_rms(NASMC_LAW_GRADIENT, g_grad);
  EXPECT_LT(rls, 1e-3);
  EXPECT_LT(5 * rls, grad) << "least squares " << rls << ", gradient " << grad;
  nasmc_theta theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  const nasmc_kappa kappa = nasmc_kappa_from_theta(&theta, kT0);
  double g[2];
  nasmc_dynamics_g(&kappa, g);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(g_rls[i], 0.5 * g[i]) << i;
    EXPECT_LT(g_rls[i], 1.5 * g[i]) << i;
  }
}

// Nothing excites a robot held at rest: P must not wind up past its cap,
// stays symmetric with a positive diagonal, and the weights stay put.
TEST(ControllerStep, LeastSquaresCovarianceStaysCappedWithoutExcitation) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  nasmc_controller c = make_controller(s);
  nasmc_input in;
  std::memset(&in, 0, sizeof in);  // at rest, reference at rest at the pose
  in.pose[0] = -kA;
  for (int j = 0; j < 3; ++j) in.ref[j][0] = 0.0;
  nasmc_output out;
  double max_trace = 0.0;
  for (int k = 0; k < 20000; ++k) {
    nasmc_controller_step(&c, &in, &out);
    for (int i = 0; i < 2; ++i) {
      double trace = 0.0;
      for (int j = 0; j < NASMC_RLS_PARAMS; ++j) {
        ASSERT_GT(c.state.rls_cov[i][j][j], 0.0) << k;
        trace += c.state.rls_cov[i][j][j];
        for (int l = 0; l < NASMC_RLS_PARAMS; ++l)
          ASSERT_EQ(c.state.rls_cov[i][j][l], c.state.rls_cov[i][l][j]) << k;
      }
      max_trace = std::max(max_trace, trace);
    }
    ASSERT_TRUE(std::isfinite(out.u[0]) && std::isfinite(out.u[1])) << k;
  }
  EXPECT_LE(max_trace, s.rls_max_trace * (1 + 1e-12));
  // The cap is reached: without it the trace would be p0 6 / 0.96^20000.
  EXPECT_GT(max_trace, 0.99 * s.rls_max_trace);
}

// The change detector through a load change (x2.5 at 20 s, plant delay
// 2): an estimated delay (auto) above rls_change_max_delay keeps it off
// from the step on, at or below it (2, the default) it widens P; a delay
// the controller is told is trusted whatever rls_change_max_delay is; with
// the threshold at 0 never.
TEST(ControllerStep, ModelChangeWaitsForADelayItMayTrust) {
  auto widened_after_load = [](int delay_setting, double max_delay, double threshold) {
    nasmc_settings s = default_settings(NASMC_NASMC);
    s.delay_steps = delay_setting;
    s.rls_change_max_delay = max_delay;
    s.rls_change_threshold[0] = s.rls_change_threshold[1] = threshold;
    nasmc_plant_settings p = disturbed_plant();
    p.delay_steps = 2;
    p.load_changes[0].theta_scale[0] = p.load_changes[0].theta_scale[1] = 2.5;
    Loop loop(s, p, pentagon());
    int widened = 0;
    loop.run(400, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
      if (k * kT0 < p.load_changes[0].time) return;
      // the estimate has found the plant's delay before the step
      EXPECT_EQ(out.delay_steps, 2) << k;
      widened += (out.status & NASMC_STATUS_MODEL_CHANGED) != 0;
    });
    return widened;
  };
  EXPECT_EQ(widened_after_load(NASMC_DELAY_AUTO, 1.0, 4.0), 0);
  EXPECT_GT(widened_after_load(NASMC_DELAY_AUTO, 2.0, 4.0), 0);
  EXPECT_GT(widened_after_load(2, 1.0, 4.0), 0);
  EXPECT_GT(widened_after_load(2, 0.0, 4.0), 0);
  EXPECT_EQ(widened_after_load(2, 2.0, 0.0), 0);
}

}  // namespace
