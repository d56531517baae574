// Closed-loop behaviour of the controllers on the shipped scenarios.
#include <gtest/gtest.h>

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "nasmc/closed_loop.hpp"

namespace {

using nasmc::Metrics;
using nasmc::Scenario;

// The bound this package states for the NA-SMC on the disturbed pentagon:
// RMS position error of the control point after the 50 s settle time.
constexpr double kDisturbedPentagonBoundM = 0.015;

std::string scenario_path(const std::string& name) {
  return nasmc::default_config_dir() + "/scenarios/" + name + ".yaml";
}

Metrics run(const Scenario& sc, nasmc_controller_type type,
            nasmc::StepObserver* observer = nullptr) {
  const nasmc_settings s = nasmc::settings_for_scenario(sc, "", type);
  return nasmc::run_closed_loop(sc, s, observer);
}

class Recorder : public nasmc::StepObserver {
 public:
  void on_step(const nasmc::StepRecord& r) override {
    records.push_back(r);
    states.push_back(r.controller->state);
  }
  std::vector<nasmc::StepRecord> records;
  std::vector<nasmc_state> states;
};

TEST(ClosedLoop, DisturbedPentagonEveryControllerFiniteAndWithinLimits) {
  const Scenario sc = nasmc::load_scenario(scenario_path("pentagon_disturbed"));
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    const auto type = static_cast<nasmc_controller_type>(t);
    const Metrics m = run(sc, type);
    EXPECT_EQ(m.nonfinite_outputs, 0) << nasmc_controller_type_name(type);
    EXPECT_EQ(m.limit_violations, 0) << nasmc_controller_type_name(type);
    EXPECT_EQ(m.steps, 1500) << nasmc_controller_type_name(type);
    EXPECT_TRUE(std::isfinite(m.rms_position_error_m));
  }
}

TEST(ClosedLoop, DisturbedPentagonNasmcMeetsItsBoundAndBeatsSmc) {
  const Scenario sc = nasmc::load_scenario(scenario_path("pentagon_disturbed"));
  const Metrics nasmc = run(sc, NASMC_NASMC);
  const Metrics smc = run(sc, NASMC_SMC);
  EXPECT_LT(nasmc.rms_position_error_after_settle_m, kDisturbedPentagonBoundM);
  // The paper's observation: after 50 s learning puts the NA-SMC ahead of
  // the same law with adaptation off (a least squares gain of ~0 and no
  // W_delta step: the initial weights and g_hat stay).
  nasmc_settings off = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  off.rls_initial_covariance = 1e-9;
  off.rls_max_trace = 1e-8;
  off.rls_forgetting = 1.0;
  off.gamma_delta = 0.0;
  const Metrics frozen = nasmc::run_closed_loop(sc, off, nullptr);
  EXPECT_LT(nasmc.rms_position_error_after_settle_m,
            0.5 * frozen.rms_position_error_after_settle_m);
  // smc is the law with the nominal robot's f and g (a prior model the
  // NA-SMC does without): learning reaches it.
  EXPECT_LT(nasmc.rms_position_error_after_settle_m, 1.1 * smc.rms_position_error_after_settle_m);
}

