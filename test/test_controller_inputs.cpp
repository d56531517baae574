// test_controller_inputs.cpp - what the step does with the input it is
// given: non-finite or implausible samples rejected without touching the
// state, frozen adaptation, a restart after a stop, clipped channels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "controller_test_support.hpp"

namespace {

using namespace nasmc_test;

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
  loop.run(
      20, [](long, nasmc_input& in) { in.freeze_adaptation = 1; },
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
