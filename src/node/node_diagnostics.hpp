// What nasmc_node reports on /diagnostics (REP 107), as pure functions of
// a snapshot of the node, so that each level can be tested without a ROS
// runtime. The node owns the diagnostic_updater::Updater; odometry rate and
// age use diagnostic_updater's FrequencyStatus and TimeStampStatus.
#ifndef NASMC_NODE_NODE_DIAGNOSTICS_HPP
#define NASMC_NODE_NODE_DIAGNOSTICS_HPP

#include <cstdint>
#include <string>
#include <vector>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include "nasmc/controller.h"

namespace nasmc_node {

// WARN / ERROR thresholds (~diagnostics/..., config/node.yaml).
struct DiagnosticThresholds {
  double rate_tolerance = 0.2;        // odometry rate within 1/T0 (1 +- this)
  int rate_window = 5;                // diagnostic periods the rate is averaged over
  double position_error_warn = 0.25;  // [m]; ERROR when the supervisor stops
  double saturation_window = 10.0;    // [s] of steps the share is taken over
  double saturation_warn = 0.5;       // share of steps with a clipped command
  double saturation_error = 0.9;
  int delay_warn = 3;               // [samples]
  double g_margin_warn = 0.05;      // g_hat within this share of [g_min, g_max] of g_min
  double weight_bound_warn = 0.95;  // a weight row's norm against its projection bound
  // trace(P) against adaptation.rls_max_trace. The trace sits at the cap
  // whenever the path excites little (straight sides at constant speed),
  // so only a trace beyond it, a broken invariant, warns by default.
  double covariance_warn = 1.01;
};

// "" if usable, else what is wrong, naming the parameter.
std::string validate_diagnostic_thresholds(const DiagnosticThresholds& t);

// The share of the last `capacity` steps that were saturated; fixed memory.
class SaturationWindow {
 public:
  explicit SaturationWindow(std::size_t capacity = 100);
  void add(bool saturated);
  void clear();
  double share() const;  // 0 when empty
  std::size_t size() const { return size_; }

 private:
  std::vector<std::uint8_t> ring_;
  std::size_t next_ = 0, size_ = 0, count_ = 0;
};

struct TrackingSnapshot {
  bool running = false;
  bool have_step = false;     // a step taken since the last (re)start
  double position_error = 0;  // [m] of the last step
  double bound = 0.5;         // [m] supervisor's bound in effect
  bool supervisor_stopped = false;
  bool jump_stopped = false;  // stopped by an odometry jump until ~start
  std::string stop_reason;
};

void tracking_status(const TrackingSnapshot& s, const DiagnosticThresholds& t,
                     diagnostic_updater::DiagnosticStatusWrapper* stat);
void saturation_status(const SaturationWindow& w, const DiagnosticThresholds& t,
                       diagnostic_updater::DiagnosticStatusWrapper* stat);
// limits: describe_limits() of the limits in effect; accel_limit: the core's.
void limits_status(const std::string& limits, const double max_accel[2],
                   const double accel_limit[2], std::uint32_t status,
                   diagnostic_updater::DiagnosticStatusWrapper* stat);
void delay_status(int delay_steps, bool estimated, const DiagnosticThresholds& t,
                  diagnostic_updater::DiagnosticStatusWrapper* stat);
void adaptation_status(const nasmc_controller& c, const DiagnosticThresholds& t,
                       diagnostic_updater::DiagnosticStatusWrapper* stat);
// enabled false: telemetry off (OK). error: the publisher's, "" if none.
void telemetry_status(bool enabled, std::uint64_t dropped, std::uint64_t dropped_before,
                      const std::string& error, diagnostic_updater::DiagnosticStatusWrapper* stat);

}  // namespace nasmc_node

#endif
