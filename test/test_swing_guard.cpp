// The swing guard (kinematic.swing_backoff, src/core/swing_guard.c): a
// pose loop faster than the robot can follow swings x_ref between its
// speed limits; the guard backs the kinematic gains off. It must end such
// a limit cycle, leave a converging approach and every shipped scenario
// alone, and start again when the limits change.
#include <gtest/gtest.h>

#include <glob.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "nasmc/config.hpp"
#include "nasmc/sweep.hpp"

namespace {

using nasmc::SweepMode;

// What a run did with the guard: the smallest factor, when it first acted,
// and whether the status bit followed the factor at every step.
struct GuardWatch : nasmc::StepObserver {
  double lowest_scale = 1.0;
  double first_backoff_time = -1.0;
  bool status_matches = true;
  void on_step(const nasmc::StepRecord& r) override {
    const double k = r.output.kinematic_scale;
    if (k < lowest_scale) lowest_scale = k;
    if (k < 1.0 && first_backoff_time < 0.0) first_backoff_time = r.time;
    const bool flagged = (r.output.status & NASMC_STATUS_POSE_LOOP_BACKED_OFF) != 0;
    if (flagged != (k < 1.0)) status_matches = false;
  }
};

// A circle at 0.45 m/s (seed 14, case 177 of the sweep, not told), its
// firmware's angular limit set to 1.0 rad/s^2: below the detector's floor
// of 1.5, so the limit in effect stays above the robot's. Without the
// guard the NA-SMC ran in a limit cycle at 682 mm while smc and the
// oracle held 2.4 mm.
nasmc::Scenario angular_limit_untold() {
  nasmc::Scenario sc = nasmc::sweep_scenario(nasmc::draw_sweep_case(14, 177), SweepMode::kNotTold);
  sc.plant.max_accel[1] = 1.0;
  return sc;
}

TEST(SwingGuard, EndsTheLimitCycleOfAnAngularLimitItWasNotTold) {
  const nasmc::Scenario sc = angular_limit_untold();
  nasmc_settings on = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  ASSERT_LT(on.kinematic_swing_backoff, 1.0) << "the guard is on by default";
  nasmc_settings off = on;
  off.kinematic_swing_backoff = 1.0;
  GuardWatch watch;
  const nasmc::Metrics guarded = nasmc::run_closed_loop(sc, on, &watch);
  const nasmc::Metrics unguarded = nasmc::run_closed_loop(sc, off, nullptr);
  const double smc = nasmc::run_sweep(sc, NASMC_SMC).metrics.rms_position_error_after_settle_m;
  std::printf(
      "[ measured ] angular firmware 1.0 rad/s^2 not told: NA-SMC %.1f mm (without the guard "
      "%.1f), smc %.1f; gains backed off to %.2f from %.1f s\n",
      1e3 * guarded.rms_position_error_after_settle_m,
      1e3 * unguarded.rms_position_error_after_settle_m, 1e3 * smc, watch.lowest_scale,
      watch.first_backoff_time);
  EXPECT_GT(unguarded.rms_position_error_after_settle_m, 0.3);  // the failure it answers
  EXPECT_LT(guarded.rms_position_error_after_settle_m, 0.02);
  EXPECT_LT(guarded.rms_position_error_after_settle_m, 1.5 * smc);
  EXPECT_GE(guarded.share_within_20mm_after_settle, 0.9);
  EXPECT_LT(watch.lowest_scale, 1.0);
  EXPECT_GE(watch.lowest_scale, on.kinematic_swing_floor);
  // not in the first 10 s (NASMC_SWING_WARMUP)
  EXPECT_GE(watch.first_backoff_time, NASMC_SWING_WARMUP);
  EXPECT_TRUE(watch.status_matches);
}

// The peers share the pose loop and so the guard: PID behind the same
// untold limit swings too, and is backed off likewise.
TEST(SwingGuard, ThePeersHaveItToo) {
  const nasmc::Scenario sc = angular_limit_untold();
  for (auto type : {NASMC_PID, NASMC_KINEMATIC}) {
    GuardWatch watch;
    nasmc::run_closed_loop(sc, nasmc::settings_for_scenario(sc, "", type), &watch);
    EXPECT_LT(watch.lowest_scale, 1.0) << nasmc_controller_type_name(type);
    EXPECT_TRUE(watch.status_matches) << nasmc_controller_type_name(type);
  }
}

// A start 0.25 m off a fast circle with 3 samples of delay and a firmware
// of 0.34 m/s^2 not told (seed 11, case 169): x_ref swings between its
// limits in the first seconds while the error shrinks. A guard without the
// warm-up and the shrinking test backs off there, and the NA-SMC then ends
// at 30 mm instead of 4.6.
TEST(SwingGuard, LeavesAConvergingApproachAlone) {
  const nasmc::Scenario sc =
      nasmc::sweep_scenario(nasmc::draw_sweep_case(11, 169), SweepMode::kNotTold);
  GuardWatch watch;
  const nasmc::Metrics m =
      nasmc::run_closed_loop(sc, nasmc::settings_for_scenario(sc, "", NASMC_NASMC), &watch);
  EXPECT_EQ(watch.lowest_scale, 1.0);
  EXPECT_LT(m.rms_position_error_after_settle_m, 0.01);
}

// Every scenario shipped in config/scenarios (firmware-like ones included):
// no controller of the comparison is ever backed off there.
TEST(SwingGuard, NeverActsOnTheShippedScenarios) {
  int checked = 0;
  for (const char* pattern : {"/scenarios/*.yaml", "/scenarios/firmware/*.yaml"}) {
    glob_t g;
    ASSERT_EQ(glob((nasmc::default_config_dir() + pattern).c_str(), 0, nullptr, &g), 0);
    for (std::size_t i = 0; i < g.gl_pathc; ++i) {
      const nasmc::Scenario sc = nasmc::load_scenario(g.gl_pathv[i]);
      for (auto type :
           {NASMC_NASMC, NASMC_SMC, NASMC_PID, NASMC_KINEMATIC, NASMC_ADAPTIVE, NASMC_ORACLE}) {
        GuardWatch watch;
        nasmc::run_closed_loop(sc, nasmc::settings_for_scenario(sc, "", type), &watch);
        EXPECT_EQ(watch.lowest_scale, 1.0) << sc.name << " " << nasmc_controller_type_name(type);
      }
      ++checked;
    }
    globfree(&g);
  }
  EXPECT_GE(checked, 20);
}

// New limits (the node read the driver's) or a reset start the guard
// again: its evidence was gathered against the old ones.
TEST(SwingGuard, NewLimitsAndAResetStartItAgain) {
  const nasmc::Scenario sc = angular_limit_untold();
  const nasmc_settings s = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  struct Grab : nasmc::StepObserver {
    nasmc_controller last;
    void on_step(const nasmc::StepRecord& r) override { last = *r.controller; }
  } grab;
  nasmc::run_closed_loop(sc, s, &grab);
  ASSERT_LT(grab.last.state.kinematic_scale, 1.0);
  nasmc_controller c = grab.last;
  const double same_speed[2] = {s.max_speed[0], s.max_speed[1]};
  const double told[2] = {s.max_accel[0], 1.0};
  ASSERT_EQ(nasmc_controller_set_limits(&c, same_speed, told, nullptr), NASMC_OK);
  EXPECT_EQ(c.state.kinematic_scale, 1.0);
  nasmc_controller d = grab.last;
  nasmc_controller_reset(&d);
  EXPECT_EQ(d.state.kinematic_scale, 1.0);
  // settings that change nothing of the guard or the limits keep it
  nasmc_controller e = grab.last;
  nasmc_settings same = e.settings;
  same.eta[0] *= 1.01;
  ASSERT_EQ(nasmc_controller_update_settings(&e, &same, nullptr), NASMC_OK);
  EXPECT_EQ(e.state.kinematic_scale, grab.last.state.kinematic_scale);
}

}  // namespace
