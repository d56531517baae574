// The message filler, the wire encoding and the publisher's failure modes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"
#include "telemetry_test_support.hpp"

namespace {

// A controller, input and output in which every number differs, so that a
// field copied from the wrong place cannot pass.
struct DistinctStep {
  nasmc_controller controller{};
  nasmc_input input{};
  nasmc_output output{};

  DistinctStep() {
    double v = 1.0;
    auto next = [&v] { return v += 0.125; };
    controller.settings.type = NASMC_ADAPTIVE;
    controller.settings.f_structure = NASMC_F_PLAIN;
    controller.settings.adaptation_law = NASMC_LAW_GRADIENT;
    controller.settings.a = 0.2;
    for (auto& row : controller.state.w_f)
      for (double& w : row) w = next();
    for (double& w : controller.state.w_g) w = next();
    for (auto& row : controller.state.w_delta)
      for (double& w : row) w = next();
    controller.state.steps = 4242;
    for (double& p : input.pose) p = next();
    for (double& s : input.speed) s = next();
    for (auto& r : input.ref)
      for (double& c : r) c = next();
    double* outputs[] = {output.u,         output.x_ref,      output.x_ref_next, output.e,
                         output.s,         output.pose_error, output.f_hat,      output.g_hat,
                         output.delta_hat, output.u_delta};
    for (double* o : outputs) {
      o[0] = next();
      o[1] = next();
    }
    output.surface_energy = next();
    output.weight_norm_f = next();
    output.weight_norm_g = next();
    output.weight_norm_delta = next();
    controller.settings.max_accel[0] = next();
    controller.settings.max_accel[1] = next();
    output.accel_limit[0] = next();
    output.accel_limit[1] = next();
    output.delay_steps = 3;
    output.reference_rate = next();
    output.reference_lag = next();
    output.status = NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_G_CLAMPED;
  }
};

TEST(TelemetryMessage, FillCopiesEveryFieldOfTheStep) {
  const DistinctStep step;
  nasmc_telemetry_t m{};
  nasmc::fill_telemetry_message(123456789, 17, step.controller, step.input, step.output, 0.00125, 3,
                                &m);
  EXPECT_EQ(m.utime, 123456789);
  EXPECT_EQ(m.sequence, 17);
  EXPECT_EQ(m.mode, NASMC_ADAPTIVE);
  EXPECT_EQ(m.f_structure, NASMC_F_PLAIN);
  EXPECT_EQ(m.adaptation_law, NASMC_LAW_GRADIENT);
  EXPECT_EQ(m.status, NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_G_CLAMPED);
  EXPECT_EQ(m.controller_steps, 4242);
  EXPECT_EQ(m.dropped, 3);
  EXPECT_EQ(m.step_time, 0.00125);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.pose[i], step.input.pose[i]);
  const double psi = step.input.pose[2];
  EXPECT_DOUBLE_EQ(m.point[0], step.input.pose[0] + 0.2 * std::cos(psi));
  EXPECT_DOUBLE_EQ(m.point[1], step.input.pose[1] + 0.2 * std::sin(psi));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(m.ref_point[i], step.input.ref[0][i]);
    EXPECT_EQ(m.ref_point_next[i], step.input.ref[1][i]);
    EXPECT_EQ(m.pose_error[i], step.output.pose_error[i]);
    EXPECT_EQ(m.x[i], step.input.speed[i]);
    EXPECT_EQ(m.x_ref[i], step.output.x_ref[i]);
    EXPECT_EQ(m.x_ref_next[i], step.output.x_ref_next[i]);
    EXPECT_EQ(m.e[i], step.output.e[i]);
    EXPECT_EQ(m.S[i], step.output.s[i]);
    EXPECT_EQ(m.u[i], step.output.u[i]);
    EXPECT_EQ(m.u_delta[i], step.output.u_delta[i]);
    EXPECT_EQ(m.f_hat[i], step.output.f_hat[i]);
    EXPECT_EQ(m.g_hat[i], step.output.g_hat[i]);
    EXPECT_EQ(m.delta_hat[i], step.output.delta_hat[i]);
    EXPECT_EQ(m.Wg[i], step.controller.state.w_g[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(m.Wf[i][j], step.controller.state.w_f[i][j]);
      EXPECT_EQ(m.Wdelta[i][j], step.controller.state.w_delta[i][j]);
    }
  }
  EXPECT_EQ(m.surface_energy, step.output.surface_energy);
  EXPECT_EQ(m.weight_norm[0], step.output.weight_norm_f);
  EXPECT_EQ(m.weight_norm[1], step.output.weight_norm_g);
  EXPECT_EQ(m.weight_norm[2], step.output.weight_norm_delta);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(m.max_accel[i], step.controller.settings.max_accel[i]);
    EXPECT_EQ(m.accel_limit[i], step.output.accel_limit[i]);
  }
  EXPECT_EQ(m.delay_steps, 3);
  EXPECT_EQ(m.reference_rate, step.output.reference_rate);
  EXPECT_EQ(m.reference_lag, step.output.reference_lag);
}

