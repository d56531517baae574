// nasmc_telemetry_count - listens to a telemetry channel and counts what
// arrives: messages, sequence gaps (lost between the control loop and
// here), reordered or repeated ones, and the sender's own dropped count.
#include <lcm/lcm.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) { g_interrupted = 1; }

struct Counts {
  unsigned long long received = 0;
  unsigned long long undecodable = 0;
  unsigned long long missing = 0;    // sum of sequence gaps
  unsigned long long reordered = 0;  // sequence not above the previous one
  long long first_sequence = -1;
  long long last_sequence = -1;
  long long sender_dropped = 0;  // `dropped` of the last message
  std::chrono::steady_clock::time_point last_arrival;
};

void on_message(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  Counts& c = *static_cast<Counts*>(user);
  nasmc_telemetry_t message;
  if (nasmc_telemetry_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &message) < 0) {
    ++c.undecodable;
    return;
  }
  ++c.received;
  c.last_arrival = std::chrono::steady_clock::now();
  if (c.first_sequence < 0) {
    c.first_sequence = message.sequence;
  } else if (message.sequence > c.last_sequence) {
    c.missing += static_cast<unsigned long long>(message.sequence - c.last_sequence - 1);
  } else {
    ++c.reordered;
  }
  if (message.sequence > c.last_sequence) c.last_sequence = message.sequence;
  c.sender_dropped = message.dropped;
}

bool parse_double(const char* text, double* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text, &end);
  return errno == 0 && end != text && *end == '\0' && std::isfinite(*value);
}

}  // namespace

int main(int argc, char** argv) {
  nasmc::TelemetryOptions defaults;
  std::string url = defaults.url;
  std::string channel = defaults.channel;
  double duration_s = 0;  // 0: until idle
  double idle_s = 5;      // stop this long after the last message
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--url" && has_value) {
      url = argv[++i];
    } else if (arg == "--channel" && has_value) {
      channel = argv[++i];
    } else if (arg == "--duration" && has_value && parse_double(argv[++i], &duration_s) &&
               duration_s >= 0) {
    } else if (arg == "--idle" && has_value && parse_double(argv[++i], &idle_s) && idle_s > 0) {
    } else {
      std::fprintf(stderr,
                   "usage: nasmc_telemetry_count [--url URL] [--channel NAME]"
                   " [--duration S] [--idle S]\n"
                   "  stops after --duration seconds (0: no limit), or --idle"
                   " seconds after the last message once one has arrived,"
                   " or on SIGINT/SIGTERM\n");
      return 2;
    }
  }
  lcm_t* lcm = lcm_create(url.c_str());
  if (lcm == nullptr) {
    std::fprintf(stderr, "nasmc_telemetry_count: cannot open '%s'\n", url.c_str());
    return 1;
  }
  Counts counts;
  lcm_subscription_t* subscription = lcm_subscribe(lcm, channel.c_str(), on_message, &counts);
  // Never let LCM's own receive queue be the place where messages vanish.
  lcm_subscription_set_queue_capacity(subscription, 100000);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("nasmc_telemetry_count: listening on %s channel %s\n", url.c_str(), channel.c_str());
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  while (!g_interrupted) {
    lcm_handle_timeout(lcm, 100);
    const auto now = std::chrono::steady_clock::now();
    if (duration_s > 0 && std::chrono::duration<double>(now - start).count() >= duration_s) break;
    if (counts.received > 0 &&
        std::chrono::duration<double>(now - counts.last_arrival).count() >= idle_s)
      break;
  }
  lcm_unsubscribe(lcm, subscription);
  lcm_destroy(lcm);

  const unsigned long long expected =
      counts.first_sequence < 0
          ? 0
          : static_cast<unsigned long long>(counts.last_sequence - counts.first_sequence + 1);
  std::printf(
      "nasmc_telemetry_count: received=%llu expected=%llu missing=%llu "
      "reordered=%llu undecodable=%llu first_sequence=%lld "
      "last_sequence=%lld sender_dropped=%lld\n",
      counts.received, expected, counts.missing, counts.reordered, counts.undecodable,
      counts.first_sequence, counts.last_sequence, counts.sender_dropped);
  return 0;
}
