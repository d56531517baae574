// test_controller.cpp - nasmc_controller_step against the Eigen reference
// (reference_eigen.hpp), and the documented guarantees of controller.h:
// settings validation, input rejection, limits, projection, convergence.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"
#include "reference_eigen.hpp"

namespace {

constexpr double kT0 = 0.1;       // [s]
constexpr double kA = 0.2;        // [m]
constexpr double kMatch = 1e-9;   // core vs reference
constexpr double kLimitTol = 1e-12;
constexpr int kLockstepSteps = 400;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

nasmc_settings default_settings(nasmc_controller_type type) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  s.type = type;
  s.t0 = kT0;
  s.a = kA;
  // The reference models the firmware with the delay fixed at 0 and
  // neither the limit detector nor the governor; test_firmware.cpp
  // covers those.
  s.delay_steps = 0;
  s.detect_limits = 0;
  s.governor_enabled = 0;
  s.kinematic_design_gain = 1e-3;  // nor the kinematic gains' scaling
  return s;
}

nasmc_controller make_controller(const nasmc_settings& s) {
  nasmc_controller c;
  nasmc_error_info info;
  info.message[0] = '\0';
  const nasmc_error err = nasmc_controller_init(&c, &s, &info);
  EXPECT_EQ(err, NASMC_OK) << info.message;
  return c;
}

// A plant that differs from anything nominal: the Pioneer 3DX without
// laser, a speed bias, odometry noise and a load change.
nasmc_plant_settings disturbed_plant() {
  nasmc_plant_settings p;
  nasmc_plant_settings_default(&p);
  p.theta = *nasmc_robot_theta(NASMC_ROBOT_P3DX_WITHOUT_LASER);
  p.t0 = kT0;
  p.a = kA;
  p.initial_pose[0] = -0.3;  // off the path, so limits act at the start
  p.initial_pose[1] = -0.4;
  p.initial_pose[2] = 0.8;
  p.speed_bias[0] = 0.02;
  p.speed_bias[1] = -0.04;
  p.speed_noise_std[0] = 0.002;
  p.speed_noise_std[1] = 0.005;
  p.odometry_noise_std[0] = 0.001;
  p.odometry_noise_std[1] = 0.001;
  p.odometry_noise_std[2] = 0.002;
  p.load_change_count = 1;
  p.load_changes[0].time = 20.0;
  for (int i = 0; i < 6; ++i) p.load_changes[0].theta_scale[i] = 1.0;
  p.load_changes[0].theta_scale[0] = 1.5;
  p.load_changes[0].theta_scale[1] = 1.5;
  p.seed = 11;
  return p;
}

nasmc_plant_settings nominal_plant() {
  nasmc_plant_settings p;
  nasmc_plant_settings_default(&p);
  p.t0 = kT0;
  p.a = kA;
  return p;
}

nasmc_trajectory pentagon() {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  return t;
}

nasmc_trajectory circle() {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_CIRCLE;
  t.radius = 1.0;
  t.speed = 0.2;
  t.center[0] = 0.0;
  t.center[1] = 1.0;
  return t;
}

nasmc_input make_input(const nasmc_odometry& o, const nasmc_trajectory& t,
                       long k) {
  nasmc_input in;
  nasmc_input_fill(&in, o.pose, o.speed, &t, k * kT0, kT0);
  return in;
}

// Drives the plant with the core's command; calls visit(k, input, output,
// controller) after each step. edit(k, input) may alter the input first.
struct Loop {
  nasmc_plant plant;
  nasmc_controller ctl;
  nasmc_trajectory traj;
  bool feed_oracle = true;

  Loop(const nasmc_settings& s, const nasmc_plant_settings& ps,
       const nasmc_trajectory& t)
      : ctl(make_controller(s)), traj(t) {
    char msg[256] = {0};
    EXPECT_EQ(nasmc_plant_init(&plant, &ps, msg, sizeof msg), 0) << msg;
  }

  void run(int steps,
           const std::function<void(long, nasmc_input&)>& edit,
           const std::function<void(long, const nasmc_input&,
                                    const nasmc_output&)>& visit) {
    for (long k = 0; k < steps; ++k) {
      nasmc_odometry o;
      nasmc_plant_measure(&plant, &o);
      nasmc_input in = make_input(o, traj, k);
      if (edit) edit(k, in);
      if (feed_oracle) nasmc_controller_set_oracle_theta(&ctl, &plant.theta_now, nullptr);
      nasmc_output out;
      nasmc_controller_step(&ctl, &in, &out);
      if (visit) visit(k, in, out);
      nasmc_plant_step(&plant, out.u);
    }
  }
};

