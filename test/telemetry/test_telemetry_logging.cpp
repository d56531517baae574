// Run by telemetry_logging.test: publishes a closed-loop run while
// launch/telemetry.launch's lcm-logger records it, then reads the dated log
// back with LCM's event-log reader.
#include <dirent.h>
#include <gtest/gtest.h>
#include <lcm/eventlog.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"
#include "telemetry_test_support.hpp"

namespace {

std::string g_log_dir;
std::string g_url;
std::string g_prefix;

// The *.lcmlog in dir whose name starts with prefix- (empty if none).
std::string find_log(const std::string& dir, const std::string& prefix) {
  std::string found;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return found;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size() + 1, prefix + "-") == 0 && name.size() > 7 &&
        name.compare(name.size() - 7, 7, ".lcmlog") == 0)
      found = dir + "/" + name;
  }
  closedir(d);
  return found;
}

TEST(TelemetryLogging, LauncherRecordsEveryStepIntoADatedLog) {
  constexpr int kSteps = 200;
  // The logger starts with roslaunch; wait for its file.
  std::string log;
  for (int i = 0; i < 200 && log.empty(); ++i) {
    log = find_log(g_log_dir, g_prefix);
    if (log.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(log.empty()) << "no " << g_prefix << "-*.lcmlog in " << g_log_dir;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  const std::string channel = "NASMC_TELEMETRY_" + nasmc_test::unique_channel("LOGGING");
  // The default channel filter records NASMC_TELEMETRY*; this one is not.
  const std::string ignored = nasmc_test::unique_channel("OTHER");
  nasmc::TelemetryOptions options;
  options.url = g_url;
  options.channel = channel;
  nasmc::TelemetryPublisher publisher(options);
  options.channel = ignored;
  nasmc::TelemetryPublisher other(options);
  ASSERT_TRUE(publisher.ok() && other.ok());
  nasmc_test::ClosedLoop loop;
  ASSERT_TRUE(loop.ok());
  nasmc_test::StepSnapshot s{};
  for (int k = 0; k < kSteps; ++k) {
    s = loop.step();
    publisher.publish(k, s.controller, s.input, s.output, 0.0);
    other.publish(k, s.controller, s.input, s.output, 0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  // lcm-logger flushes its file when a message arrives 100 ms or more after
  // the previous flush, so the tail of a running log reaches the disk only
  // with later traffic: keep the loop publishing, as a robot would, until
  // every step of the run is in the file.
  int recorded = 0, foreign = 0;
  bool contiguous = true;
  for (int attempt = 0; attempt < 30 && recorded < kSteps; ++attempt) {
    s = loop.step();
    publisher.publish(kSteps + attempt, s.controller, s.input, s.output, 0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    lcm_eventlog_t* reader = lcm_eventlog_create(log.c_str(), "r");
    ASSERT_NE(reader, nullptr) << log;
    recorded = 0;
    foreign = 0;
    contiguous = true;
    while (lcm_eventlog_event_t* event = lcm_eventlog_read_next_event(reader)) {
      const std::string name(event->channel, event->channellen);
      nasmc_telemetry_t m;
      if (name == channel && nasmc_telemetry_t_decode(event->data, 0, event->datalen, &m) >= 0 &&
          m.utime < kSteps) {
        contiguous = contiguous && m.sequence == recorded;
        ++recorded;
      } else if (name == ignored) {
        ++foreign;
      }
      lcm_eventlog_free_event(event);
    }
    lcm_eventlog_destroy(reader);
  }
  EXPECT_EQ(recorded, kSteps);
  EXPECT_TRUE(contiguous);
  EXPECT_EQ(foreign, 0);
  if (!HasFailure()) std::remove(log.c_str());  // keep it only to debug
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // rostest appends __name:= and __log:= after these arguments.
  if (argc < 4) {
    std::fprintf(stderr, "usage: test_telemetry_logging LOG_DIR LCM_URL LOG_PREFIX\n");
    return 2;
  }
  g_log_dir = argv[1];
  g_url = argv[2];
  g_prefix = argv[3];
  return RUN_ALL_TESTS();
}
