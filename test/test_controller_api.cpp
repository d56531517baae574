// The controller's life cycle around the step: settings changed without a
// reset, weights given from outside, the oracle's model, the input of a
// step, NULL arguments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace {

// A controller of the default settings after `steps` samples on the
// default robot and pentagon: a learned state to keep or lose.
nasmc_controller started_controller(nasmc_controller_type type, int steps) {
  nasmc_plant_settings ps;
  nasmc_plant_settings_default(&ps);
  nasmc_plant plant;
  EXPECT_EQ(nasmc_plant_init(&plant, &ps, nullptr, 0), 0);
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  nasmc_settings s;
  nasmc_settings_default(&s);
  s.type = type;
  nasmc_controller c;
  EXPECT_EQ(nasmc_controller_init(&c, &s, nullptr), NASMC_OK);
  for (int k = 0; k < steps; ++k) {
    nasmc_odometry o;
    nasmc_plant_measure(&plant, &o);
    nasmc_input in;
    nasmc_input_fill(&in, o.pose, o.speed, &t, k * s.t0, s.t0);
    nasmc_output out;
    nasmc_controller_step(&c, &in, &out);
    nasmc_plant_step(&plant, out.u);
  }
  return c;
}

TEST(ControllerUpdateSettings, KeepsTheLearnedState) {
  nasmc_controller c = started_controller(NASMC_NASMC, 300);
  const nasmc_state learned = c.state;
  nasmc_settings s = c.settings;
  s.lambda[0] *= 0.5;
  s.rls_forgetting = 0.99;
  nasmc_error_info info;
  ASSERT_EQ(nasmc_controller_update_settings(&c, &s, &info), NASMC_OK) << info.message;
  EXPECT_EQ(std::memcmp(&c.state, &learned, sizeof learned), 0);
  EXPECT_EQ(c.settings.lambda[0], s.lambda[0]);
  // the derived constants follow the settings
  EXPECT_EQ(c.cache.rho[0], s.lambda[0] * s.t0 - 1.0);
  EXPECT_EQ(c.cache.inv_forgetting, 1.0 / 0.99);
}

