// One controller against the simulated Pioneer. The loop owns time: sample
// k is at k T0, the reference is read ahead for r_ref(k+1) and r_ref(k+2).
#include "nasmc/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

#include "metrics.hpp"

namespace nasmc {

nasmc_settings settings_for_scenario(const Scenario& scenario, const std::string& config_path,
                                     nasmc_controller_type type) {
  const std::string path = config_path.empty() ? default_config_dir() + "/nasmc.yaml" : config_path;
  nasmc_settings s = load_controller_settings(path);
  s.t0 = scenario.sample_time;
  s.a = scenario.plant.a;
  apply_controller_yaml(scenario.controller, &s, scenario.path + " (controller)");
  s.type = type;
  validate_or_throw(s, scenario.path.empty() ? "scenario" : scenario.path);
  return s;
}

Metrics run_closed_loop(const Scenario& scenario, const nasmc_settings& settings,
                        StepObserver* observer, bool oracle_keeps_theta) {
  nasmc_plant plant;
  char message[160];
  if (nasmc_plant_init(&plant, &scenario.plant, message, sizeof(message)) != 0)
    throw ConfigError(scenario.path + ": " + message);
  nasmc_controller controller;
  nasmc_error_info info;
  if (nasmc_controller_init(&controller, &settings, &info) != NASMC_OK)
    throw ConfigError(scenario.path + ": " + info.message);

  const double t0 = scenario.sample_time;
  const long steps = std::lround(scenario.duration / t0);
  MetricsAccumulator metrics(scenario.settle_time, t0, settings.max_speed);

  // The governor's clock: the controller follows r_ref(t - lag), while the
  // metrics compare with r_ref(t), the reference as the user gave it.
  double reference_lag = 0.0, reference_rate = 1.0;
  // A blended corner is the controller's reference, not the user's: the
  // error is measured against the sharp path.
  nasmc_trajectory sharp = scenario.trajectory;
  sharp.corner_accel = 0.0;
  for (long k = 0; k < steps; ++k) {
    const double time = k * t0;
    nasmc_odometry odom;
    nasmc_plant_measure(&plant, &odom);

    nasmc_input in;
    nasmc_input_fill(&in, odom.pose, odom.speed, &scenario.trajectory, time - reference_lag,
                     reference_rate * t0);
    double ref_now[2];
    nasmc_trajectory_eval(&sharp, time, ref_now);

    if (settings.type == NASMC_ORACLE && !oracle_keeps_theta)
      nasmc_controller_set_oracle_theta(&controller, &plant.theta_now, nullptr);

    nasmc_output out;
    const auto started = std::chrono::steady_clock::now();
    nasmc_controller_step(&controller, &in, &out);
    const double step_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    const double error = std::hypot(ref_now[0] - plant.point[0], ref_now[1] - plant.point[1]);
    metrics.add(time, error, out);
    reference_lag = out.reference_lag;
    reference_rate = out.reference_rate;

    if (observer) {
      StepRecord rec;
      rec.step = k;
      rec.time = time;
      rec.input = in;
      rec.output = out;
      rec.controller = &controller;
      std::memcpy(rec.true_point, plant.point, sizeof(rec.true_point));
      std::memcpy(rec.true_speed, plant.speed, sizeof(rec.true_speed));
      rec.position_error = error;
      rec.step_time_s = step_time;
      observer->on_step(rec);
    }
    nasmc_plant_step(&plant, out.u);
  }
  return metrics.result();
}

}  // namespace nasmc