void expect_vec(const char* what, const double* core,
                const Eigen::VectorXd& ref, long k, double tol = kMatch) {
  for (int i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(core[i], ref(i), tol) << what << "[" << i << "] at step " << k;
  }
}

// Runs the core and the reference in lockstep on the same inputs.
void lockstep(const nasmc_settings& s, const nasmc_plant_settings& ps,
              const nasmc_trajectory& traj, int steps, unsigned* seen_status,
              const std::function<void(long, nasmc_input&)>& edit = nullptr) {
  Loop loop(s, ps, traj);
  // From the documented seeded draw, not from a copy of the core's state.
  nasmc_ref::NasmcReference ref(s, nasmc_ref::NasmcReference::initial_state(s));
  const bool neural = s.type == NASMC_NASMC || s.type == NASMC_SMC;
  unsigned seen = 0;
  bool stopped = false;
  loop.run(steps, edit, [&](long k, const nasmc_input& in, const nasmc_output& out) {
    if (loop.feed_oracle) ref.set_oracle_theta(loop.plant.theta_now);
    const nasmc_ref::Output& r = ref.step(in);
    seen |= out.status;
    if (stopped) return;
    EXPECT_EQ(out.status, r.status) << "status at step " << k;
    expect_vec("u", out.u, r.u, k);
    if (out.status & NASMC_STATUS_INPUT_REJECTED) {
      stopped = ::testing::Test::HasFailure();
      return;
    }
    expect_vec("x_ref", out.x_ref, r.x_ref, k);
    expect_vec("x_ref_next", out.x_ref_next, r.x_ref_next, k);
    expect_vec("e", out.e, r.e, k);
    expect_vec("pose_error", out.pose_error, r.pose_error, k);
    // S(k) (6) belongs to the sliding-surface laws (and eq. (13)).
    if (neural || s.type == NASMC_ORACLE) expect_vec("s", out.s, r.s, k);
    if (neural) {
      expect_vec("f_hat", out.f_hat, r.f_hat, k);
      expect_vec("g_hat", out.g_hat, r.g_hat, k);
      expect_vec("delta_hat", out.delta_hat, r.delta_hat, k);
      expect_vec("u_delta", out.u_delta, r.u_delta, k);
      EXPECT_NEAR(out.surface_energy, r.surface_energy, kMatch) << k;
      EXPECT_NEAR(out.weight_norm_f, r.weight_norm_f, kMatch) << k;
      EXPECT_NEAR(out.weight_norm_g, r.weight_norm_g, kMatch) << k;
      EXPECT_NEAR(out.weight_norm_delta, r.weight_norm_delta, kMatch) << k;
      const nasmc_state& st = loop.ctl.state;
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < NASMC_NEURONS; ++j) {
          // relative: the plain form learns weights of order 1 and more
          EXPECT_NEAR(st.w_f[i][j], ref.w_f()(i, j),
                      kMatch * std::max(1.0, std::fabs(ref.w_f()(i, j))))
              << "w_f " << k;
          EXPECT_NEAR(st.w_delta[i][j], ref.w_delta()(i, j), kMatch) << "w_delta " << k;
        }
        EXPECT_NEAR(st.w_g[i], ref.g_hat()(i), kMatch) << "w_g " << k;
        EXPECT_NEAR(st.e_sum[i], ref.e_sum()(i), kMatch) << "e_sum " << k;
      }
    }
    if (::testing::Test::HasFailure()) {
      // One disagreeing step is enough; the rest would repeat it.
      stopped = true;
      ADD_FAILURE() << "first disagreement at step " << k;
    }
  });
  if (seen_status) *seen_status = seen;
}

// Inputs with a rejected sample and a frozen stretch in them.
void rough_inputs(long k, nasmc_input& in) {
  if (k == 150) in.speed[0] = kNaN;
  if (k >= 200 && k < 215) in.freeze_adaptation = 1;
}

// -------------------------------------------------------------- lockstep

TEST(ControllerVsReference, NasmcIncrementMatchesOverAClosedLoop) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.f_structure = NASMC_F_INCREMENT;
  unsigned seen = 0;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, &seen, rough_inputs);
  // The run exercised the limits and the rejection path.
  EXPECT_TRUE(seen & NASMC_STATUS_INPUT_REJECTED);
  EXPECT_TRUE(seen & (NASMC_STATUS_ACCEL_LIMITED | NASMC_STATUS_SPEED_LIMITED));
}

