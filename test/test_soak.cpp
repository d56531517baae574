// Soak: 10^7 NA-SMC steps (about 11.6 days of robot time at T0 = 0.1 s)
// on the pentagon against the disturbed Pioneer 3DX of
// pentagon_disturbed.yaml (speed bias, process noise, slip, odometry noise)
// whose inertia changes every 100 s. Checked on every step: the weights
// stay in the projection set; per load period: the error stays bounded and
// comes back after the change; per tenth of the run: S does not drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace {

constexpr long kSteps = 10000000;    // the 10^7, whatever it costs
constexpr long kLoadPeriod = 1000;   // steps between load changes (100 s)
constexpr long kReturnWindow = 200;  // last 20 s of a period: error back down
constexpr long kDeciles = 10;
// Load cycle: nominal, 50 % heavier (as pentagon_disturbed.yaml), 20 % lighter.
constexpr double kScale[3][6] = {
    {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}, {1.5, 1.5, 1.0, 1.0, 1.0, 1.0}, {0.8, 0.8, 1.0, 1.0, 1.0, 1.0}};

// Bounds: above the worst values of development runs (the test prints
// them), far below what a diverging or stuck loop gives.
constexpr double kMaxError = 0.3;  // [m], any step after the first period
// RMS of the last 20 s of a period. Typical periods end near 10 mm; a few
// periods on the heavy robot show a short burst of the angular channel
// (g_hat_2 falls to g_min at a corner) that lifts this to about 70 mm.
constexpr double kReturnedRms = 0.1;  // [m]
constexpr double kBurstRms = 0.03;    // [m]: periods above it are counted
// At a pentagon corner x_ref jumps to the speed limit, so |e_i| reaches
// about max_speed_i; S_i = e_i + lambda_i sum e_i T0 adds the integral.
constexpr double kMaxSurface = 3.0;          // [m/s, rad/s]
constexpr double kMaxIntegral = 1.0;         // |sum e T0| [m, rad]
constexpr double kSurfaceMeanDrift = 0.005;  // mean S_i, last tenth vs first
constexpr double kRmsGrowth = 1.5;           // RMS error, last tenth vs first

double norm(const double* w, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += w[i] * w[i];
  return std::sqrt(s);
}

// The plant has room for 16 scheduled load changes; a periodic change over
// 10^7 steps sets the current theta directly, as its own schedule would.
void set_load(nasmc_plant* p, const double scale[6]) {
  for (int j = 0; j < 6; ++j) p->theta_now.theta[j] = p->settings.theta.theta[j] * scale[j];
  p->kappa_now = nasmc_kappa_from_theta(&p->theta_now, p->settings.t0 / p->substeps);
}

struct Decile {
  double sum_s[2] = {0.0, 0.0};
  double max_abs_s[2] = {0.0, 0.0};
  double sum_error2 = 0.0;
  double max_wf = 0.0, max_wd = 0.0;
  long n = 0;
  double mean_s(int i) const { return sum_s[i] / n; }
  double rms() const { return std::sqrt(sum_error2 / n); }
};

