#include <gtest/gtest.h>

#include <diagnostic_msgs/DiagnosticStatus.h>

#include "nasmc/controller.h"
#include "node_diagnostics.hpp"

namespace nasmc_node {
namespace {

using diagnostic_msgs::DiagnosticStatus;
using diagnostic_updater::DiagnosticStatusWrapper;

TEST(NodeDiagnostics, SaturationWindowKeepsTheLastSteps) {
  SaturationWindow w(4);
  EXPECT_EQ(0.0, w.share());
  w.add(true);
  w.add(false);
  EXPECT_DOUBLE_EQ(0.5, w.share());
  for (int k = 0; k < 4; ++k) w.add(true);
  EXPECT_DOUBLE_EQ(1.0, w.share());
  EXPECT_EQ(4u, w.size());
  for (int k = 0; k < 3; ++k) w.add(false);
  EXPECT_DOUBLE_EQ(0.25, w.share());
  w.clear();
  EXPECT_EQ(0u, w.size());
}

TEST(NodeDiagnostics, SaturationLevels) {
  DiagnosticThresholds t;
  const int saturated[3] = {4, 6, 10};
  const unsigned char expected[3] = {DiagnosticStatus::OK, DiagnosticStatus::WARN,
                                     DiagnosticStatus::ERROR};
  for (int c = 0; c < 3; ++c) {
    SaturationWindow w(10);
    for (int k = 0; k < 10; ++k) w.add(k < saturated[c]);
    DiagnosticStatusWrapper stat;
    saturation_status(w, t, &stat);
    EXPECT_EQ(expected[c], stat.level) << stat.message;
  }
}

TEST(NodeDiagnostics, TrackingLevels) {
  DiagnosticThresholds t;
  TrackingSnapshot s;
  s.running = true;
  s.have_step = true;
  s.position_error = 0.1;
  DiagnosticStatusWrapper ok, warn, stopped, jumped;
  tracking_status(s, t, &ok);
  EXPECT_EQ(DiagnosticStatus::OK, ok.level);
  s.position_error = 0.3;
  tracking_status(s, t, &warn);
  EXPECT_EQ(DiagnosticStatus::WARN, warn.level);
  s.running = false;
  s.supervisor_stopped = true;
  s.stop_reason = "because";
  tracking_status(s, t, &stopped);
  EXPECT_EQ(DiagnosticStatus::ERROR, stopped.level);
  EXPECT_NE(std::string::npos, stopped.message.find("because"));
  s.supervisor_stopped = false;
  s.jump_stopped = true;
  tracking_status(s, t, &jumped);
  EXPECT_EQ(DiagnosticStatus::ERROR, jumped.level);
}

TEST(NodeDiagnostics, ObservedLimitWarns) {
  const double max_accel[2] = {1.0, 5.0}, lower[2] = {0.3, 5.0};
  DiagnosticStatusWrapper ok, warn;
  limits_status("linear 1 (own)", max_accel, max_accel, 0, &ok);
  EXPECT_EQ(DiagnosticStatus::OK, ok.level);
  limits_status("linear 1 (own)", max_accel, lower, NASMC_STATUS_LIMIT_OBSERVED, &warn);
  EXPECT_EQ(DiagnosticStatus::WARN, warn.level);
  EXPECT_NE(std::string::npos, warn.message.find("0.300")) << warn.message;
}

TEST(NodeDiagnostics, DelayLevels) {
  DiagnosticThresholds t;
  DiagnosticStatusWrapper ok, warn;
  delay_status(2, true, t, &ok);
  EXPECT_EQ(DiagnosticStatus::OK, ok.level);
  delay_status(3, true, t, &warn);
  EXPECT_EQ(DiagnosticStatus::WARN, warn.level);
}

TEST(NodeDiagnostics, AdaptationWarnsAtABound) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  nasmc_controller c;
  ASSERT_EQ(NASMC_OK, nasmc_controller_init(&c, &s, nullptr));
  DiagnosticThresholds t;
  DiagnosticStatusWrapper ok, g_low, weights;
  adaptation_status(c, t, &ok);
  EXPECT_EQ(DiagnosticStatus::OK, ok.level) << ok.message;
  c.state.w_g[0] = s.g_min;
  adaptation_status(c, t, &g_low);
  EXPECT_EQ(DiagnosticStatus::WARN, g_low.level);
  EXPECT_NE(std::string::npos, g_low.message.find("linear g_hat")) << g_low.message;
  c.state.w_g[0] = s.g_max;  // where it starts: no warning
  DiagnosticStatusWrapper g_high;
  adaptation_status(c, t, &g_high);
  EXPECT_EQ(DiagnosticStatus::OK, g_high.level) << g_high.message;
  c.state.w_g[0] = s.g_init[0];
  c.state.w_f[1][0] = s.bound_f;
  adaptation_status(c, t, &weights);
  EXPECT_EQ(DiagnosticStatus::WARN, weights.level);
  EXPECT_NE(std::string::npos, weights.message.find("angular weights")) << weights.message;

  // The covariance at its cap (little excitation) is no warning by default;
  // a lower threshold makes it one.
  c.state.w_f[1][0] = 0;
  c.settings.adaptation_law = NASMC_LAW_RLS;
  for (int j = 0; j < NASMC_RLS_PARAMS; ++j)
    c.state.rls_cov[0][j][j] = s.rls_max_trace / NASMC_RLS_PARAMS;
  DiagnosticStatusWrapper capped, capped_strict;
  adaptation_status(c, t, &capped);
  EXPECT_EQ(DiagnosticStatus::OK, capped.level) << capped.message;
  t.covariance_warn = 0.9;
  adaptation_status(c, t, &capped_strict);
  EXPECT_EQ(DiagnosticStatus::WARN, capped_strict.level);
  EXPECT_NE(std::string::npos, capped_strict.message.find("linear covariance"))
      << capped_strict.message;
}

TEST(NodeDiagnostics, TelemetryLevels) {
  DiagnosticStatusWrapper off, ok, drops, broken;
  telemetry_status(false, 0, 0, "", &off);
  EXPECT_EQ(DiagnosticStatus::OK, off.level);
  telemetry_status(true, 5, 5, "", &ok);
  EXPECT_EQ(DiagnosticStatus::OK, ok.level);
  telemetry_status(true, 7, 5, "", &drops);
  EXPECT_EQ(DiagnosticStatus::WARN, drops.level);
  telemetry_status(true, 7, 7, "no multicast route", &broken);
  EXPECT_EQ(DiagnosticStatus::ERROR, broken.level);
}

TEST(NodeDiagnostics, ThresholdsAreValidated) {
  DiagnosticThresholds t;
  EXPECT_EQ("", validate_diagnostic_thresholds(t));
  t.saturation_warn = 0.95;
  EXPECT_NE(std::string::npos, validate_diagnostic_thresholds(t).find("saturation_warn"));
  t = DiagnosticThresholds();
  t.rate_tolerance = 1.5;
  EXPECT_NE(std::string::npos, validate_diagnostic_thresholds(t).find("rate_tolerance"));
  t = DiagnosticThresholds();
  t.position_error_warn = -1;
  EXPECT_NE(std::string::npos, validate_diagnostic_thresholds(t).find("position_error_warn"));
}

}  // namespace
}  // namespace nasmc_node
