// telemetry_test_support.hpp - a closed loop of the core controller against
// the simulated Pioneer, driven step by step by the telemetry tests, and a
// subscriber that collects decoded telemetry on its own thread.
#ifndef NASMC_TELEMETRY_TEST_SUPPORT_HPP
#define NASMC_TELEMETRY_TEST_SUPPORT_HPP

#include <gtest/gtest.h>
#include <lcm/lcm.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"
#include "nasmc_telemetry_t.h"

namespace nasmc_test {

// Loopback multicast; a port of its own per test so that a robot or
// simulator publishing on the default port cannot disturb the counts.
inline std::string test_url(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

// A channel name no other process on the machine uses.
inline std::string unique_channel(const std::string& stem) {
  return "NASMC_TEST_" + stem + "_" + std::to_string(::getpid());
}

// What the controller held and produced at one step, copied out.
struct StepSnapshot {
  nasmc_input input;
  nasmc_output output;
  nasmc_controller controller;
};

class ClosedLoop {
 public:
  explicit ClosedLoop(nasmc_controller_type type = NASMC_NASMC) {
    nasmc_settings settings;
    nasmc_settings_default(&settings);
    settings.type = type;
    nasmc_error_info info;
    init_ok_ = nasmc_controller_init(&controller_, &settings, &info) == NASMC_OK;
    nasmc_plant_settings plant_settings;
    nasmc_plant_settings_default(&plant_settings);
    plant_settings.t0 = settings.t0;
    plant_settings.a = settings.a;
    char message[256];
    init_ok_ = init_ok_ && nasmc_plant_init(&plant_, &plant_settings, message, sizeof message) == 0;
    nasmc_trajectory_default(&trajectory_);
  }

  bool ok() const { return init_ok_; }
  const nasmc_controller& controller() const { return controller_; }

  // One sample: measure, control, apply. Returns a copy of everything.
  StepSnapshot step() {
    StepSnapshot snap{};
    nasmc_odometry odometry;
    nasmc_plant_measure(&plant_, &odometry);
    nasmc_input_fill(&snap.input, odometry.pose, odometry.speed, &trajectory_,
                     nasmc_plant_time(&plant_), controller_.settings.t0);
    nasmc_controller_step(&controller_, &snap.input, &snap.output);
    nasmc_plant_step(&plant_, snap.output.u);
    snap.controller = controller_;
    return snap;
  }

 private:
  nasmc_controller controller_;
  nasmc_plant plant_;
  nasmc_trajectory trajectory_;
  bool init_ok_ = false;
};

// Subscribes on construction; collects every decodable message.
class TelemetryCollector {
 public:
  TelemetryCollector(const std::string& url, const std::string& channel) {
    lcm_ = lcm_create(url.c_str());
    if (lcm_ == nullptr) return;
    subscription_ = lcm_subscribe(lcm_, channel.c_str(), &on_message, this);
    lcm_subscription_set_queue_capacity(subscription_, 100000);
    thread_ = std::thread([this] {
      while (!stop_.load()) lcm_handle_timeout(lcm_, 20);
    });
  }
  ~TelemetryCollector() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (lcm_ != nullptr) {
      lcm_unsubscribe(lcm_, subscription_);
      lcm_destroy(lcm_);
    }
  }
  bool ok() const { return lcm_ != nullptr; }

  // Waits until count messages arrived or the timeout passed.
  std::vector<nasmc_telemetry_t> wait_for(std::size_t count, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (messages_.size() >= count || std::chrono::steady_clock::now() > deadline)
          return messages_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  int undecodable() const { return undecodable_.load(); }

 private:
  static void on_message(const lcm_recv_buf_t* rbuf, const char*, void* user) {
    auto* self = static_cast<TelemetryCollector*>(user);
    nasmc_telemetry_t message;
    if (nasmc_telemetry_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &message) < 0) {
      ++self->undecodable_;
      return;
    }
    std::lock_guard<std::mutex> lock(self->mutex_);
    self->messages_.push_back(message);
  }

  lcm_t* lcm_ = nullptr;
  lcm_subscription_t* subscription_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> undecodable_{0};
  std::mutex mutex_;
  std::vector<nasmc_telemetry_t> messages_;
};

}  // namespace nasmc_test

#endif  // NASMC_TELEMETRY_TEST_SUPPORT_HPP
