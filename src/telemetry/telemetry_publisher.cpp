// telemetry_publisher.cpp - the control loop fills a slot of a lock-free
// queue; a thread of the publisher's own encodes and sends it with LCM.
#include <lcm/lcm.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"
#include "spsc_queue.hpp"

namespace nasmc {

namespace {
// How long the publishing thread sleeps when the queue is empty: short
// against the 10 ms of a 100 Hz loop, long enough to cost no CPU.
constexpr std::chrono::milliseconds kIdleSleep{1};
}  // namespace

struct TelemetryPublisher::Impl {
  explicit Impl(const TelemetryOptions& opts) : options(opts), queue(opts.queue_capacity) {}

  TelemetryOptions options;
  telemetry::SpscQueue<nasmc_telemetry_t> queue;
  lcm_t* lcm = nullptr;
  std::string error;
  std::vector<uint8_t> encode_buffer;

  // Producer side (control loop).
  int64_t offered = 0;  // publish() calls: the sequence of the next sample
  std::atomic<uint64_t> queued{0};
  std::atomic<uint64_t> refused{0};  // queue full or LCM not open
  // Consumer side (publishing thread).
  std::atomic<uint64_t> sent{0};
  std::atomic<uint64_t> send_failed{0};

  std::atomic<bool> stopping{false};
  std::thread thread;

  void send(const nasmc_telemetry_t& message) {
    const int size = nasmc_telemetry_t_encode(encode_buffer.data(), 0,
                                              static_cast<int>(encode_buffer.size()), &message);
    if (size >= 0 && lcm_publish(lcm, options.channel.c_str(), encode_buffer.data(),
                                 static_cast<unsigned int>(size)) == 0) {
      sent.fetch_add(1, std::memory_order_relaxed);
    } else {
      send_failed.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void run() {
    for (;;) {
      // Read the flag before looking at the queue: once stopping is seen,
      // everything committed before it is visible and gets drained.
      const bool stop = stopping.load(std::memory_order_acquire);
      while (const nasmc_telemetry_t* message = queue.front()) {
        send(*message);
        queue.pop();
      }
      if (stop) return;
      std::this_thread::sleep_for(kIdleSleep);
    }
  }
};

TelemetryPublisher::TelemetryPublisher(const TelemetryOptions& options) : impl_(new Impl(options)) {
  Impl& d = *impl_;
  const nasmc_telemetry_t sizing_message{};  // fixed-size: any one will do
  d.encode_buffer.resize(static_cast<std::size_t>(nasmc_telemetry_t_encoded_size(&sizing_message)));
  if (options.channel.empty()) {
    d.error = "telemetry: empty LCM channel name";
    return;
  }
  d.lcm = lcm_create(options.url.c_str());
  if (d.lcm == nullptr) {
    d.error =
        "telemetry: cannot open LCM URL '" + options.url + "'; telemetry is off, control goes on";
    return;
  }
  d.thread = std::thread([&d] { d.run(); });
}

TelemetryPublisher::~TelemetryPublisher() {
  Impl& d = *impl_;
  if (d.thread.joinable()) {
    d.stopping.store(true, std::memory_order_release);
    d.thread.join();
  }
  if (d.lcm != nullptr) lcm_destroy(d.lcm);
}

int64_t wall_clock_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool TelemetryPublisher::ok() const { return impl_->lcm != nullptr; }

const std::string& TelemetryPublisher::error() const { return impl_->error; }

bool TelemetryPublisher::publish(int64_t utime, const nasmc_controller& controller,
                                 const nasmc_input& input, const nasmc_output& output,
                                 double step_time_s) {
  Impl& d = *impl_;
  const int64_t sequence = d.offered++;
  nasmc_telemetry_t* slot = d.lcm != nullptr ? d.queue.try_claim() : nullptr;
  if (slot == nullptr) {
    d.refused.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  fill_telemetry_message(utime, sequence, controller, input, output, step_time_s,
                         static_cast<int64_t>(dropped()), slot);
  d.queue.commit();
  d.queued.fetch_add(1, std::memory_order_relaxed);
  return true;
}

uint64_t TelemetryPublisher::queued() const {
  return impl_->queued.load(std::memory_order_relaxed);
}

uint64_t TelemetryPublisher::sent() const { return impl_->sent.load(std::memory_order_relaxed); }

uint64_t TelemetryPublisher::dropped() const {
  return impl_->refused.load(std::memory_order_relaxed) +
         impl_->send_failed.load(std::memory_order_relaxed);
}

}  // namespace nasmc
