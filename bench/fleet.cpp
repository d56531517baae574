// Fleet scale: N simulated Pioneers, each with its own controller, stepped
// in one process on one core. Reports controller+plant steps per second
// and the memory each robot takes.
//   fleet [--robots N ...] [--seconds S] [--json FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "nasmc/config.hpp"
#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace {

// A robot is its controller and its plant; the path is read-only and
// shared (one nasmc_trajectory holds room for 256 waypoints, 6 kB).
struct Robot {
  nasmc_controller controller;
  nasmc_plant plant;
};

long rss_kib() {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof(line), f))
    if (std::strncmp(line, "VmRSS:", 6) == 0) kib = std::strtol(line + 6, nullptr, 10);
  std::fclose(f);
  return kib;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  double seconds = 2.0;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--robots" && i + 1 < argc) sizes.push_back(std::strtoull(argv[++i], nullptr, 10));
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: fleet [--robots N ...] [--seconds S] [--json FILE]\n");
      return 2;
    }
  }
  if (sizes.empty()) sizes = {1, 100, 10000};
  const nasmc_settings s =
      nasmc::load_controller_settings(nasmc::default_config_dir() + "/nasmc.yaml");
  nasmc_trajectory trajectory;
  nasmc_trajectory_default(&trajectory);
  std::printf("per robot: controller %zu B, plant %zu B, total %zu B (one shared %zu B path)\n",
              sizeof(nasmc_controller), sizeof(nasmc_plant), sizeof(Robot),
              sizeof(nasmc_trajectory));
  std::printf("%10s %16s %14s %14s\n", "robots", "steps_per_s", "ns_per_step", "rss_kib_per_robot");
  std::string json = "{\"bytes_per_robot\": " + std::to_string(sizeof(Robot)) +
                     ", \"bytes_controller\": " + std::to_string(sizeof(nasmc_controller)) +
                     ", \"bytes_plant\": " + std::to_string(sizeof(nasmc_plant)) + ", \"runs\": [";
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const std::size_t n = sizes[si];
    const long rss_before = rss_kib();
    std::vector<Robot> fleet(n);
    for (std::size_t r = 0; r < n; ++r) {
      nasmc_settings rs = s;
      rs.seed = r + 1;
      nasmc_controller_init(&fleet[r].controller, &rs, nullptr);
      nasmc_plant_settings ps;
      nasmc_plant_settings_default(&ps);
      ps.seed = r + 1;
      ps.initial_pose[0] = -0.2;
      ps.speed_noise_std[0] = 0.002;
      nasmc_plant_init(&fleet[r].plant, &ps, nullptr, 0);
    }
    const long rss_after = rss_kib();
    std::size_t steps = 0;
    long k = 0;
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < seconds) {
      for (std::size_t r = 0; r < n; ++r) {
        Robot& rb = fleet[r];
        nasmc_odometry od;
        nasmc_plant_measure(&rb.plant, &od);
        nasmc_input in;
        nasmc_input_fill(&in, od.pose, od.speed, &trajectory, nasmc_plant_time(&rb.plant),
                         rb.controller.settings.t0);
        nasmc_output out;
        nasmc_controller_step(&rb.controller, &in, &out);
        nasmc_plant_step(&rb.plant, out.u);
      }
      steps += n;
      ++k;
      // Restart the path every 150 s so long runs stay in the pentagon's regime.
      if (k == 1500) {
        k = 0;
        for (std::size_t r = 0; r < n; ++r) {
          nasmc_controller_reset(&fleet[r].controller);
          nasmc_plant_init(&fleet[r].plant, &fleet[r].plant.settings, nullptr, 0);
        }
      }
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    const double rate = steps / elapsed;
    const double kib_per_robot = n ? double(rss_after - rss_before) / n : 0;
    std::printf("%10zu %16.0f %14.1f %14.2f\n", n, rate, 1e9 / rate, kib_per_robot);
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "%s{\"robots\": %zu, \"steps_per_s\": %.0f, \"ns_per_step\": %.1f, "
                  "\"rss_kib_per_robot\": %.3f}",
                  si ? ", " : "", n, rate, 1e9 / rate, kib_per_robot);
    json += buf;
  }
  json += "]}";
  if (!json_path.empty()) {
    FILE* f = std::fopen(json_path.c_str(), "w");
    if (!f) return 1;
    std::fprintf(f, "%s\n", json.c_str());
    std::fclose(f);
  }
  return 0;
}
