// test_controller_reference.cpp - nasmc_controller_step against the Eigen
// reference (reference_eigen.hpp) in lockstep over closed loops, for every
// controller type and the laws' variants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "controller_test_support.hpp"
#include "reference_eigen.hpp"

namespace {

using namespace nasmc_test;

constexpr double kMatch = 1e-9;  // core vs reference
constexpr int kLockstepSteps = 400;

void expect_vec(const char* what, const double* core, const Eigen::VectorXd& ref, long k,
                double tol = kMatch) {
  for (int i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(core[i], ref(i), tol) << what << "[" << i << "] at step " << k;
  }
}

// Runs the core and the reference in lockstep on the same inputs.
void lockstep(const nasmc_settings& s, const nasmc_plant_settings& ps, const nasmc_trajectory& traj,
              int steps, unsigned* seen_status,
              const std::function<void(long, nasmc_input&)>& edit = nullptr) {
  Loop loop(s, ps, traj);
  // From the documented seeded draw, not from a copy of the core's state.
  nasmc_ref::NasmcReference ref(s, nasmc_ref::NasmcReference::initial_state(s));
  const bool neural = s.type == NASMC_NASMC || s.type == NASMC_SMC;
  unsigned seen = 0;
  bool stopped = false;
  loop.run(steps, edit, [&](long k, const nasmc_input& in, const nasmc_output& out) {
    if (loop.feed_oracle) ref.set_oracle_theta(loop.plant.theta_now);
    ref.set_linear_limit_judged(loop.ctl.state.fw.limit_judged[0] != 0);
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

// The default law through a load change (x2.5 at 20 s), with the change
// detector on both channels (the default): the widened covariance matches too.
TEST(ControllerVsReference, NasmcLeastSquaresWidenedOnTheLoadChangeMatches) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  ASSERT_EQ(s.adaptation_law, NASMC_LAW_RLS);
  ASSERT_GT(s.rls_change_threshold[1], 0.0);
  nasmc_plant_settings p = disturbed_plant();
  p.load_changes[0].theta_scale[0] = p.load_changes[0].theta_scale[1] = 2.5;
  unsigned seen = 0;
  lockstep(s, p, pentagon(), kLockstepSteps, &seen, rough_inputs);
  EXPECT_TRUE(seen & NASMC_STATUS_MODEL_CHANGED);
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
  lockstep(default_settings(NASMC_SMC), disturbed_plant(), pentagon(), kLockstepSteps, nullptr,
           rough_inputs);
}

TEST(ControllerVsReference, KinematicMatchesOverAClosedLoop) {
  lockstep(default_settings(NASMC_KINEMATIC), disturbed_plant(), pentagon(), kLockstepSteps,
           nullptr, rough_inputs);
}

// controller.h: NASMC_ORACLE is eq. (13) with the true f and g; (13) has
// no robust term u_Delta, so the default robust_enabled must not change it.
TEST(ControllerVsReference, OracleMatchesOverAClosedLoop) {
  lockstep(default_settings(NASMC_ORACLE), disturbed_plant(), pentagon(), kLockstepSteps, nullptr,
           rough_inputs);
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
  lockstep(default_settings(NASMC_NASMC), ps, pentagon(), kLockstepSteps, nullptr, rough_inputs);
}

}  // namespace