TEST(ControllerVsReference, NasmcPredictionSignalMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = NASMC_LAW_GRADIENT;
  s.adaptation_signal = NASMC_ADAPT_PREDICTION;
  s.gamma_f *= 3;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

// (28)-(30) as printed: gradient law driven by S.
TEST(ControllerVsReference, NasmcGradientLawMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = NASMC_LAW_GRADIENT;
  s.adaptation_signal = NASMC_ADAPT_SURFACE;
  s.gamma_delta = 0.1;
  s.g_init[0] = s.g_init[1] = 1.0;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

// The least squares law with a slow forgetting factor and a low trace cap,
// so that the cap acts during the run; W_delta driven by the prediction.
TEST(ControllerVsReference, NasmcLeastSquaresWithCapAndPredictionSignalMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = NASMC_LAW_RLS;
  s.adaptation_signal = NASMC_ADAPT_PREDICTION;
  s.rls_forgetting = 0.9;
  s.rls_initial_covariance = 5.0;
  s.rls_max_trace = 31.0;
  s.gamma_delta = 0.05;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, NasmcPlainMatchesOverAClosedLoop) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.f_structure = NASMC_F_PLAIN;
  // Least squares on the plain form grows weights of order 1 whose last
  // digits the two implementations round differently; the fit itself is
  // checked on the increment form.
  s.adaptation_law = NASMC_LAW_GRADIENT;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, NasmcWithRobustTermAndBoundaryLayerMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.robust_enabled = 1;
  s.robust_alpha0 = 0.01;
  s.robust_max[0] = 0.05;
  s.robust_max[1] = 0.1;
  s.boundary_layer[0] = 0.02;
  s.boundary_layer[1] = 0.05;
  s.gamma_f *= 5;
  s.gamma_delta *= 5;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, NasmcWithSignAndNoBoundaryLayerMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.boundary_layer[0] = s.boundary_layer[1] = 0.0;
  s.robust_enabled = 1;
  s.robust_alpha0 = 0.0;
  s.robust_max[0] = s.robust_max[1] = 0.02;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, SmcMatchesOverAClosedLoop) {
  lockstep(default_settings(NASMC_SMC), disturbed_plant(), pentagon(),
           kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, KinematicMatchesOverAClosedLoop) {
  lockstep(default_settings(NASMC_KINEMATIC), disturbed_plant(), pentagon(),
           kLockstepSteps, nullptr, rough_inputs);
}

// controller.h: NASMC_ORACLE is eq. (13) with the true f and g; (13) has
// no robust term u_Delta, so the default robust_enabled must not change it.
TEST(ControllerVsReference, OracleMatchesOverAClosedLoop) {
  lockstep(default_settings(NASMC_ORACLE), disturbed_plant(), pentagon(),
           kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, OracleWithoutRobustTermMatches) {
  nasmc_settings s = default_settings(NASMC_ORACLE);
  s.robust_enabled = 0;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, PidMatchesOverAClosedLoop) {
  nasmc_settings s = default_settings(NASMC_PID);
  s.pid_kp[0] = 1.2;
  s.pid_kp[1] = 1.5;
  s.pid_ki[0] = 3.0;
  s.pid_ki[1] = 4.0;
  s.pid_kd[0] = 0.01;
  s.pid_kd[1] = 0.02;
  lockstep(s, disturbed_plant(), pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

TEST(ControllerVsReference, NasmcMatchesWithADelayedPlant) {
  nasmc_plant_settings ps = disturbed_plant();
  ps.delay_steps = 2;
  lockstep(default_settings(NASMC_NASMC), ps, pentagon(), kLockstepSteps, nullptr,
           rough_inputs);
}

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
                            NASMC_STATUS_REF_LIMITED), 0u) << k;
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

TEST(ControllerStep, OracleFollowsTheReachingLawExactly) {
  // With the true f and g, no disturbance and nothing clipped, (13) makes
  // S(k+1) - S(k) = -alpha T0 S(k) - eta T0 sign(S(k)), eq. (11).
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
  loop.run(200, nullptr, [&](long k, const nasmc_input&, const nasmc_output& out) {
    ASSERT_EQ(out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED |
                            NASMC_STATUS_REF_LIMITED), 0u) << k;
    if (k > 0) {
      for (int i = 0; i < 2; ++i) {
        const double sg = (prev_s[i] > 0) - (prev_s[i] < 0);
        const double want = prev_s[i] - s.alpha[i] * kT0 * prev_s[i] - s.eta[i] * kT0 * sg;
        EXPECT_NEAR(out.s[i], want, 1e-9) << k << " " << i;
      }
    }
    prev_s[0] = out.s[0];
    prev_s[1] = out.s[1];
  });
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
  in.speed[0] = 0.27;  // r = +0.02
  in.speed[1] = -0.13; // r = -0.03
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

// ------------------------------------------------------------ validation

bool message_names(const char* msg, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (std::strstr(msg, n) != nullptr) return true;
  }
  return false;
}

void expect_refused(const nasmc_settings& s,
                    std::initializer_list<const char*> names,
                    const char* what) {
  nasmc_controller c;
  nasmc_error_info info;
  info.code = NASMC_OK;
  info.message[0] = '\0';
  EXPECT_EQ(nasmc_controller_init(&c, &s, &info), NASMC_ERR_INVALID_SETTING) << what;
  EXPECT_EQ(info.code, NASMC_ERR_INVALID_SETTING) << what;
  EXPECT_TRUE(message_names(info.message, names))
      << what << ": message \"" << info.message << "\" does not name it";
  EXPECT_EQ(nasmc_settings_validate(&s, nullptr), NASMC_ERR_INVALID_SETTING) << what;
}

TEST(ControllerInit, DefaultSettingsAreValidForEveryType) {
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    nasmc_settings s = default_settings(static_cast<nasmc_controller_type>(t));
    nasmc_error_info info;
    EXPECT_EQ(nasmc_settings_validate(&s, &info), NASMC_OK) << info.message;
  }
}

TEST(ControllerInit, RefusesBadSampleTime) {
  const nasmc_settings good = default_settings(NASMC_NASMC);
  for (double t0 : {0.0, -0.1, kNaN, kInf}) {
    nasmc_settings s = good;
    s.t0 = t0;
    expect_refused(s, {"t0", "sample_time"}, "t0");
  }
}

TEST(ControllerInit, RefusesBadGains) {
  const nasmc_settings good = default_settings(NASMC_NASMC);
  nasmc_settings s = good;
  s.kinematic.gain[0] = 0.0;
  expect_refused(s, {"gain"}, "kinematic gain 0");
  s = good;
  s.kinematic.gain[1] = -0.3;
  expect_refused(s, {"gain"}, "kinematic gain < 0");
  s = good;
  s.kinematic.gain[0] = 1.5;  // kinematic.h: per-sample gain in (0, 1]
  expect_refused(s, {"gain"}, "kinematic gain > 1");
  s = good;
  s.kinematic.saturation[0] = 0.0;
  expect_refused(s, {"saturation"}, "kinematic saturation 0");
  s = good;
  s.alpha[0] = -1.0;
  expect_refused(s, {"alpha"}, "alpha < 0");
  s = good;
  s.alpha[0] = 0.0;  // controller.h: 0 < alpha_i T0
  expect_refused(s, {"alpha"}, "alpha = 0");
  s = good;
  s.alpha[1] = 2.0 / kT0;  // alpha T0 = 2 > 1
  expect_refused(s, {"alpha"}, "alpha T0 > 1");
  s = good;
  s.gamma_f = -0.1;
  expect_refused(s, {"gamma_f"}, "gamma_f < 0");
  s = good;
  s.eta[0] = -0.1;
  expect_refused(s, {"eta"}, "eta < 0");
  s = good;
  s.lambda[1] = kNaN;
  expect_refused(s, {"lambda"}, "lambda NaN");
  s = good;
  s.max_speed[0] = 0.0;
  expect_refused(s, {"max_speed"}, "max_speed 0");
  s = good;
  s.max_accel[1] = -1.0;
  expect_refused(s, {"max_accel"}, "max_accel < 0");
  s = good;
  s.gamma_delta = kNaN;
  expect_refused(s, {"gamma_delta"}, "gamma_delta NaN");
  s = good;
  s.bound_f = 0.0;
  expect_refused(s, {"bound_f"}, "bound_f 0");
  for (double g : {0.0, -0.5, 1.5, kNaN}) {
    s = good;
    s.robust_gain = g;
    expect_refused(s, {"robust.gain"}, "robust gain");
  }
  for (double mu : {0.0, 0.4, 1.01, kNaN, kInf}) {
    s = good;
    s.rls_forgetting = mu;
    expect_refused(s, {"rls_forgetting"}, "forgetting factor");
  }
  for (double p0 : {0.0, -1.0, kNaN, 1e7}) {
    s = good;
    s.rls_initial_covariance = p0;
    expect_refused(s, {"rls_initial_covariance"}, "initial covariance");
  }
  s = good;
  s.rls_max_trace = NASMC_RLS_PARAMS * s.rls_initial_covariance * 0.9;
  expect_refused(s, {"rls_max_trace"}, "trace cap below trace(P(0))");
  s = good;
  s.rls_max_trace = kNaN;
  expect_refused(s, {"rls_max_trace"}, "trace cap NaN");
  s = good;
  s.adaptation_law = static_cast<nasmc_adaptation_law>(7);
  expect_refused(s, {"adaptation.law"}, "unknown law");
}

TEST(ControllerInit, RefusesEmptyOrInvertedGRange) {
  const nasmc_settings good = default_settings(NASMC_NASMC);
  nasmc_settings s = good;
  s.g_min = s.g_max;
  expect_refused(s, {"g_min", "g_max"}, "g_min == g_max");
  s = good;
  s.g_min = good.g_max + 0.1;
  expect_refused(s, {"g_min", "g_max"}, "g_min > g_max");
  s = good;
  s.g_min = 0.0;
  expect_refused(s, {"g_min"}, "g_min = 0");
  s = good;
  s.g_init[0] = s.g_max * 2.0;
  expect_refused(s, {"g_init"}, "g_init outside");
  s = good;
  s.g_max = kNaN;
  expect_refused(s, {"g_max"}, "g_max NaN");
}

TEST(ControllerInit, RefusesBadRbf) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.rbf_f.width[2] = 0.0;
  expect_refused(s, {"width", "rbf"}, "rbf width 0");
  s = default_settings(NASMC_NASMC);
  s.rbf_delta.scale[4] = -1.0;
  expect_refused(s, {"scale", "rbf"}, "rbf scale < 0");
}