TEST(ControllerUpdateSettings, RefusesAnInvalidSetAndKeepsTheOldOne) {
  nasmc_controller c = started_controller(NASMC_NASMC, 50);
  const nasmc_controller before = c;
  nasmc_settings s = c.settings;
  s.alpha[1] = 2.0 / s.t0;  // alpha T0 > 1
  nasmc_error_info info;
  EXPECT_EQ(nasmc_controller_update_settings(&c, &s, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_NE(std::string(info.message).find("sliding.alpha[1]"), std::string::npos) << info.message;
  EXPECT_EQ(std::memcmp(&c, &before, sizeof c), 0);
  s = c.settings;
  s.type = NASMC_SMC;
  EXPECT_EQ(nasmc_controller_update_settings(&c, &s, &info), NASMC_ERR_INVALID_SETTING);
  s = c.settings;
  s.t0 = 0.05;
  EXPECT_EQ(nasmc_controller_update_settings(&c, &s, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_EQ(nasmc_controller_update_settings(nullptr, &s, &info), NASMC_ERR_NULL);
  EXPECT_EQ(nasmc_controller_update_settings(&c, nullptr, &info), NASMC_ERR_NULL);
}

TEST(ControllerUpdateSettings, NewLimitsRestartTheObservedLimit) {
  nasmc_controller c = started_controller(NASMC_NASMC, 50);
  nasmc_settings s = c.settings;
  c.state.fw.accel_limit[0] = 0.5 * s.max_accel[0];  // as if observed
  s.max_accel[0] *= 0.8;
  ASSERT_EQ(nasmc_controller_update_settings(&c, &s, nullptr), NASMC_OK);
  EXPECT_EQ(c.state.fw.accel_limit[0], s.max_accel[0]);
  // unchanged limits: what was observed stays
  c.state.fw.accel_limit[0] = 0.5 * s.max_accel[0];
  s.eta[0] *= 2.0;
  ASSERT_EQ(nasmc_controller_update_settings(&c, &s, nullptr), NASMC_OK);
  EXPECT_EQ(c.state.fw.accel_limit[0], 0.5 * s.max_accel[0]);
}

TEST(ControllerUpdateSettings, WeightsFollowShrunkBounds) {
  nasmc_controller c = started_controller(NASMC_NASMC, 50);
  nasmc_settings s = c.settings;
  for (int j = 0; j < NASMC_NEURONS; ++j) c.state.w_f[0][j] = 1.0;
  c.state.w_g[1] = s.g_max;
  s.bound_f = 0.5;
  s.g_max = 0.5 * (s.g_min + s.g_max);
  s.g_init[0] = s.g_init[1] = s.g_max;
  ASSERT_EQ(nasmc_controller_update_settings(&c, &s, nullptr), NASMC_OK);
  double norm2 = 0;
  for (int j = 0; j < NASMC_NEURONS; ++j) norm2 += c.state.w_f[0][j] * c.state.w_f[0][j];
  EXPECT_NEAR(std::sqrt(norm2), 0.5, 1e-12);
  EXPECT_EQ(c.state.w_g[1], s.g_max);
}

struct WeightSet {
  double w_f[2][NASMC_NEURONS] = {{0.1, -0.2, 0.3, 0, 0}, {0, 0.05, 0, 0, -0.1}};
  double w_g[2] = {0.5, 0.4};
  double w_delta[2][NASMC_NEURONS] = {{0.01, 0, 0, 0, 0}, {0, 0, 0, 0, 0.02}};
};

nasmc_error set(nasmc_controller* c, const WeightSet& w, nasmc_error_info* info,
                int neurons = NASMC_NEURONS) {
  return nasmc_controller_set_weights(c, neurons, &w.w_f[0][0], w.w_g, &w.w_delta[0][0], info);
}

TEST(ControllerSetWeights, TakesValidWeights) {
  nasmc_controller c = started_controller(NASMC_NASMC, 0);
  const WeightSet w;
  nasmc_error_info info;
  ASSERT_EQ(set(&c, w, &info), NASMC_OK) << info.message;
  EXPECT_EQ(std::memcmp(c.state.w_f, w.w_f, sizeof w.w_f), 0);
  EXPECT_EQ(std::memcmp(c.state.w_g, w.w_g, sizeof w.w_g), 0);
  EXPECT_EQ(std::memcmp(c.state.w_delta, w.w_delta, sizeof w.w_delta), 0);
}

TEST(ControllerSetWeights, RefusesWhatTheSettingsExclude) {
  nasmc_controller c = started_controller(NASMC_NASMC, 0);
  const nasmc_state before = c.state;
  nasmc_error_info info;
  auto refused = [&](const WeightSet& w, const char* words, int neurons = NASMC_NEURONS) {
    EXPECT_EQ(set(&c, w, &info, neurons), NASMC_ERR_INVALID_SETTING) << words;
    EXPECT_NE(std::string(info.message).find(words), std::string::npos) << info.message;
    EXPECT_EQ(std::memcmp(&c.state, &before, sizeof before), 0) << words;
  };
  refused(WeightSet(), "neurons", NASMC_NEURONS + 2);
  WeightSet g;
  g.w_g[1] = 1.01 * c.settings.g_max;
  refused(g, "g_hat outside [g_min, g_max]");
  WeightSet f;
  f.w_f[1][2] = 1.5 * c.settings.bound_f;
  refused(f, "outside the projection bound");
  WeightSet d;
  d.w_delta[0][4] = 1.5 * c.settings.bound_delta;
  refused(d, "W_delta row 0");
  WeightSet nan;
  nan.w_f[0][0] = std::nan("");
  refused(nan, "not finite");
  const WeightSet w;
  EXPECT_EQ(
      nasmc_controller_set_weights(&c, NASMC_NEURONS, nullptr, w.w_g, &w.w_delta[0][0], &info),
      NASMC_ERR_NULL);
}

TEST(ControllerSetOracleTheta, RefusesAModelValidationWouldRefuse) {
  nasmc_controller c = started_controller(NASMC_ORACLE, 0);
  const nasmc_theta before = c.settings.oracle_theta;
  nasmc_theta bad = before;
  bad.theta[0] = 0.0;  // th1 is a time constant
  nasmc_error_info info;
  EXPECT_EQ(nasmc_controller_set_oracle_theta(&c, &bad, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_NE(std::string(info.message).find("oracle.theta"), std::string::npos);
  bad = before;
  bad.theta[4] = std::nan("");
  EXPECT_EQ(nasmc_controller_set_oracle_theta(&c, &bad, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_EQ(std::memcmp(&c.settings.oracle_theta, &before, sizeof before), 0);
  EXPECT_EQ(nasmc_controller_set_oracle_theta(&c, nullptr, &info), NASMC_ERR_NULL);
  nasmc_theta heavier = before;
  heavier.theta[0] *= 1.5;
  EXPECT_EQ(nasmc_controller_set_oracle_theta(&c, &heavier, &info), NASMC_OK);
  EXPECT_EQ(c.settings.oracle_theta.theta[0], heavier.theta[0]);
}

TEST(ControllerInput, FillTakesTheReferenceOnItsClock) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  const double pose[3] = {1, 2, 0.3}, speed[2] = {0.2, -0.1};
  nasmc_input in;
  std::memset(&in, 0x5a, sizeof in);
  nasmc_input_fill(&in, pose, speed, &t, 4.0, 0.05);
  EXPECT_EQ(std::memcmp(in.pose, pose, sizeof pose), 0);
  EXPECT_EQ(std::memcmp(in.speed, speed, sizeof speed), 0);
  EXPECT_EQ(in.ref_count, NASMC_REF_SAMPLES);
  EXPECT_EQ(in.freeze_adaptation, 0);
  for (int j = 0; j < NASMC_REF_SAMPLES; ++j) {
    double r[2];
    nasmc_trajectory_eval(&t, 4.0 + j * 0.05, r);
    EXPECT_EQ(in.ref[j][0], r[0]) << j;
    EXPECT_EQ(in.ref[j][1], r[1]) << j;
  }
}

TEST(ControllerStep, NullArgumentsAreAStopNotACrash) {
  nasmc_controller c = started_controller(NASMC_NASMC, 10);
  const nasmc_state before = c.state;
  nasmc_output out;
  std::memset(&out, 0x5a, sizeof out);
  nasmc_controller_step(&c, nullptr, &out);
  EXPECT_EQ(out.status, static_cast<unsigned>(NASMC_STATUS_INPUT_REJECTED));
  EXPECT_EQ(out.u[0], 0.0);
  EXPECT_EQ(out.u[1], 0.0);
  EXPECT_EQ(std::memcmp(&c.state, &before, sizeof before), 0);
  nasmc_input in{};
  nasmc_controller_step(nullptr, &in, &out);
  EXPECT_EQ(out.status, static_cast<unsigned>(NASMC_STATUS_INPUT_REJECTED));
  nasmc_controller_step(&c, &in, nullptr);  // nowhere to write: nothing done
  EXPECT_EQ(std::memcmp(&c.state, &before, sizeof before), 0);
}

TEST(ControllerStatus, EveryBitHasAName) {
  for (int i = 0; i < NASMC_STATUS_BIT_COUNT; ++i)
    ASSERT_NE(nasmc_status_bit_name(i), nullptr) << i;
  EXPECT_EQ(nasmc_status_bit_name(NASMC_STATUS_BIT_COUNT), nullptr);
  EXPECT_EQ(nasmc_status_bit_name(-1), nullptr);
  EXPECT_STREQ(nasmc_status_bit_name(7), "output_guarded");
  EXPECT_EQ(1u << 7, static_cast<unsigned>(NASMC_STATUS_OUTPUT_GUARDED));
  EXPECT_EQ(1u << (NASMC_STATUS_BIT_COUNT - 1),
            static_cast<unsigned>(NASMC_STATUS_POSE_LOOP_BACKED_OFF));
}

}  // namespace