// The tracking comparison of bench/tracking: on every shipped scenario
// the NA-SMC stays within 1.25x of the oracle (the same law knowing f and
// g; bench/results/tracking.md has the measured ratios) and within 1.5x of
// the best of pid, kinematic and adaptive. smc is held to 3x: its nominal
// robot (p2_with_computer, theta1 0.30 s) is slower than three of the
// identified ones (0.20-0.26 s), so it asks for more than its own law
// means, and with the corner preview that lead pays at the corners
// (measured 1.5-2.7x ahead, at 1.2-2.1 mm). Given the scenario's robot as
// its nominal one, smc is the oracle again: within 1.1x of the NA-SMC.
TEST(ClosedLoop, EveryScenarioNasmcNearTheOracleAndThePeers) {
  glob_t g;
  ASSERT_EQ(glob((nasmc::default_config_dir() + "/scenarios/*.yaml").c_str(), 0, nullptr, &g), 0);
  ASSERT_GE(g.gl_pathc, 8u);
  for (std::size_t i = 0; i < g.gl_pathc; ++i) {
    const Scenario sc = nasmc::load_scenario(g.gl_pathv[i]);
    const double nasmc = run(sc, NASMC_NASMC).rms_position_error_after_settle_m;
    const double oracle = run(sc, NASMC_ORACLE).rms_position_error_after_settle_m;
    EXPECT_LT(nasmc, 1.25 * oracle) << sc.name;
    double best_other = 1e9;
    for (auto type : {NASMC_PID, NASMC_KINEMATIC, NASMC_ADAPTIVE})
      best_other = std::min(best_other, run(sc, type).rms_position_error_after_settle_m);
    EXPECT_LT(nasmc, 1.5 * best_other) << sc.name;
    const double smc = run(sc, NASMC_SMC).rms_position_error_after_settle_m;
    EXPECT_LT(nasmc, 3.0 * smc) << sc.name;
    if (nasmc > 1.5 * smc) {
      nasmc_settings told = nasmc::settings_for_scenario(sc, "", NASMC_SMC);
      EXPECT_GT(told.nominal_theta.theta[0], sc.plant.theta.theta[0]) << sc.name;
      told.nominal_theta = sc.plant.theta;
      const double smc_told =
          nasmc::run_closed_loop(sc, told, nullptr).rms_position_error_after_settle_m;
      std::printf("[ measured ] %s: NA-SMC %.2f mm, smc %.2f mm, smc told the robot %.2f mm\n",
                  sc.name.c_str(), 1e3 * nasmc, 1e3 * smc, 1e3 * smc_told);
      EXPECT_LT(nasmc, 1.1 * smc_told) << sc.name;
    }
  }
  globfree(&g);
}

// The firmware-like scenarios (config/scenarios/firmware: limits of
// 0.3-0.5 m/s^2, delays of 1-2, told and not told): no limit cycle, and the
// NA-SMC within 1.6x of the oracle and of the best of smc, pid and
// adaptive. The kinematic controller (x_ref as the command) is held to 3x:
// on amrisim_p3dx, whose robot follows its firmware within a packet, it is
// 2.5x ahead with the corner preview (2.3 mm against 5.8), and the oracle
// is where the NA-SMC is, so the sliding law itself, not learning, is
// slower there.
TEST(ClosedLoop, FirmwareScenariosHoldThePath) {
  glob_t g;
  ASSERT_EQ(
      glob((nasmc::default_config_dir() + "/scenarios/firmware/*.yaml").c_str(), 0, nullptr, &g),
      0);
  ASSERT_GE(g.gl_pathc, 6u);
  for (std::size_t i = 0; i < g.gl_pathc; ++i) {
    const Scenario sc = nasmc::load_scenario(g.gl_pathv[i]);
    const Metrics m = run(sc, NASMC_NASMC);
    EXPECT_EQ(m.nonfinite_outputs, 0) << sc.name;
    EXPECT_EQ(m.limit_violations, 0) << sc.name;
    EXPECT_GE(m.share_within_20mm_after_settle, 0.4) << sc.name;
    const double oracle = run(sc, NASMC_ORACLE).rms_position_error_after_settle_m;
    EXPECT_LT(m.rms_position_error_after_settle_m, 1.6 * oracle) << sc.name;
    // circle_slow_untold has no noise: pid holds it to 1e-14 m and the
    // NA-SMC to 0.03 mm, where a ratio says nothing; below 0.1 mm the best
    // peer counts as 0.1 mm
    double best_peer = 1e9;
    for (auto type : {NASMC_SMC, NASMC_PID, NASMC_ADAPTIVE})
      best_peer = std::min(best_peer, run(sc, type).rms_position_error_after_settle_m);
    EXPECT_LT(m.rms_position_error_after_settle_m, 1.6 * std::max(best_peer, 1e-4)) << sc.name;
    const double kinematic = run(sc, NASMC_KINEMATIC).rms_position_error_after_settle_m;
    EXPECT_LT(m.rms_position_error_after_settle_m, 3.0 * kinematic) << sc.name;
  }
  globfree(&g);
}