TEST(ControllerInit, NullArgumentsAreReported) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  EXPECT_EQ(nasmc_controller_init(nullptr, &s, nullptr), NASMC_ERR_NULL);
  nasmc_controller c;
  EXPECT_EQ(nasmc_controller_init(&c, nullptr, nullptr), NASMC_ERR_NULL);
}

TEST(ControllerInit, TypeNamesRoundTrip) {
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    const auto type = static_cast<nasmc_controller_type>(t);
    const char* name = nasmc_controller_type_name(type);
    ASSERT_NE(name, nullptr);
    EXPECT_EQ(nasmc_controller_type_from_name(name), type) << name;
  }
  EXPECT_EQ(nasmc_controller_type_from_name("bogus"), NASMC_CONTROLLER_TYPE_COUNT);
}

TEST(ControllerInit, ImcTuningOfThePi) {
  // Pioneer 2 linear channel th1 = 0.3037 s, th4 = 0.9835, tau_c = 0.3 s:
  // kp = 0.3037/0.3 = 1.012333..., ki = 0.9835/0.3 = 3.278333... [1/s].
  double kp = 0, ki = 0;
  nasmc_pid_tune_imc(0.3037, 0.9835, 0.3, &kp, &ki);
  EXPECT_NEAR(kp, 1.0123333333, 1e-9);
  EXPECT_NEAR(ki, 3.2783333333, 1e-9);
}

