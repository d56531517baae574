// Steps nasmc's NA-SMC on its simulated Pioneer through the installed
// headers and libraries only: the scenario and the controller settings come
// from the config folder the library finds (the install space's).
//   step_controller [SCENARIO_NAME]   (default: pentagon_nominal)
// Prints config_dir, steps and the position errors; exits 1 when the error
// after the settle time exceeds 0.05 m or anything fails.
#include <cmath>
#include <cstdio>
#include <string>

#include "nasmc/config.hpp"
#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "pentagon_nominal";
  const std::string config_dir = nasmc::default_config_dir();
  std::printf("config_dir=%s\n", config_dir.c_str());
  try {
    const nasmc::Scenario scenario =
        nasmc::load_scenario(config_dir + "/scenarios/" + name + ".yaml");
    nasmc_settings settings = nasmc::load_controller_settings(config_dir + "/nasmc.yaml");
    settings.t0 = scenario.sample_time;
    settings.a = scenario.plant.a;
    settings.type = NASMC_NASMC;

    nasmc_error_info info;
    nasmc_controller controller;
    if (nasmc_controller_init(&controller, &settings, &info) != NASMC_OK) {
      std::fprintf(stderr, "step_controller: %s\n", info.message);
      return 1;
    }
    nasmc_plant plant;
    char message[160];
    if (nasmc_plant_init(&plant, &scenario.plant, message, sizeof(message)) != 0) {
      std::fprintf(stderr, "step_controller: %s\n", message);
      return 1;
    }

    const double t0 = scenario.sample_time;
    const long steps = std::lround(scenario.duration / t0);
    double initial_error = 0.0, max_settled_error = 0.0;
    for (long k = 0; k < steps; ++k) {
      const double time = k * t0;
      nasmc_odometry odom;
      nasmc_plant_measure(&plant, &odom);
      nasmc_input in;
      nasmc_input_fill(&in, odom.pose, odom.speed, &scenario.trajectory, time, t0);
      nasmc_output out;
      nasmc_controller_step(&controller, &in, &out);
      const double error = std::hypot(out.pose_error[0], out.pose_error[1]);
      if (k == 0) initial_error = error;
      if (time >= scenario.settle_time && error > max_settled_error) max_settled_error = error;
      nasmc_plant_step(&plant, out.u);
    }
    std::printf("steps=%ld initial_error_m=%.4f max_error_after_settle_m=%.4f\n", steps,
                initial_error, max_settled_error);
    return max_settled_error <= 0.05 ? 0 : 1;
  } catch (const nasmc::ConfigError& e) {
    std::fprintf(stderr, "step_controller: %s\n", e.what());
    return 1;
  }
}
