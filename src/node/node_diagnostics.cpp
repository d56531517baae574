#include "node_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <diagnostic_msgs/DiagnosticStatus.h>

namespace nasmc_node {
namespace {

using diagnostic_msgs::DiagnosticStatus;
using diagnostic_updater::DiagnosticStatusWrapper;

bool share_ok(double v) { return std::isfinite(v) && v >= 0 && v <= 1; }

double row_norm(const double* row, int n) {
  double sum = 0;
  for (int j = 0; j < n; ++j) sum += row[j] * row[j];
  return std::sqrt(sum);
}

}  // namespace

std::string validate_diagnostic_thresholds(const DiagnosticThresholds& t) {
  if (!(t.rate_tolerance > 0 && t.rate_tolerance < 1))
    return "~diagnostics/rate_tolerance must be in (0, 1)";
  if (t.rate_window < 2) return "~diagnostics/rate_window must be >= 2";
  if (!(t.position_error_warn > 0) || !std::isfinite(t.position_error_warn))
    return "~diagnostics/position_error_warn must be finite and > 0 m";
  if (!(t.saturation_window > 0) || !std::isfinite(t.saturation_window) ||
      t.saturation_window > 3600)
    return "~diagnostics/saturation_window must be in (0, 3600] s";
  if (!share_ok(t.saturation_warn) || !share_ok(t.saturation_error) ||
      t.saturation_warn > t.saturation_error)
    return "~diagnostics/saturation_warn <= saturation_error must be shares in [0, 1]";
  if (t.delay_warn < 1) return "~diagnostics/delay_warn must be >= 1 sample";
  if (!(t.g_margin_warn >= 0 && t.g_margin_warn < 0.5))
    return "~diagnostics/g_margin_warn must be in [0, 0.5)";
  if (!(t.weight_bound_warn > 0) || !std::isfinite(t.weight_bound_warn))
    return "~diagnostics/weight_bound_warn must be finite and > 0";
  if (!(t.covariance_warn > 0) || !std::isfinite(t.covariance_warn))
    return "~diagnostics/covariance_warn must be finite and > 0";
  return "";
}

SaturationWindow::SaturationWindow(std::size_t capacity)
    : ring_(std::max<std::size_t>(capacity, 1)) {}

void SaturationWindow::add(bool saturated) {
  if (size_ == ring_.size()) count_ -= ring_[next_];
  else ++size_;
  ring_[next_] = saturated ? 1 : 0;
  count_ += ring_[next_];
  next_ = (next_ + 1) % ring_.size();
}

void SaturationWindow::clear() { next_ = size_ = count_ = 0; }

double SaturationWindow::share() const {
  return size_ ? static_cast<double>(count_) / static_cast<double>(size_) : 0.0;
}

void tracking_status(const TrackingSnapshot& s, const DiagnosticThresholds& t,
                     DiagnosticStatusWrapper* stat) {
  if (s.supervisor_stopped)
    stat->summaryf(DiagnosticStatus::ERROR, "stopped by the supervisor until ~start: %s",
                   s.stop_reason.c_str());
  else if (s.jump_stopped)
    stat->summary(DiagnosticStatus::ERROR,
                  "stopped: the odometry jumped (driver restart?) until ~start");
  else if (!s.running) stat->summary(DiagnosticStatus::OK, "not running (~start to track)");
  else if (!s.have_step) stat->summary(DiagnosticStatus::OK, "running, no step yet");
  else if (s.position_error > t.position_error_warn)
    stat->summaryf(DiagnosticStatus::WARN, "position error %.3f m beyond %.3f m (stop at %.3f m)",
                   s.position_error, t.position_error_warn, s.bound);
  else stat->summaryf(DiagnosticStatus::OK, "tracking, position error %.3f m", s.position_error);
  stat->addf("position error [m]", "%.4f", s.position_error);
  stat->addf("warn beyond [m]", "%.4f", t.position_error_warn);
  stat->addf("supervisor bound [m]", "%.4f", s.bound);
  stat->add("running", s.running);
}

void saturation_status(const SaturationWindow& w, const DiagnosticThresholds& t,
                       DiagnosticStatusWrapper* stat) {
  const double share = w.share();
  const unsigned char level = share >= t.saturation_error  ? DiagnosticStatus::ERROR
                              : share >= t.saturation_warn ? DiagnosticStatus::WARN
                                                           : DiagnosticStatus::OK;
  stat->summaryf(level, "%.0f %% of the last %zu steps clipped to the speed or acceleration limit",
                 100 * share, w.size());
  stat->addf("saturated share", "%.3f", share);
  stat->addf("window [s]", "%.1f", t.saturation_window);
  stat->addf("warn at", "%.2f", t.saturation_warn);
  stat->addf("error at", "%.2f", t.saturation_error);
}

void limits_status(const std::string& limits, const double max_accel[2],
                   const double accel_limit[2], std::uint32_t status,
                   DiagnosticStatusWrapper* stat) {
  if (status & NASMC_STATUS_LIMIT_OBSERVED)
    stat->summaryf(DiagnosticStatus::WARN,
                   "the robot accelerates more slowly than the limits say: the controller uses "
                   "[%.3f m/s^2, %.3f rad/s^2] against [%.3f, %.3f]",
                   accel_limit[0], accel_limit[1], max_accel[0], max_accel[1]);
  else stat->summary(DiagnosticStatus::OK, "limits in effect");
  stat->add("limits (value and source)", limits);
  stat->addf("max accel [m/s^2, rad/s^2]", "%.4f, %.4f", max_accel[0], max_accel[1]);
  stat->addf("accel limit used [m/s^2, rad/s^2]", "%.4f, %.4f", accel_limit[0], accel_limit[1]);
}

void delay_status(int delay_steps, bool estimated, const DiagnosticThresholds& t,
                  DiagnosticStatusWrapper* stat) {
  const unsigned char level =
      delay_steps >= t.delay_warn ? DiagnosticStatus::WARN : DiagnosticStatus::OK;
  stat->summaryf(level, "command delay %d samples (%s)", delay_steps,
                 estimated ? "estimated" : "fixed by delay_steps");
  stat->addf("delay [samples]", "%d", delay_steps);
  stat->add("estimated", estimated);
  stat->addf("warn at [samples]", "%d", t.delay_warn);
}

void adaptation_status(const nasmc_controller& c, const DiagnosticThresholds& t,
                       DiagnosticStatusWrapper* stat) {
  const nasmc_settings& s = c.settings;
  const nasmc_state& st = c.state;
  if (s.type != NASMC_NASMC) {
    stat->summaryf(DiagnosticStatus::OK, "%s does not learn network weights",
                   nasmc_controller_type_name(s.type));
    return;
  }
  std::string problems;
  const char* channel[2] = {"linear", "angular"};
  // g_min as the core applies it at this sample time
  const double g_min = nasmc_settings_g_min(&s);
  for (int i = 0; i < 2; ++i) {
    const double span = s.g_max - g_min;
    // g_hat starts at g_max by default and the fit lowers it: only a g_hat
    // collapsed onto g_min (a robot slower than assumed) is a warning.
    const double margin = (st.w_g[i] - g_min) / span;
    const double f_ratio = row_norm(st.w_f[i], NASMC_NEURONS) / s.bound_f;
    const double d_ratio = row_norm(st.w_delta[i], NASMC_NEURONS) / s.bound_delta;
    double trace = 0;
    for (int j = 0; j < NASMC_RLS_PARAMS; ++j) trace += st.rls_cov[i][j][j];
    const double cov_ratio = trace / s.rls_max_trace;
    char key[64];
    std::snprintf(key, sizeof key, "%s g_hat", channel[i]);
    stat->addf(key, "%.4f in [%.4f, %.4f]", st.w_g[i], g_min, s.g_max);
    std::snprintf(key, sizeof key, "%s g_hat to g_min, g_max", channel[i]);
    stat->addf(key, "%.4f, %.4f", st.w_g[i] - g_min, s.g_max - st.w_g[i]);
    std::snprintf(key, sizeof key, "%s |W_f row| / bound", channel[i]);
    stat->addf(key, "%.3f", f_ratio);
    std::snprintf(key, sizeof key, "%s |W_delta row| / bound", channel[i]);
    stat->addf(key, "%.3f", d_ratio);
    if (s.adaptation_law == NASMC_LAW_RLS) {
      std::snprintf(key, sizeof key, "%s trace(P) / cap", channel[i]);
      stat->addf(key, "%.3f", cov_ratio);
    }
    char text[128];
    if (!(margin > t.g_margin_warn)) {
      std::snprintf(text, sizeof text, "; %s g_hat %.3f collapsed onto g_min", channel[i],
                    st.w_g[i]);
      problems += text;
    }
    if (!(f_ratio < t.weight_bound_warn) || !(d_ratio < t.weight_bound_warn)) {
      std::snprintf(text, sizeof text, "; %s weights at their projection bound", channel[i]);
      problems += text;
    }
    if (s.adaptation_law == NASMC_LAW_RLS && !(cov_ratio < t.covariance_warn)) {
      std::snprintf(text, sizeof text, "; %s covariance trace %.3g of its cap", channel[i],
                    cov_ratio);
      problems += text;
    }
  }
  if (problems.empty()) stat->summary(DiagnosticStatus::OK, "estimates within their bounds");
  else stat->summary(DiagnosticStatus::WARN, problems.substr(2));
}

void telemetry_status(bool enabled, std::uint64_t dropped, std::uint64_t dropped_before,
                      const std::string& error, DiagnosticStatusWrapper* stat) {
  if (!enabled) stat->summary(DiagnosticStatus::OK, "telemetry off (~telemetry false)");
  else if (!error.empty())
    stat->summaryf(DiagnosticStatus::ERROR, "telemetry cannot send: %s", error.c_str());
  else if (dropped > dropped_before)
    stat->summaryf(DiagnosticStatus::WARN, "%llu telemetry samples dropped since the last report",
                   static_cast<unsigned long long>(dropped - dropped_before));
  else stat->summary(DiagnosticStatus::OK, "telemetry sending");
  stat->addf("dropped in all", "%llu", static_cast<unsigned long long>(dropped));
}

}  // namespace nasmc_node