// ---------------------------------------------------- seeded initial state

TEST(ControllerReset, WeightsAreSeededAndReproducible) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.1;
  s.seed = 5;
  nasmc_controller a = make_controller(s), b = make_controller(s);
  s.seed = 6;
  nasmc_controller c = make_controller(s);
  double diff = 0, sum = 0, sq = 0;
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(a.state.w_g[i], s.g_init[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(a.state.w_f[i][j], b.state.w_f[i][j]);
      EXPECT_EQ(a.state.w_delta[i][j], b.state.w_delta[i][j]);
      diff += std::fabs(a.state.w_f[i][j] - c.state.w_f[i][j]) +
              std::fabs(a.state.w_delta[i][j] - c.state.w_delta[i][j]);
      for (double w : {a.state.w_f[i][j], a.state.w_delta[i][j]}) {
        sum += w;
        sq += w * w;
      }
    }
  }
  EXPECT_GT(diff, 1e-6);
  // 20 draws of N(0, 0.1^2): the sample spread is well inside (0.03, 0.2).
  const double n = 4 * NASMC_NEURONS;
  const double sd = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_GT(sd, 0.03);
  EXPECT_LT(sd, 0.2);
}

TEST(ControllerReset, WeightsFollowTheDocumentedDrawOrder) {
  for (uint64_t seed : {1ull, 2ull, 977ull}) {
    nasmc_settings s = default_settings(NASMC_NASMC);
    s.weight_init_std = 0.2;
    s.seed = seed;
    const nasmc_controller c = make_controller(s);
    const nasmc_state want = nasmc_ref::NasmcReference::initial_state(s);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < NASMC_NEURONS; ++j) {
        EXPECT_EQ(c.state.w_f[i][j], want.w_f[i][j]) << seed << " w_f " << i << j;
        EXPECT_EQ(c.state.w_delta[i][j], want.w_delta[i][j]) << seed << " w_delta " << i << j;
      }
      EXPECT_EQ(c.state.w_g[i], want.w_g[i]);
    }
  }
}