// Corner blending on the square whose sharp corners were the matrix's
// worst without the corner preview (NA-SMC/oracle 1.48): the same square
// blended at 0.12 m/s^2, its error still against the sharp path. Measured:
// NA-SMC 34.5 mm sharp without the preview, 18.3 mm blended (the oracle
// 18.2 mm); held here to 0.7x and to 1.25x the oracle. With the preview
// (the default) the sharp square is at 6.3 mm: nearer than this slow
// blend's own cut, which is a floor.
TEST(ClosedLoop, BlendedCornersHalveTheSquaresErrorWithoutThePreview) {
  const std::string dir = nasmc::default_config_dir() + "/scenarios/firmware/";
  const Scenario sharp = nasmc::load_scenario(dir + "square_firmware_untold.yaml");
  const Scenario blended = nasmc::load_scenario(dir + "square_firmware_untold_blended.yaml");
  ASSERT_EQ(sharp.trajectory.corner_accel, 0.0);
  ASSERT_GT(blended.trajectory.corner_accel, 0.0);
  nasmc_settings no_preview = nasmc::settings_for_scenario(sharp, "", NASMC_NASMC);
  no_preview.kinematic_preview_gain = 0.0;
  const double a =
      nasmc::run_closed_loop(sharp, no_preview, nullptr).rms_position_error_after_settle_m;
  const double with_preview = run(sharp, NASMC_NASMC).rms_position_error_after_settle_m;
  const Metrics b = run(blended, NASMC_NASMC);
  const double oracle = run(blended, NASMC_ORACLE).rms_position_error_after_settle_m;
  std::printf(
      "[ measured ] square not told: NA-SMC %.1f mm sharp without the preview, %.1f mm with it, "
      "%.1f mm blended (oracle %.1f)\n",
      1e3 * a, 1e3 * with_preview, 1e3 * b.rms_position_error_after_settle_m, 1e3 * oracle);
  EXPECT_LT(b.rms_position_error_after_settle_m, 0.7 * a);
  EXPECT_LT(with_preview, b.rms_position_error_after_settle_m);
  EXPECT_LT(b.rms_position_error_after_settle_m, 1.25 * oracle);
  // the cut is the floor: no controller is closer to the sharp corner than
  // Delta^2 / (8 corner_accel) there, Delta = 2 V sin 45 deg
  const double jump = 2 * 0.2 * std::sin(M_PI / 4);
  EXPECT_GE(b.max_position_error_after_settle_m,
            0.9 * jump * jump / (8 * blended.trajectory.corner_accel));
}

// The corner preview (kinematic.preview_gain, 0.5 by default). On smooth
// paths the reference never changes its velocity faster than the limit
// allows, so L stays 0 and every command is the same as without it. On the
// firmware pentagon (0.3 m/s^2, 2 samples of delay) the turn starts before
// the corner: measured 23.3 -> 8.6 mm; held here to half. L never reads
// beyond the samples given and falls by at most one a sample.
TEST(ClosedLoop, CornerPreviewLeavesSmoothPathsAloneAndEasesCorners) {
  for (const char* name : {"circle", "lemniscate"}) {
    const Scenario sc = nasmc::load_scenario(scenario_path(name));
    nasmc_settings off = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
    nasmc_settings on = off;
    off.kinematic_preview_gain = 0.0;
    on.kinematic_preview_gain = 0.5;
    Recorder a, b;
    nasmc::run_closed_loop(sc, off, &a);
    nasmc::run_closed_loop(sc, on, &b);
    ASSERT_EQ(a.records.size(), b.records.size()) << name;
    for (std::size_t k = 0; k < a.records.size(); ++k) {
      ASSERT_EQ(b.states[k].preview_steps, 0) << name << " step " << k;
      ASSERT_EQ(a.records[k].output.u[0], b.records[k].output.u[0]) << name << " step " << k;
      ASSERT_EQ(a.records[k].output.u[1], b.records[k].output.u[1]) << name << " step " << k;
    }
  }
  const Scenario sc = nasmc::load_scenario(nasmc::default_config_dir() +
                                           "/scenarios/firmware/pentagon_firmware_p3dx.yaml");
  nasmc_settings off = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  nasmc_settings on = off;
  off.kinematic_preview_gain = 0.0;
  on.kinematic_preview_gain = 0.5;
  Recorder rec;
  const Metrics without = nasmc::run_closed_loop(sc, off, nullptr);
  const Metrics with = nasmc::run_closed_loop(sc, on, &rec);
  EXPECT_LT(with.rms_position_error_after_settle_m,
            0.5 * without.rms_position_error_after_settle_m);
  EXPECT_EQ(with.nonfinite_outputs, 0);
  EXPECT_EQ(with.limit_violations, 0);
  int most = 0, previous = 0;
  for (const nasmc_state& st : rec.states) {
    const int d = st.fw.delay;
    EXPECT_GE(st.preview_steps, 0);
    EXPECT_LE(st.preview_steps, NASMC_REF_SAMPLES - 3 - d);  // the run gives every sample
    EXPECT_GE(st.preview_steps, previous - 1);
    previous = st.preview_steps;
    most = std::max(most, st.preview_steps);
  }
  EXPECT_GT(most, 0);  // it acted
}

