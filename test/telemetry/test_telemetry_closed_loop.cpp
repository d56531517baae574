// A subscriber receives the telemetry of a closed-loop run over UDP
// multicast (ttl=0, loopback) and finds, at every step, the core's state.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"
#include "telemetry_test_support.hpp"

namespace {

constexpr int kSteps = 400;  // 40 s of the pentagon at T0 = 0.1 s
constexpr int64_t kStartUtime = 1700000000000000;

void expect_pair_eq(const double (&got)[2], const double (&want)[2], const char* field, int step) {
  EXPECT_EQ(got[0], want[0]) << field << "[0] at step " << step;
  EXPECT_EQ(got[1], want[1]) << field << "[1] at step " << step;
}

TEST(TelemetryClosedLoop, SubscriberGetsEveryStepWithTheCoreState) {
  const std::string url = nasmc_test::test_url(7694);
  const std::string channel = nasmc_test::unique_channel("CLOSED_LOOP");
  nasmc_test::TelemetryCollector collector(url, channel);
  ASSERT_TRUE(collector.ok());

  nasmc_test::ClosedLoop loop(NASMC_NASMC);
  ASSERT_TRUE(loop.ok());
  std::vector<nasmc_test::StepSnapshot> steps;
  steps.reserve(kSteps);
  uint64_t sent = 0, dropped = 0;
  {
    nasmc::TelemetryOptions options;
    options.url = url;
    options.channel = channel;
    nasmc::TelemetryPublisher publisher(options);
    ASSERT_TRUE(publisher.ok()) << publisher.error();
    for (int k = 0; k < kSteps; ++k) {
      steps.push_back(loop.step());
      const auto& s = steps.back();
      ASSERT_TRUE(
          publisher.publish(kStartUtime + k * 100000, s.controller, s.input, s.output, 1e-6 * k));
      // Faster than real time, slow enough not to overrun socket buffers.
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    for (int i = 0; i < 200 && publisher.sent() < kSteps; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    sent = publisher.sent();
    dropped = publisher.dropped();
  }
  EXPECT_EQ(sent, static_cast<uint64_t>(kSteps));
  EXPECT_EQ(dropped, 0u);

  const auto got = collector.wait_for(kSteps, std::chrono::seconds(10));
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kSteps));
  EXPECT_EQ(collector.undecodable(), 0);

  // The weights must have moved, or comparing them would prove little.
  bool weights_moved = false;
  for (int k = 0; k < kSteps; ++k) {
    const nasmc_telemetry_t& m = got[k];
    const nasmc_test::StepSnapshot& s = steps[k];
    const nasmc_state& state = s.controller.state;
    ASSERT_EQ(m.sequence, k) << "sequence numbers must be contiguous";
    EXPECT_EQ(m.utime, kStartUtime + k * 100000);
    EXPECT_EQ(m.dropped, 0);
    EXPECT_EQ(m.mode, NASMC_NASMC);
    EXPECT_EQ(m.status, static_cast<int32_t>(s.output.status));
    EXPECT_EQ(m.controller_steps, static_cast<int64_t>(state.steps));
    EXPECT_EQ(m.step_time, 1e-6 * k);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(m.pose[i], s.input.pose[i]);
    expect_pair_eq(m.x, s.input.speed, "x", k);
    expect_pair_eq(m.ref_point, s.input.ref[0], "ref_point", k);
    expect_pair_eq(m.x_ref, s.output.x_ref, "x_ref", k);
    expect_pair_eq(m.e, s.output.e, "e", k);
    expect_pair_eq(m.S, s.output.s, "S", k);
    expect_pair_eq(m.u, s.output.u, "u", k);
    expect_pair_eq(m.u_delta, s.output.u_delta, "u_delta", k);
    expect_pair_eq(m.pose_error, s.output.pose_error, "pose_error", k);
    expect_pair_eq(m.f_hat, s.output.f_hat, "f_hat", k);
    expect_pair_eq(m.g_hat, s.output.g_hat, "g_hat", k);
    expect_pair_eq(m.delta_hat, s.output.delta_hat, "delta_hat", k);
    expect_pair_eq(m.Wg, state.w_g, "Wg", k);
    expect_pair_eq(m.accel_limit, s.output.accel_limit, "accel_limit", k);
    expect_pair_eq(m.max_accel, s.controller.settings.max_accel, "max_accel", k);
    EXPECT_EQ(m.delay_steps, s.output.delay_steps) << k;
    EXPECT_EQ(m.reference_rate, s.output.reference_rate) << k;
    EXPECT_EQ(m.reference_lag, s.output.reference_lag) << k;
    EXPECT_EQ(0, std::memcmp(m.Wf, state.w_f, sizeof m.Wf)) << "Wf at " << k;
    EXPECT_EQ(0, std::memcmp(m.Wdelta, state.w_delta, sizeof m.Wdelta)) << "Wdelta at " << k;
    if (k > 0 && std::memcmp(m.Wf, got[0].Wf, sizeof m.Wf) != 0) weights_moved = true;
  }
  EXPECT_TRUE(weights_moved);
  EXPECT_GT(got.back().controller_steps, got.front().controller_steps);
}

}  // namespace