TEST(ControllerReset, ZeroStdStartsFromZeroWeights) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.0;
  nasmc_controller c = make_controller(s);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(c.state.w_f[i][j], 0.0);
      EXPECT_EQ(c.state.w_delta[i][j], 0.0);
    }
  }
}

TEST(ControllerReset, ResetRestoresTheInitialStateAfterARun) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.05;
  Loop loop(s, disturbed_plant(), pentagon());
  const nasmc_state initial = loop.ctl.state;
  loop.run(100, nullptr, nullptr);
  EXPECT_NE(std::memcmp(&initial.w_f, &loop.ctl.state.w_f, sizeof initial.w_f), 0);
  nasmc_controller_reset(&loop.ctl);
  const nasmc_state& st = loop.ctl.state;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(st.w_g[i], initial.w_g[i]);
    EXPECT_EQ(st.e_sum[i], 0.0);
    EXPECT_EQ(st.u_prev[i], 0.0);
    EXPECT_EQ(st.s_prev[i], 0.0);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(st.w_f[i][j], initial.w_f[i][j]);
      EXPECT_EQ(st.w_delta[i][j], initial.w_delta[i][j]);
    }
  }
  EXPECT_EQ(st.have_prev, 0);
  EXPECT_EQ(st.steps, 0u);
}

// ----------------------------------------------------------- the RBF layer

TEST(Rbf, MatchesReferenceAndPeaksAtItsCentres) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  const nasmc_ref::Rbf ref = nasmc_ref::Rbf::from(s.rbf_f);
  uint64_t rng = 99;
  for (int n = 0; n < 200; ++n) {
    double in[NASMC_RBF_INPUTS], out[NASMC_NEURONS];
    Eigen::VectorXd v(NASMC_RBF_INPUTS);
    for (int i = 0; i < NASMC_RBF_INPUTS; ++i) {
      in[i] = (2 * nasmc_rng_uniform(&rng) - 1) * s.rbf_f.scale[i];
      v(i) = in[i];
    }
    nasmc_rbf_eval(&s.rbf_f, in, out);
    const Eigen::VectorXd r = ref.eval(v);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_NEAR(out[j], r(j), 1e-14);
      EXPECT_GT(out[j], 0.0);
      EXPECT_LE(out[j], 1.0);
    }
  }
  // At centre j (in input units: c_j * scale) neuron j gives exactly 1.
  for (int j = 0; j < NASMC_NEURONS; ++j) {
    double in[NASMC_RBF_INPUTS], out[NASMC_NEURONS];
    for (int i = 0; i < NASMC_RBF_INPUTS; ++i) {
      in[i] = s.rbf_f.centre[j][i] * s.rbf_f.scale[i];
    }
    nasmc_rbf_eval(&s.rbf_f, in, out);
    EXPECT_NEAR(out[j], 1.0, 1e-14);
  }
}

// ---------------------------------------------------------- input rejection

TEST(ControllerStep, NonFiniteInputIsRejectedAndLeavesTheStateAlone) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  struct Bad {
    const char* what;
    std::function<void(nasmc_input&)> spoil;
  };
  const std::vector<Bad> bads = {
      {"pose NaN", [](nasmc_input& in) { in.pose[2] = kNaN; }},
      {"speed inf", [](nasmc_input& in) { in.speed[1] = kInf; }},
      {"ref NaN", [](nasmc_input& in) { in.ref[2][0] = kNaN; }},
      {"ref -inf", [](nasmc_input& in) { in.ref[0][1] = -kInf; }},
  };
  for (const Bad& bad : bads) {
    Loop loop(s, disturbed_plant(), pentagon());
    loop.run(60, nullptr, nullptr);
    const nasmc_state before = loop.ctl.state;
    nasmc_odometry o;
    nasmc_plant_measure(&loop.plant, &o);
    nasmc_input in = make_input(o, loop.traj, 60);
    bad.spoil(in);
    nasmc_output out;
    nasmc_controller_step(&loop.ctl, &in, &out);
    EXPECT_TRUE(out.status & NASMC_STATUS_INPUT_REJECTED) << bad.what;
    EXPECT_EQ(out.u[0], 0.0) << bad.what;
    EXPECT_EQ(out.u[1], 0.0) << bad.what;
    const nasmc_state& st = loop.ctl.state;
    EXPECT_EQ(std::memcmp(st.w_f, before.w_f, sizeof st.w_f), 0) << bad.what;
    EXPECT_EQ(std::memcmp(st.w_g, before.w_g, sizeof st.w_g), 0) << bad.what;
    EXPECT_EQ(std::memcmp(st.w_delta, before.w_delta, sizeof st.w_delta), 0) << bad.what;
    EXPECT_EQ(std::memcmp(st.e_sum, before.e_sum, sizeof st.e_sum), 0) << bad.what;
    EXPECT_EQ(std::memcmp(st.s_prev, before.s_prev, sizeof st.s_prev), 0) << bad.what;
    EXPECT_EQ(st.u_prev[0], 0.0) << bad.what;  // remembered for the rate limit
    EXPECT_EQ(st.u_prev[1], 0.0) << bad.what;
    // The next valid step starts from the zero command and does not adapt.
    nasmc_plant_step(&loop.plant, out.u);
    nasmc_plant_measure(&loop.plant, &o);
    in = make_input(o, loop.traj, 61);
    nasmc_controller_step(&loop.ctl, &in, &out);
    EXPECT_FALSE(out.status & NASMC_STATUS_INPUT_REJECTED) << bad.what;
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::fabs(out.u[i]), s.max_accel[i] * kT0 + kLimitTol) << bad.what;
    }
    EXPECT_EQ(std::memcmp(st.w_f, before.w_f, sizeof st.w_f), 0) << bad.what;
    EXPECT_EQ(std::memcmp(st.w_g, before.w_g, sizeof st.w_g), 0) << bad.what;
  }
}