TEST(TelemetryMessage, EncodingRoundTripsBitForBit) {
  const DistinctStep step;
  nasmc_telemetry_t sent{};
  nasmc::fill_telemetry_message(-5, 1LL << 40, step.controller, step.input, step.output, 1e-300, 0,
                                &sent);
  std::vector<uint8_t> wire(static_cast<std::size_t>(nasmc_telemetry_t_encoded_size(&sent)));
  ASSERT_EQ(nasmc_telemetry_t_encode(wire.data(), 0, static_cast<int>(wire.size()), &sent),
            static_cast<int>(wire.size()));
  nasmc_telemetry_t back{};
  ASSERT_EQ(nasmc_telemetry_t_decode(wire.data(), 0, static_cast<int>(wire.size()), &back),
            static_cast<int>(wire.size()));
  std::vector<uint8_t> again(wire.size());
  nasmc_telemetry_t_encode(again.data(), 0, static_cast<int>(again.size()), &back);
  EXPECT_EQ(wire, again);
  EXPECT_EQ(back.sequence, 1LL << 40);
  EXPECT_EQ(back.step_time, 1e-300);
  // A truncated buffer must be refused, not read past its end.
  EXPECT_LT(nasmc_telemetry_t_decode(wire.data(), 0, static_cast<int>(wire.size()) - 1, &back), 0);
}

TEST(TelemetryPublisher, UnopenableUrlIsAWarningAndEverySampleIsDropped) {
  const DistinctStep step;
  for (const char* url : {"nosuchprovider://anywhere", "udpm://300.1.2.3:7667"}) {
    nasmc::TelemetryOptions options;
    options.url = url;
    nasmc::TelemetryPublisher publisher(options);
    EXPECT_FALSE(publisher.ok()) << url;
    EXPECT_NE(publisher.error().find(url), std::string::npos) << url;
    for (int i = 0; i < 10; ++i)
      EXPECT_FALSE(publisher.publish(i, step.controller, step.input, step.output, 0.0));
    EXPECT_EQ(publisher.queued(), 0u);
    EXPECT_EQ(publisher.sent(), 0u);
    EXPECT_EQ(publisher.dropped(), 10u);
  }
}

TEST(TelemetryPublisher, EmptyChannelIsRefusedLikeABadUrl) {
  nasmc::TelemetryOptions options;
  options.url = nasmc_test::test_url(7691);
  options.channel = "";
  nasmc::TelemetryPublisher publisher(options);
  EXPECT_FALSE(publisher.ok());
  EXPECT_FALSE(publisher.error().empty());
}

TEST(TelemetryPublisher, FullQueueDropsAndCountsWithoutBlocking) {
  constexpr int kSamples = 50000;
  const DistinctStep step;
  nasmc::TelemetryOptions options;
  options.url = nasmc_test::test_url(7692);
  options.channel = nasmc_test::unique_channel("FLOOD");
  options.queue_capacity = 2;
  nasmc::TelemetryPublisher publisher(options);
  ASSERT_TRUE(publisher.ok()) << publisher.error();

  int accepted = 0;
  double slowest_publish_s = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kSamples; ++i) {
    const auto before = std::chrono::steady_clock::now();
    accepted += publisher.publish(i, step.controller, step.input, step.output, 0.0) ? 1 : 0;
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
    if (took > slowest_publish_s) slowest_publish_s = took;
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A publish() that waited for the network would take at least one send
  // per sample; the flood outruns the publishing thread by far instead.
  EXPECT_GT(kSamples - accepted, 0);
  EXPECT_EQ(publisher.queued(), static_cast<uint64_t>(accepted));
  EXPECT_LT(total_s, 2.0);
  EXPECT_LT(slowest_publish_s, 0.05);

  for (int i = 0;
       i < 500 && publisher.sent() + publisher.dropped() < static_cast<uint64_t>(kSamples); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(publisher.sent() + publisher.dropped(), static_cast<uint64_t>(kSamples));
  EXPECT_EQ(publisher.sent(), static_cast<uint64_t>(accepted));
  EXPECT_EQ(publisher.dropped(), static_cast<uint64_t>(kSamples - accepted));
}

TEST(TelemetryPublisher, DropsShowAsSequenceGapsAndInTheDroppedField) {
  const DistinctStep step;
  const std::string url = nasmc_test::test_url(7693);
  const std::string channel = nasmc_test::unique_channel("GAPS");
  nasmc_test::TelemetryCollector collector(url, channel);
  ASSERT_TRUE(collector.ok());
  nasmc::TelemetryOptions options;
  options.url = url;
  options.channel = channel;
  options.queue_capacity = 4;
  uint64_t accepted = 0;
  {
    nasmc::TelemetryPublisher publisher(options);
    ASSERT_TRUE(publisher.ok());
    // Bursts of 20 into a queue of 4, with a pause for the thread to drain.
    for (int burst = 0; burst < 5; ++burst) {
      for (int i = 0; i < 20; ++i)
        accepted +=
            publisher.publish(burst * 20 + i, step.controller, step.input, step.output, 0.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }  // the destructor drains the queue
  const auto got = collector.wait_for(accepted, std::chrono::seconds(5));
  ASSERT_EQ(got.size(), accepted);
  ASSERT_LT(accepted, 100u);
  int64_t previous = -1;
  for (const auto& m : got) {
    ASSERT_GT(m.sequence, previous);
    // Everything between two received samples was dropped in publish().
    EXPECT_EQ(m.dropped, m.sequence - static_cast<int64_t>(&m - &got[0]));
    previous = m.sequence;
  }
}

}  // namespace
