// test_controller_validation.cpp - nasmc_controller_init and
// nasmc_settings_validate refuse bad settings and name them; type names,
// NULL arguments, the PI's IMC tuning.
#include <gtest/gtest.h>

#include <cmath>

#include <cstring>
#include <initializer_list>

#include "controller_test_support.hpp"

namespace {

using namespace nasmc_test;

bool message_names(const char* msg, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (std::strstr(msg, n) != nullptr) return true;
  }
  return false;
}

void expect_refused(const nasmc_settings& s, std::initializer_list<const char*> names,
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

// design_sample_time is range-checked like sample_time, and g_min as it
// is applied at the sample time (g_min t0 / design_sample_time) must stay
// below g_max and g_init: at 2 s the default g_min 0.05 becomes 1.0.
TEST(ControllerInit, RefusesBadDesignSampleTimeAndAScaledGMinAboveGMax) {
  const nasmc_settings good = default_settings(NASMC_NASMC);
  for (double td : {0.0, -0.1, kNaN, kInf, 11.0}) {
    nasmc_settings s = good;
    s.design_sample_time = td;
    expect_refused(s, {"design_sample_time"}, "design_sample_time");
  }
  nasmc_settings s = good;
  s.t0 = 2.0;
  s.kinematic.t0 = 2.0;
  s.alpha[0] = s.alpha[1] = 0.4;  // alpha T0 <= 1
  s.lambda[0] = s.lambda[1] = 0.1;
  s.adaptive_k[0] = s.adaptive_k[1] = 0.4;
  expect_refused(s, {"g_min"}, "g_min at 2 s");
  s.design_sample_time = 2.0;  // the values as written
  nasmc_error_info info;
  EXPECT_EQ(nasmc_settings_validate(&s, &info), NASMC_OK) << info.message;
  EXPECT_DOUBLE_EQ(nasmc_settings_g_min(&s), s.g_min);
  s.t0 = s.kinematic.t0 = 0.05;
  EXPECT_DOUBLE_EQ(nasmc_settings_g_min(&s), s.g_min * 0.05 / 2.0);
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
  s.kinematic_preview_gain = -0.1;
  expect_refused(s, {"preview_gain"}, "preview gain < 0");
  s = good;
  s.kinematic_preview_gain = 2.5;  // controller.h: in [0, 2]
  expect_refused(s, {"preview_gain"}, "preview gain > 2");
  s = good;
  s.kinematic_preview_gain = std::nan("");
  expect_refused(s, {"preview_gain"}, "preview gain NaN");
  s = good;
  s.kinematic_swing_backoff = 0.0;  // controller.h: in (0, 1]
  expect_refused(s, {"swing_backoff"}, "swing backoff 0");
  s = good;
  s.kinematic_swing_backoff = 1.2;
  expect_refused(s, {"swing_backoff"}, "swing backoff > 1");
  s = good;
  s.kinematic_swing_floor = std::nan("");
  expect_refused(s, {"swing_floor"}, "swing floor NaN");
  s = good;
  s.kinematic_swing_floor = 0.0;
  expect_refused(s, {"swing_floor"}, "swing floor 0");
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
  for (double th : {0.5, -1.0, kNaN, 2e3}) {
    s = good;
    s.rls_change_threshold[1] = th;
    expect_refused(s, {"rls_change_threshold[1]"}, "change threshold");
  }
  for (double cov : {0.0, kInf, 2e3}) {
    s = good;
    s.rls_change_covariance = cov;
    expect_refused(s, {"rls_change_covariance"}, "change covariance");
  }
  for (double d : {-1.0, NASMC_MAX_DELAY_STEPS + 1.0, kNaN}) {
    s = good;
    s.rls_change_max_delay = d;
    expect_refused(s, {"rls_change_max_delay"}, "change max delay");
  }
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

}  // namespace