TEST(ControllerStep, FreezeAdaptationKeepsTheWeights) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  Loop loop(s, disturbed_plant(), pentagon());
  loop.run(60, nullptr, nullptr);
  const nasmc_state before = loop.ctl.state;
  bool frozen_flag = true;
  loop.run(20, [](long, nasmc_input& in) { in.freeze_adaptation = 1; },
           [&](long, const nasmc_input&, const nasmc_output& out) {
             frozen_flag = frozen_flag && (out.status & NASMC_STATUS_ADAPTATION_FROZEN);
           });
  EXPECT_TRUE(frozen_flag);
  const nasmc_state& st = loop.ctl.state;
  EXPECT_EQ(std::memcmp(st.w_f, before.w_f, sizeof st.w_f), 0);
  EXPECT_EQ(std::memcmp(st.w_g, before.w_g, sizeof st.w_g), 0);
  EXPECT_EQ(std::memcmp(st.w_delta, before.w_delta, sizeof st.w_delta), 0);
  // And without the freeze, the weights move again.
  loop.run(5, nullptr, nullptr);
  EXPECT_NE(std::memcmp(loop.ctl.state.w_f, before.w_f, sizeof st.w_f), 0);
}

// A command clipped by the controller's own limits is what the robot
// applies (the firmware model agrees with it), so the channel goes on
// learning under both laws; a channel clipped at k does not integrate e(k).
void clipped_channel_learns_but_does_not_integrate(nasmc_adaptation_law law) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.adaptation_law = law;
  s.adaptation_signal = NASMC_ADAPT_SURFACE;
  s.gamma_delta = 0.1;
  s.max_accel[1] = 1.0;  // a slow angular channel, clipped often
  nasmc_plant_settings ps = disturbed_plant();
  ps.max_accel[1] = 1.0;  // and the robot's firmware agrees
  Loop loop(s, ps, pentagon());
  int learned = 0, after_clip = 0, integrated = 0;
  nasmc_state before = loop.ctl.state;
  loop.run(600, nullptr, [&](long k, const nasmc_input& in, const nasmc_output& out) {
    const nasmc_state& st = loop.ctl.state;
    if (before.have_prev && before.clipped_prev[1] && before.fw.quiet[1] == 0 &&
        !in.freeze_adaptation && !(out.status & NASMC_STATUS_INPUT_REJECTED)) {
      ++after_clip;
      if (std::memcmp(st.w_f[1], before.w_f[1], sizeof st.w_f[1]) != 0 &&
          std::memcmp(st.w_delta[1], before.w_delta[1], sizeof st.w_delta[1]) != 0)
        ++learned;
    }
    if (st.clipped_prev[1]) {
      EXPECT_EQ(st.e_sum[1], before.e_sum[1]) << "integrated while clipped, step " << k;
    } else {
      ++integrated;
    }
    before = st;
  });
  EXPECT_GT(after_clip, 10);
  EXPECT_EQ(learned, after_clip);
  EXPECT_GT(integrated, 10);
}

TEST(ControllerStep, ClippedChannelLearnsButDoesNotIntegrateGradient) {
  clipped_channel_learns_but_does_not_integrate(NASMC_LAW_GRADIENT);
}

TEST(ControllerStep, ClippedChannelLearnsButDoesNotIntegrateLeastSquares) {
  clipped_channel_learns_but_does_not_integrate(NASMC_LAW_RLS);
}

