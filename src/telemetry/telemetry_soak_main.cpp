// nasmc_telemetry_soak - runs the controller against the simulated Pioneer
// paced in real time at a given rate and publishes every step, to measure
// what telemetry sends and drops over a long run (pair it with
// nasmc_telemetry_count on the receiving side).
//
// The simulated sample time stays the controller's T0 (0.1 s by default):
// at --rate 100 the simulation runs ten times faster than real time, which
// loads telemetry like a 100 Hz loop without retuning the controller.
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/telemetry.hpp"
#include "nasmc/trajectory.h"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: nasmc_telemetry_soak [--url URL] [--channel NAME] "
               "[--rate HZ] [--duration S] [--queue N] [--controller NAME]\n"
               "  defaults: the TelemetryOptions URL and channel, 10 Hz, "
               "60 s, 1024 samples, nasmc\n");
}

bool parse_double(const char* text, double* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text, &end);
  return errno == 0 && end != text && *end == '\0' && std::isfinite(*value);
}

void add_ns(struct timespec* t, long ns) {
  t->tv_nsec += ns;
  while (t->tv_nsec >= 1000000000L) {
    t->tv_nsec -= 1000000000L;
    t->tv_sec += 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  nasmc::TelemetryOptions options;
  double rate_hz = 10.0;
  double duration_s = 60.0;
  std::string controller_name = "nasmc";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    double number = 0;
    if (arg == "--url" && has_value) {
      options.url = argv[++i];
    } else if (arg == "--channel" && has_value) {
      options.channel = argv[++i];
    } else if (arg == "--controller" && has_value) {
      controller_name = argv[++i];
    } else if (arg == "--rate" && has_value && parse_double(argv[++i], &number) &&
               number > 0 && number <= 10000) {
      rate_hz = number;
    } else if (arg == "--duration" && has_value &&
               parse_double(argv[++i], &number) && number > 0) {
      duration_s = number;
    } else if (arg == "--queue" && has_value &&
               parse_double(argv[++i], &number) && number >= 1) {
      options.queue_capacity = static_cast<std::size_t>(number);
    } else {
      usage();
      return 2;
    }
  }

  nasmc_settings settings;
  nasmc_settings_default(&settings);
  settings.type = nasmc_controller_type_from_name(controller_name.c_str());
  if (settings.type == NASMC_CONTROLLER_TYPE_COUNT) {
    std::fprintf(stderr, "nasmc_telemetry_soak: unknown controller '%s'\n",
                 controller_name.c_str());
    return 2;
  }
  nasmc_plant_settings plant_settings;
  nasmc_plant_settings_default(&plant_settings);
  plant_settings.t0 = settings.t0;
  plant_settings.a = settings.a;

  nasmc_controller controller;
  nasmc_error_info info;
  if (nasmc_controller_init(&controller, &settings, &info) != NASMC_OK) {
    std::fprintf(stderr, "nasmc_telemetry_soak: %s\n", info.message);
    return 1;
  }
  nasmc_plant plant;
  char message[256];
  if (nasmc_plant_init(&plant, &plant_settings, message, sizeof message) != 0) {
    std::fprintf(stderr, "nasmc_telemetry_soak: %s\n", message);
    return 1;
  }
  nasmc_trajectory trajectory;
  nasmc_trajectory_default(&trajectory);

  nasmc::TelemetryPublisher publisher(options);
  if (!publisher.ok()) std::fprintf(stderr, "%s\n", publisher.error().c_str());

  const long period_ns = std::lround(1e9 / rate_hz);
  const long steps = std::lround(duration_s * rate_hz);
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  double max_step_time = 0;
  long late_steps = 0;
  for (long k = 0; k < steps; ++k) {
    struct timespec begin;
    clock_gettime(CLOCK_MONOTONIC, &begin);
    nasmc_odometry odometry;
    nasmc_plant_measure(&plant, &odometry);
    nasmc_input input;
    nasmc_input_fill(&input, odometry.pose, odometry.speed, &trajectory,
                     nasmc_plant_time(&plant), settings.t0);
    nasmc_output output;
    nasmc_controller_step(&controller, &input, &output);
    struct timespec end;
    clock_gettime(CLOCK_MONOTONIC, &end);
    const double step_time = static_cast<double>(end.tv_sec - begin.tv_sec) +
                             1e-9 * static_cast<double>(end.tv_nsec - begin.tv_nsec);
    if (step_time > max_step_time) max_step_time = step_time;
    publisher.publish(nasmc::wall_clock_utime(), controller, input, output,
                      step_time);
    nasmc_plant_step(&plant, output.u);

    add_ns(&next, period_ns);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (now.tv_sec > next.tv_sec ||
        (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec))
      ++late_steps;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) ==
           EINTR) {
    }
  }
  const unsigned long long offered = static_cast<unsigned long long>(steps);
  // Let the publishing thread send what the last steps queued (1 s at most)
  // before the counters are read.
  for (int i = 0; i < 1000 && publisher.sent() + publisher.dropped() < offered;
       ++i) {
    struct timespec pause = {0, 1000000L};
    nanosleep(&pause, nullptr);
  }
  const bool opened = publisher.ok();
  const unsigned long long queued = publisher.queued();
  const unsigned long long sent = publisher.sent();
  const unsigned long long dropped = publisher.dropped();
  std::printf(
      "nasmc_telemetry_soak: url=%s channel=%s rate=%.1f Hz duration=%.1f s "
      "opened=%d offered=%llu queued=%llu sent=%llu dropped=%llu "
      "late_steps=%ld max_step_time=%.6f s\n",
      options.url.c_str(), options.channel.c_str(), rate_hz, duration_s,
      opened ? 1 : 0, offered, queued, sent, dropped, late_steps,
      max_step_time);
  return 0;
}
