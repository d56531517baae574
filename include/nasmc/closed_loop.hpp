// nasmc/closed_loop.hpp - one controller against the simulated plant, step
// by step, with the metrics of nasmc_sim. The simulator owns time.
#ifndef NASMC_CLOSED_LOOP_HPP
#define NASMC_CLOSED_LOOP_HPP

#include <string>

#include "nasmc/config.hpp"
#include "nasmc/controller.h"
#include "nasmc/plant.h"

namespace nasmc {

// Everything about one step, for CSV, telemetry and tests.
struct StepRecord {
  long step;
  double time;                         // [s]
  nasmc_input input;                   // what the controller saw (odometry, refs)
  nasmc_output output;                 // what it computed
  const nasmc_controller* controller;  // state after the step
  double true_point[3];                // true control point pose [m, m, rad]
  double true_speed[2];                // true x(k)
  double position_error;               // ||r_ref(k) - r(k)|| on the true pose [m]
  double step_time_s;                  // wall time of nasmc_controller_step [s]
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const StepRecord& record) = 0;
};

struct Metrics {
  double rms_position_error_m = 0;
  double rms_position_error_after_settle_m = 0;
  double max_position_error_m = 0;
  double max_position_error_after_settle_m = 0;
  double final_position_error_m = 0;
  double iae_m_s = 0;
  double control_total_variation = 0;         // sum_k |u1(k)-u1(k-1)| + |u2..|
  double control_effort = 0;                  // sum_k ||u(k)||^2 T0
  double rms_speed_error = 0;                 // ||e|| RMS after settle
  double share_within_20mm_after_settle = 0;  // of the samples after settle
  double max_reference_lag_s = 0;             // governor: the reference clock's lag
  long nonfinite_outputs = 0;
  long limit_violations = 0;  // |u| beyond max_speed (+1e-9)
  long rejected_inputs = 0;
  long steps = 0;
};

// Runs the scenario with the settings (type included). The oracle is given
// the plant's current theta at every step unless oracle_keeps_theta, when
// it keeps the settings' oracle.theta (an identified robot, say). observer
// may be null.
Metrics run_closed_loop(const Scenario& scenario, const nasmc_settings& settings,
                        StepObserver* observer, bool oracle_keeps_theta = false);

// Controller settings for a scenario: config/nasmc.yaml (or config_path),
// the scenario's `controller:` overrides, T0 and a from the scenario, the
// given type. Throws ConfigError.
nasmc_settings settings_for_scenario(const Scenario& scenario, const std::string& config_path,
                                     nasmc_controller_type type);

}  // namespace nasmc

#endif  // NASMC_CLOSED_LOOP_HPP
