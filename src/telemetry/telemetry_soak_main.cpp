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

struct Options {
  nasmc::TelemetryOptions telemetry;
  double rate_hz = 10.0;
  double duration_s = 60.0;
  std::string controller_name = "nasmc";
};

bool parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    double number = 0;
    if (arg == "--url" && has_value) {
      o.telemetry.url = argv[++i];
    } else if (arg == "--channel" && has_value) {
      o.telemetry.channel = argv[++i];
    } else if (arg == "--controller" && has_value) {
      o.controller_name = argv[++i];
    } else if (arg == "--rate" && has_value && parse_double(argv[++i], &number) && number > 0 &&
               number <= 10000) {
      o.rate_hz = number;
    } else if (arg == "--duration" && has_value && parse_double(argv[++i], &number) && number > 0) {
      o.duration_s = number;
    } else if (arg == "--queue" && has_value && parse_double(argv[++i], &number) && number >= 1) {
      o.telemetry.queue_capacity = static_cast<std::size_t>(number);
    } else {
      return false;
    }
  }
  return true;
}

// The controller of the named type on the default robot and path.
struct Loop {
  nasmc_settings settings;
  nasmc_controller controller;
  nasmc_plant plant;
  nasmc_trajectory trajectory;
};

// Sets `loop` up; returns -1 to go on, else the exit status.
int init_loop(const std::string& controller_name, Loop& loop) {
  nasmc_settings& settings = loop.settings;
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

  nasmc_error_info info;
  if (nasmc_controller_init(&loop.controller, &settings, &info) != NASMC_OK) {
    std::fprintf(stderr, "nasmc_telemetry_soak: %s\n", info.message);
    return 1;
  }
  char message[256];
  if (nasmc_plant_init(&loop.plant, &plant_settings, message, sizeof message) != 0) {
    std::fprintf(stderr, "nasmc_telemetry_soak: %s\n", message);
    return 1;
  }
  nasmc_trajectory_default(&loop.trajectory);
  return -1;
}

double seconds_between(const struct timespec& begin, const struct timespec& end) {
  return static_cast<double>(end.tv_sec - begin.tv_sec) +
         1e-9 * static_cast<double>(end.tv_nsec - begin.tv_nsec);
}

bool is_after(const struct timespec& a, const struct timespec& b) {
  return a.tv_sec > b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec > b.tv_nsec);
}

// One control step, published with its measured duration, which it returns.
double step_and_publish(Loop& loop, nasmc::TelemetryPublisher& publisher) {
  struct timespec begin;
  clock_gettime(CLOCK_MONOTONIC, &begin);
  nasmc_odometry odometry;
  nasmc_plant_measure(&loop.plant, &odometry);
  nasmc_input input;
  nasmc_input_fill(&input, odometry.pose, odometry.speed, &loop.trajectory,
                   nasmc_plant_time(&loop.plant), loop.settings.t0);
  nasmc_output output;
  nasmc_controller_step(&loop.controller, &input, &output);
  struct timespec end;
  clock_gettime(CLOCK_MONOTONIC, &end);
  const double step_time = seconds_between(begin, end);
  publisher.publish(nasmc::wall_clock_utime(), loop.controller, input, output, step_time);
  nasmc_plant_step(&loop.plant, output.u);
  return step_time;
}

struct PacedRun {
  double max_step_time = 0;
  long late_steps = 0;
};

// `steps` steps, each started on the next tick of the period.
PacedRun run_paced(Loop& loop, nasmc::TelemetryPublisher& publisher, long period_ns, long steps) {
  PacedRun run;
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long k = 0; k < steps; ++k) {
    const double step_time = step_and_publish(loop, publisher);
    if (step_time > run.max_step_time) run.max_step_time = step_time;

    add_ns(&next, period_ns);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (is_after(now, next)) ++run.late_steps;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
  }
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_options(argc, argv, o)) {
    usage();
    return 2;
  }
  Loop loop;
  const int status = init_loop(o.controller_name, loop);
  if (status >= 0) return status;

  nasmc::TelemetryPublisher publisher(o.telemetry);
  if (!publisher.ok()) std::fprintf(stderr, "%s\n", publisher.error().c_str());

  const long period_ns = std::lround(1e9 / o.rate_hz);
  const long steps = std::lround(o.duration_s * o.rate_hz);
  const PacedRun run = run_paced(loop, publisher, period_ns, steps);
  const unsigned long long offered = static_cast<unsigned long long>(steps);
  // Let the publishing thread send what the last steps queued (1 s at most)
  // before the counters are read.
  for (int i = 0; i < 1000 && publisher.sent() + publisher.dropped() < offered; ++i) {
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
      o.telemetry.url.c_str(), o.telemetry.channel.c_str(), o.rate_hz, o.duration_s, opened ? 1 : 0,
      offered, queued, sent, dropped, run.late_steps, run.max_step_time);
  return 0;
}