// The least squares fit's change detector (adaptation.rls_change_threshold)
// on robots that do not change: the shipped scenarios without a load
// change, noise, slip, a delay and firmware limits included. It fires on a
// handful of samples at most: the noise-free nominal pentagon's corners
// (4 of 1500), one of the pentagon with odometry noise, the first seconds
// of an untold limit (2). Both channels are judged (the default).
TEST(ClosedLoop, NoModelChangeIsSeenOnARobotThatDoesNotChange) {
  for (const char* name : {"pentagon_nominal", "circle", "lemniscate", "pentagon_odometry_noise",
                           "pentagon_strong_slip", "square_waypoints", "pentagon_delay",
                           "firmware/pentagon_firmware_p3dx", "firmware/circle_slow_untold",
                           "firmware/waypoints_firmware"}) {
    const Scenario sc = nasmc::load_scenario(scenario_path(name));
    ASSERT_EQ(sc.plant.load_change_count, 0) << name;
    Recorder rec;
    run(sc, NASMC_NASMC, &rec);
    long changed = 0, changed_after_settle = 0;
    for (const auto& r : rec.records) {
      if (!(r.output.status & NASMC_STATUS_MODEL_CHANGED)) continue;
      ++changed;
      changed_after_settle += r.time >= sc.settle_time;
    }
    std::printf("[ measured ] %s: model_changed in %ld samples, %ld after the settle time\n", name,
                changed, changed_after_settle);
    EXPECT_LE(changed, 10) << name;
  }
}

TEST(ClosedLoop, RunsRepeatExactlyForTheSameSeed) {
  const Scenario sc = nasmc::load_scenario(scenario_path("pentagon_disturbed"));
  const Metrics a = run(sc, NASMC_NASMC);
  const Metrics b = run(sc, NASMC_NASMC);
  EXPECT_EQ(a.rms_position_error_m, b.rms_position_error_m);
  EXPECT_EQ(a.control_total_variation, b.control_total_variation);
}

TEST(ClosedLoop, WeightsStayInTheProjectionSetUnderPersistentDisturbance) {
  Scenario sc = nasmc::load_scenario(scenario_path("pentagon_disturbed"));
  sc.duration = 1500.0;  // 15000 steps, ten load-free laps after the change
  sc.plant.speed_noise_std[0] = 0.01;
  sc.plant.speed_noise_std[1] = 0.03;
  const nasmc_settings s = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  struct Check : nasmc::StepObserver {
    explicit Check(const nasmc_settings& s) : s(s) {}
    void on_step(const nasmc::StepRecord& r) override {
      const nasmc_state& st = r.controller->state;
      for (int i = 0; i < 2; ++i) {
        double nf = 0, nd = 0;
        for (int j = 0; j < NASMC_NEURONS; ++j) {
          nf += st.w_f[i][j] * st.w_f[i][j];
          nd += st.w_delta[i][j] * st.w_delta[i][j];
        }
        worst_f = std::max(worst_f, std::sqrt(nf));
        worst_d = std::max(worst_d, std::sqrt(nd));
        g_low = std::min(g_low, st.w_g[i]);
        g_high = std::max(g_high, st.w_g[i]);
      }
    }
    nasmc_settings s;
    double worst_f = 0, worst_d = 0, g_low = 1e9, g_high = -1e9;
  } check(s);
  const Metrics m = nasmc::run_closed_loop(sc, s, &check);
  EXPECT_EQ(m.nonfinite_outputs, 0);
  EXPECT_LE(check.worst_f, s.bound_f + 1e-12);
  EXPECT_LE(check.worst_d, s.bound_delta + 1e-12);
  EXPECT_GE(check.g_low, s.g_min);
  EXPECT_LE(check.g_high, s.g_max);
  // Still tracking after all that noise.
  EXPECT_LT(m.rms_position_error_after_settle_m, 0.05);
}