// ----------------------------------------------------------------- limits

TEST(ControllerStep, CommandsStayWithinSpeedAndRateLimitsForEveryType) {
  for (nasmc_controller_type type :
       {NASMC_NASMC, NASMC_SMC, NASMC_PID, NASMC_KINEMATIC, NASMC_ORACLE,
        NASMC_ADAPTIVE}) {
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

}  // namespace

namespace {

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

namespace {

TEST(ControllerStep, NotifyStoppedRampsFromZeroWithoutLearning) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  nasmc_controller c = make_controller(s);
  nasmc_plant_settings ps = nominal_plant();
  nasmc_plant p;
  ASSERT_EQ(nasmc_plant_init(&p, &ps, nullptr, 0), 0);
  const nasmc_trajectory t = pentagon();
  nasmc_output out;
  for (long k = 0; k < 80; ++k) {  // cruising at the path speed, before the corner
    nasmc_odometry o;
    nasmc_plant_measure(&p, &o);
    const nasmc_input in = make_input(o, t, k);
    nasmc_controller_step(&c, &in, &out);
    nasmc_plant_step(&p, out.u);
  }
  ASSERT_GT(out.u[0], 1.5 * s.max_accel[0] * kT0);  // so one rate step shows
  const nasmc_state before = c.state;
  nasmc_controller_notify_stopped(&c);
  nasmc_odometry o;
  nasmc_plant_measure(&p, &o);
  const nasmc_input in = make_input(o, t, 80);
  nasmc_controller_step(&c, &in, &out);
  // The commands as sent ramp from zero, not from the last command; the
  // firmware model restarts from the measured speed (it ramps down from
  // where it was), so the robot's next samples teach nothing.
  EXPECT_LE(std::fabs(out.u[0]), s.max_accel[0] * kT0 + kLimitTol);
  EXPECT_LE(std::fabs(out.u[1]), s.max_accel[1] * kT0 + kLimitTol);
  EXPECT_NEAR(c.state.fw.applied[0], o.speed[0], s.max_accel[0] * kT0 + kLimitTol);
  EXPECT_GT(c.state.fw.quiet[0], 0);
  EXPECT_TRUE(out.status & NASMC_STATUS_ADAPTATION_FROZEN);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(c.state.w_g[i], before.w_g[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) EXPECT_EQ(c.state.w_f[i][j], before.w_f[i][j]);
  }
}

}  // namespace

namespace {

TEST(ControllerReset, LargeInitialWeightsStartInsideTheProjectionSet) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 100.0;
  const nasmc_controller c = make_controller(s);
  const nasmc_state ref = nasmc_ref::NasmcReference::initial_state(s);
  for (int i = 0; i < 2; ++i) {
    double nf = 0, nd = 0;
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      nf += c.state.w_f[i][j] * c.state.w_f[i][j];
      nd += c.state.w_delta[i][j] * c.state.w_delta[i][j];
      EXPECT_NEAR(c.state.w_f[i][j], ref.w_f[i][j], 1e-12);
    }
    EXPECT_NEAR(std::sqrt(nf), s.bound_f, 1e-9);  // std 100 lands on the sphere
    EXPECT_NEAR(std::sqrt(nd), s.bound_delta, 1e-9);
  }
}

TEST(ControllerStep, ImplausibleFiniteSpeedIsRejectedLikeNaN) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  nasmc_controller c = make_controller(s);
  nasmc_input in;
  std::memset(&in, 0, sizeof in);
  in.speed[0] = 1.01 * NASMC_SPEED_PLAUSIBILITY * s.max_speed[0];
  const nasmc_state before = c.state;
  nasmc_output out;
  nasmc_controller_step(&c, &in, &out);
  EXPECT_TRUE(out.status & NASMC_STATUS_INPUT_REJECTED);
  EXPECT_EQ(out.u[0], 0.0);
  EXPECT_EQ(out.u[1], 0.0);
  EXPECT_EQ(c.state.e_sum[0], before.e_sum[0]);
  in.speed[0] = 0.99 * NASMC_SPEED_PLAUSIBILITY * s.max_speed[0];  // a glitch, but possible
  nasmc_controller_step(&c, &in, &out);
  EXPECT_FALSE(out.status & NASMC_STATUS_INPUT_REJECTED);
  in.speed[0] = 0.0;
  in.pose[0] = 2.0 * NASMC_MAX_COORDINATE;
  nasmc_controller_step(&c, &in, &out);
  EXPECT_TRUE(out.status & NASMC_STATUS_INPUT_REJECTED);
}

}  // namespace