TEST(Soak, TenMillionStepsStayBoundedThroughLoadChanges) {
  nasmc_plant_settings ps;
  nasmc_plant_settings_default(&ps);
  ps.theta = *nasmc_robot_theta(NASMC_ROBOT_P3DX_WITHOUT_LASER);
  ps.initial_pose[0] = -0.2;
  ps.speed_bias[0] = ps.speed_bias[1] = 0.01;
  ps.speed_noise_std[0] = 0.002;
  ps.speed_noise_std[1] = 0.005;
  ps.slip_std = 0.0005;
  ps.odometry_noise_std[0] = 0.001;
  ps.odometry_noise_std[1] = 0.002;
  ps.odometry_noise_std[2] = 0.002;
  ps.seed = 7;
  nasmc_plant plant;
  char message[160];
  ASSERT_EQ(nasmc_plant_init(&plant, &ps, message, sizeof(message)), 0) << message;

  nasmc_settings s;
  nasmc_settings_default(&s);
  nasmc_controller c;
  nasmc_error_info info;
  ASSERT_EQ(nasmc_controller_init(&c, &s, &info), NASMC_OK) << info.message;

  nasmc_trajectory traj;
  nasmc_trajectory_default(&traj);

  double worst_wf = 0.0, worst_wd = 0.0, g_lo = s.g_max, g_hi = s.g_min;
  double worst_error = 0.0, worst_returned = 0.0, worst_s = 0.0, worst_sum = 0.0;
  long worst_error_step = 0, worst_returned_period = 0, nonfinite = 0, rejected = 0;
  double tail_sum2 = 0.0;  // squared errors of the current period's last 20 s
  long burst_periods = 0, asymmetric = 0;
  double worst_trace = 0.0, min_cov_diag = 1e300;
  Decile dec[kDeciles];

  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < kSteps; ++k) {
    Decile& d = dec[k * kDeciles / kSteps];
    if (k > 0 && k % kLoadPeriod == 0) {
      // the period that just ended: did the error come back?
      const double tail_rms = std::sqrt(tail_sum2 / kReturnWindow);
      if (k > kLoadPeriod && tail_rms > kBurstRms) ++burst_periods;
      if (k > kLoadPeriod && tail_rms > worst_returned) {
        worst_returned = tail_rms;
        worst_returned_period = k / kLoadPeriod - 1;
      }
      tail_sum2 = 0.0;
      set_load(&plant, kScale[(k / kLoadPeriod) % 3]);
    }
    const double time = k * s.t0;
    nasmc_odometry odom;
    nasmc_plant_measure(&plant, &odom);
    nasmc_input in;
    nasmc_input_fill(&in, odom.pose, odom.speed, &traj, time, s.t0);
    nasmc_output out;
    nasmc_controller_step(&c, &in, &out);
    if (!std::isfinite(out.u[0]) || !std::isfinite(out.u[1])) ++nonfinite;
    if (out.status & NASMC_STATUS_INPUT_REJECTED) ++rejected;

    for (int i = 0; i < 2; ++i) {
      const double nf = norm(c.state.w_f[i], NASMC_NEURONS);
      const double nd = norm(c.state.w_delta[i], NASMC_NEURONS);
      worst_wf = std::max(worst_wf, nf);
      worst_wd = std::max(worst_wd, nd);
      d.max_wf = std::max(d.max_wf, nf);
      d.max_wd = std::max(d.max_wd, nd);
      g_lo = std::min(g_lo, c.state.w_g[i]);
      g_hi = std::max(g_hi, c.state.w_g[i]);
      if (!(nf <= s.bound_f * (1 + 1e-12)) || !(nd <= s.bound_delta * (1 + 1e-12)) ||
          !(c.state.w_g[i] >= s.g_min && c.state.w_g[i] <= s.g_max)) {
        ADD_FAILURE() << "step " << k << ": weights left chi_W: ||w_f|| " << nf << ", ||w_delta|| "
                      << nd << ", g_hat " << c.state.w_g[i];
        return;
      }
      worst_sum = std::max(worst_sum, std::fabs(c.state.e_sum[i]));
      // the least squares covariance: symmetric, positive diagonal, capped
      if (k % 16 == 0) {
        double trace = 0.0;
        for (int j = 0; j < NASMC_RLS_PARAMS; ++j) {
          const double pjj = c.state.rls_cov[i][j][j];
          trace += pjj;
          min_cov_diag = std::min(min_cov_diag, pjj);
          for (int l = 0; l < NASMC_RLS_PARAMS; ++l)
            if (c.state.rls_cov[i][j][l] != c.state.rls_cov[i][l][j]) ++asymmetric;
        }
        worst_trace = std::max(worst_trace, trace);
      }
    }

    const double error = std::hypot(in.ref[0][0] - plant.point[0], in.ref[0][1] - plant.point[1]);
    if (k >= kLoadPeriod) {
      if (error > worst_error || !std::isfinite(error)) {
        worst_error = error;
        worst_error_step = k;
      }
      if (k % kLoadPeriod >= kLoadPeriod - kReturnWindow) tail_sum2 += error * error;
      d.sum_error2 += error * error;
      for (int i = 0; i < 2; ++i) {
        d.sum_s[i] += out.s[i];
        d.max_abs_s[i] = std::max(d.max_abs_s[i], std::fabs(out.s[i]));
        worst_s = std::max(worst_s, std::fabs(out.s[i]));
      }
      ++d.n;
    }
    nasmc_plant_step(&plant, out.u);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("soak: %ld steps in %.1f s (%.0f ns/step incl. plant)\n", kSteps, seconds,
              1e9 * seconds / kSteps);
  std::printf(
      "soak: worst ||W_f,i|| %.4f (bound %.1f), ||W_delta,i|| %.4f (bound %.1f), "
      "g_hat in [%.4f, %.4f] (set [%.2f, %.2f])\n",
      worst_wf, s.bound_f, worst_wd, s.bound_delta, g_lo, g_hi, s.g_min, s.g_max);
  std::printf(
      "soak: worst position error after 100 s %.1f mm at step %ld; worst RMS "
      "error in the last 20 s of a load period %.1f mm (period %ld)\n",
      1e3 * worst_error, worst_error_step, 1e3 * worst_returned, worst_returned_period);
  std::printf("soak: %ld of %ld load periods end with an RMS error above %.0f mm\n", burst_periods,
              kSteps / kLoadPeriod - 1, 1e3 * kBurstRms);
  std::printf(
      "soak: worst |S_i| %.4f, worst |sum e T0| %.4f, non-finite commands %ld, "
      "rejected inputs %ld\n",
      worst_s, worst_sum, nonfinite, rejected);
  std::printf(
      "soak: least squares covariance: largest trace %.1f (cap %.1f), smallest "
      "diagonal entry %.3g, asymmetric entries %ld\n",
      worst_trace, s.rls_max_trace, min_cov_diag, asymmetric);
  for (long t = 0; t < kDeciles; ++t)
    std::printf(
        "soak: tenth %ld: RMS error %.1f mm, mean S (%+.2e, %+.2e), max |S| "
        "(%.3f, %.3f), max ||W_f,i|| %.3f, max ||W_delta,i|| %.3f\n",
        t, 1e3 * dec[t].rms(), dec[t].mean_s(0), dec[t].mean_s(1), dec[t].max_abs_s[0],
        dec[t].max_abs_s[1], dec[t].max_wf, dec[t].max_wd);
  RecordProperty("seconds", std::to_string(seconds));
  RecordProperty("worst_error_mm", std::to_string(1e3 * worst_error));
  RecordProperty("worst_returned_rms_mm", std::to_string(1e3 * worst_returned));
  RecordProperty("worst_w_f_norm", std::to_string(worst_wf));
  RecordProperty("burst_periods", std::to_string(burst_periods));

  EXPECT_EQ(nonfinite, 0);
  EXPECT_EQ(rejected, 0);
  EXPECT_LE(worst_trace, s.rls_max_trace * (1 + 1e-12));
  EXPECT_GT(min_cov_diag, 0.0);
  EXPECT_EQ(asymmetric, 0);
  EXPECT_LE(worst_error, kMaxError);
  EXPECT_LE(worst_returned, kReturnedRms) << "period " << worst_returned_period;
  EXPECT_LE(burst_periods, (kSteps / kLoadPeriod) / 100) << "more than 1 % of the periods";
  EXPECT_LE(worst_s, kMaxSurface);
  EXPECT_LE(worst_sum, kMaxIntegral);
  // No drift: the last tenth of the run against the first.
  const Decile& first = dec[0];
  const Decile& last = dec[kDeciles - 1];
  for (int i = 0; i < 2; ++i)
    EXPECT_LE(std::fabs(last.mean_s(i) - first.mean_s(i)), kSurfaceMeanDrift) << "channel " << i;
  EXPECT_LE(last.rms(), kRmsGrowth * first.rms());
}

}  // namespace