TEST(ClosedLoop, NominalCircleSurfaceGoesToZeroAndLyapunovDecreases) {
  Scenario sc = nasmc::load_scenario(scenario_path("circle"));
  sc.plant.theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  for (double& v : sc.plant.odometry_noise_std) v = 0.0;
  sc.duration = 200.0;
  const nasmc_settings s = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  Recorder rec;
  nasmc::run_closed_loop(sc, s, &rec);
  const std::size_t n = rec.records.size();
  ASSERT_EQ(n, 2000u);

  double s_start = 0, s_late = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double mag =
        std::max(std::fabs(rec.records[k].output.s[0]), std::fabs(rec.records[k].output.s[1]));
    if (k < 30) s_start = std::max(s_start, mag);
    if (k >= n - 200) s_late = std::max(s_late, mag);
  }
  // With sign(S), discrete sliding ends in a quasi-sliding band: the
  // switching terms eta T0 and alpha_0 set its width.
  const double band = s.eta[0] * s.t0 + s.robust_alpha0;
  EXPECT_GT(s_start, 0.1);
  EXPECT_LT(s_late, band);
  EXPECT_LT(s_late, 0.01 * s_start);

  // (31) with the final weights standing in for W*: evaluated on 10 s
  // windows (the law decreases L on average; single steps may tie).
  const nasmc_state& w_star = rec.states.back();
  auto lyapunov = [&](std::size_t k) {
    const nasmc_state& w = rec.states[k - 1];  // W~(k-1) in (31)
    double l = 0;
    for (int i = 0; i < 2; ++i) {
      const double si = rec.records[k].output.s[i];
      double wf = 0, wd = 0;
      for (int j = 0; j < NASMC_NEURONS; ++j) {
        wf += std::pow(w_star.w_f[i][j] - w.w_f[i][j], 2);
        wd += std::pow(w_star.w_delta[i][j] - w.w_delta[i][j], 2);
      }
      const double wg = std::pow(w_star.w_g[i] - w.w_g[i], 2);
      l += 0.5 * (si * si + wf / s.gamma_f + wg / s.gamma_g + wd / s.gamma_delta);
    }
    return l;
  };
  std::vector<double> window_mean;
  for (std::size_t start = 200; start + 100 <= n; start += 100) {
    double sum = 0;
    for (std::size_t k = start; k < start + 100; ++k) sum += lyapunov(k);
    window_mean.push_back(sum / 100);
  }
  for (std::size_t i = 1; i < window_mean.size(); ++i)
    EXPECT_LE(window_mean[i], window_mean[i - 1] * (1 + 1e-9) + 1e-12) << "window " << i;
  EXPECT_LT(window_mean.back(), 0.1 * window_mean.front());
}

TEST(ClosedLoop, NominalCircleBoundaryLayerTakesSurfaceToZero) {
  Scenario sc = nasmc::load_scenario(scenario_path("circle"));
  sc.plant.theta = *nasmc_robot_theta(NASMC_ROBOT_P2_WITH_COMPUTER);
  for (double& v : sc.plant.odometry_noise_std) v = 0.0;
  sc.duration = 200.0;
  nasmc_settings s = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  s.boundary_layer[0] = s.boundary_layer[1] = 0.01;
  // The leakage trades exact convergence for bounded weights: it holds S
  // near 2.5e-3 here. Without it S goes to zero.
  s.leakage = 0.0;
  Recorder rec;
  nasmc::run_closed_loop(sc, s, &rec);
  double s_late = 0;
  for (std::size_t k = rec.records.size() - 200; k < rec.records.size(); ++k)
    s_late = std::max(
        {s_late, std::fabs(rec.records[k].output.s[0]), std::fabs(rec.records[k].output.s[1])});
  // No switching left inside the layer: S settles far below the band.
  EXPECT_LT(s_late, 1e-4);
}

}  // namespace
