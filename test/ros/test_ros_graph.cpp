// Closed-loop rostests of nasmc_node against pioneer_sim_node. One
// executable; each .test file picks its case with --gtest_filter and sets
// the private parameters below. Time is simulated (/clock from the
// simulator), deadlines are wall-clock so a stuck graph fails, not hangs.
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "nasmc/ControllerState.h"

namespace {

double param(const std::string& name, double fallback) {
  double v = fallback;
  ros::param::param("~" + name, v, fallback);
  return v;
}

// Waits (wall clock) until done() or the deadline; false on timeout.
template <typename F>
bool wait_for(F done, double wall_seconds) {
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < give_up) {
    if (done()) return true;
    ros::WallDuration(0.005).sleep();
  }
  return done();
}

// Accumulates one robot's tracking error from its ~state.
struct TrackingMonitor {
  std::mutex mutex;
  double settle_time = 50, end_time = 100;
  double sum_sq = 0, max_error = 0, last_time = 0;
  long samples = 0, non_finite = 0, beyond_limits = 0;
  double max_speed[2] = {0.75 + 1e-9, 1.745 + 1e-9};
  ros::Subscriber sub;

  void on_state(const nasmc::ControllerState::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(mutex);
    for (int i = 0; i < 2; ++i) {
      if (!std::isfinite(s->u[i])) ++non_finite;
      else if (std::fabs(s->u[i]) > max_speed[i]) ++beyond_limits;
    }
    if (s->mode != nasmc::ControllerState::MODE_RUNNING) return;
    last_time = s->trajectory_time;
    if (s->trajectory_time < settle_time || s->trajectory_time > end_time) return;
    sum_sq += s->position_error * s->position_error;
    max_error = std::max(max_error, s->position_error);
    ++samples;
  }
  bool finished() {
    std::lock_guard<std::mutex> lock(mutex);
    return last_time >= end_time;
  }
  double rms() {
    std::lock_guard<std::mutex> lock(mutex);
    return samples ? std::sqrt(sum_sq / samples) : INFINITY;
  }
};

}  // namespace

// Every robot named in ~state_topics tracks its reference: RMS position
// error of the control point between ~settle_time and ~end_time (trajectory
// time) below ~rms_bound, and every command finite and inside the limits.
TEST(Tracking, RmsErrorAfterSettleIsBounded) {
  ros::NodeHandle nh;
  std::vector<std::string> topics;
  ASSERT_TRUE(ros::param::get("~state_topics", topics)) << "set ~state_topics";
  const double bound = param("rms_bound", 0.05);
  std::vector<std::unique_ptr<TrackingMonitor>> robots;
  for (const std::string& topic : topics) {
    robots.emplace_back(new TrackingMonitor);
    TrackingMonitor* m = robots.back().get();
    m->settle_time = param("settle_time", 50);
    m->end_time = param("end_time", 100);
    m->sub = nh.subscribe(topic, 100, &TrackingMonitor::on_state, m);
  }
  const bool done = wait_for(
      [&] {
        for (auto& r : robots)
          if (!r->finished()) return false;
        return true;
      },
      param("wall_timeout", 120));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    TrackingMonitor& r = *robots[i];
    SCOPED_TRACE(topics[i]);
    EXPECT_TRUE(done) << "trajectory time reached only " << r.last_time << " s";
    EXPECT_GT(r.samples, 10 * (r.end_time - r.settle_time) * 0.9);
    EXPECT_LT(r.rms(), bound) << "max error " << r.max_error << " m";
    EXPECT_EQ(0, r.non_finite);
    EXPECT_EQ(0, r.beyond_limits);
    std::printf(
        "%s: RMS position error %.4f m (max %.4f m) over %ld steps "
        "between %.0f s and %.0f s\n",
        topics[i].c_str(), r.rms(), r.max_error, r.samples, r.settle_time, r.end_time);
  }
}

namespace {

// Sits between the simulator's odometry and the controller and breaks it on
// purpose; records every command the controller sends.
class FaultyRelay {
 public:
  enum class Mode { kPass, kDrop, kNonFinite, kBackwards };

  explicit FaultyRelay(ros::NodeHandle& nh) {
    out_ = nh.advertise<nav_msgs::Odometry>("relay_out", 20);
    in_ = nh.subscribe("relay_in", 20, &FaultyRelay::on_odometry, this,
                       ros::TransportHints().tcpNoDelay());
    cmd_ = nh.subscribe("cmd_vel", 100, &FaultyRelay::on_cmd, this,
                        ros::TransportHints().tcpNoDelay());
    state_ = nh.subscribe("state", 100, &FaultyRelay::on_state, this);
  }

  void set_mode(Mode m) {
    std::lock_guard<std::mutex> lock(mutex_);
    mode_ = m;
  }

  struct Command {
    double time, v, w;
  };

  std::mutex mutex_;
  Mode mode_ = Mode::kPass;
  double last_passed_stamp_ = -1;
  std::vector<Command> commands_;
  std::vector<nasmc::ControllerState> states_;
  long non_finite_commands_ = 0;

 private:
  void on_odometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    nav_msgs::Odometry copy = *msg;
    switch (mode_) {
      case Mode::kPass:
        last_passed_stamp_ = msg->header.stamp.toSec();
        out_.publish(copy);
        return;
      case Mode::kDrop: return;
      case Mode::kNonFinite:
        copy.pose.pose.position.x = std::nan("");
        copy.twist.twist.angular.z = INFINITY;
        out_.publish(copy);
        return;
      case Mode::kBackwards:
        // Old stamp and a pose 10 m away: taken as valid, it would wreck
        // the tracking error afterwards.
        copy.header.stamp = ros::Time(std::max(0.1, last_passed_stamp_ - 1.0));
        copy.pose.pose.position.x += 10.0;
        out_.publish(copy);
        return;
    }
  }
  void on_cmd(const geometry_msgs::Twist::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->angular.z)) ++non_finite_commands_;
    commands_.push_back({ros::Time::now().toSec(), msg->linear.x, msg->angular.z});
  }
  void on_state(const nasmc::ControllerState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    states_.push_back(*msg);
  }

  ros::Publisher out_;
  ros::Subscriber in_, cmd_, state_;
};

bool wait_sim_until(double sim_time, double wall_timeout) {
  return wait_for([&] { return ros::Time::now().toSec() >= sim_time; }, wall_timeout);
}

}  // namespace

// Odometry stops for 2 s: zero command within ~odom_timeout plus two
// periods, zero all through the gap, tracking resumes. Then non-finite and
// back-in-time odometry: never a non-finite command, zero while it lasts,
// and the rejected poses leave no trace in the tracking afterwards.
TEST(OdometryFaults, StopNonFiniteAndBackwards) {
  ros::NodeHandle nh;
  FaultyRelay relay(nh);
  const double t0 = param("t0", 0.1);
  const double timeout = param("odom_timeout", 0.15);
  const double wall = param("wall_timeout", 60);

  ASSERT_TRUE(wait_for([&] { return ros::Time::now().toSec() > 1.0; }, wall));
  const double start = ros::Time::now().toSec();
  ASSERT_TRUE(wait_sim_until(start + 20.0, wall));

  // 1. Odometry stops for 2 s.
  relay.set_mode(FaultyRelay::Mode::kDrop);
  const double gap_start = ros::Time::now().toSec();
  ASSERT_TRUE(wait_sim_until(gap_start + 2.0, wall));
  double last_stamp;
  {
    std::lock_guard<std::mutex> lock(relay.mutex_);
    last_stamp = relay.last_passed_stamp_;
  }
  relay.set_mode(FaultyRelay::Mode::kPass);
  const double gap_end = ros::Time::now().toSec();
  ASSERT_TRUE(wait_sim_until(gap_end + 3.0, wall));
  {
    std::lock_guard<std::mutex> lock(relay.mutex_);
    double first_zero = -1;
    long moving_in_gap = 0;
    for (const auto& c : relay.commands_) {
      if (c.time <= last_stamp + 1e-6 || c.time > gap_end) continue;
      const bool zero = c.v == 0 && c.w == 0;
      if (zero && first_zero < 0) first_zero = c.time;
      if (!zero && first_zero >= 0) ++moving_in_gap;
    }
    ASSERT_GE(first_zero, 0) << "no zero command while odometry was missing";
    EXPECT_LE(first_zero - last_stamp, timeout + 2 * t0 + 1e-6)
        << "zero came " << first_zero - last_stamp << " s after the last odometry";
    EXPECT_EQ(0, moving_in_gap) << "non-zero commands during the gap";
    bool resumed = false;
    for (const auto& c : relay.commands_)
      if (c.time > gap_end && c.time < gap_end + 1.0 && (c.v != 0 || c.w != 0)) resumed = true;
    EXPECT_TRUE(resumed) << "no motion within 1 s of odometry returning";
    std::printf("odometry gap: first zero %.3f s after the last odometry\n",
                first_zero - last_stamp);
  }

  // 2. Non-finite odometry for 0.5 s, then 3. stale-stamped odometry.
  const FaultyRelay::Mode faults[] = {FaultyRelay::Mode::kNonFinite, FaultyRelay::Mode::kBackwards};
  const uint8_t expected_fault[] = {nasmc::ControllerState::FAULT_NON_FINITE,
                                    nasmc::ControllerState::FAULT_BACKWARDS};
  for (int f = 0; f < 2; ++f) {
    SCOPED_TRACE(f == 0 ? "non-finite" : "backwards");
    const double fault_start = ros::Time::now().toSec();
    relay.set_mode(faults[f]);
    ASSERT_TRUE(wait_sim_until(fault_start + 0.5, wall));
    relay.set_mode(FaultyRelay::Mode::kPass);
    const double fault_end = ros::Time::now().toSec();
    ASSERT_TRUE(wait_sim_until(fault_end + 1.0, wall));
    std::lock_guard<std::mutex> lock(relay.mutex_);
    bool fault_reported = false;
    for (const auto& s : relay.states_) {
      const double t = s.header.stamp.toSec();
      if (t > fault_start + 2 * t0 && t < fault_end && s.odometry_fault == expected_fault[f]) {
        fault_reported = true;
        for (int i = 0; i < 2; ++i) EXPECT_EQ(0.0, s.u[i]);
      }
    }
    EXPECT_TRUE(fault_reported);
  }

  // Tracking after the faults: the rejected poses did not corrupt anything.
  const double check_from = ros::Time::now().toSec() + 10.0;
  ASSERT_TRUE(wait_sim_until(check_from + 10.0, wall));
  std::lock_guard<std::mutex> lock(relay.mutex_);
  EXPECT_EQ(0, relay.non_finite_commands_);
  long checked = 0;
  for (const auto& s : relay.states_) {
    if (s.header.stamp.toSec() < check_from) continue;
    ++checked;
    EXPECT_EQ(nasmc::ControllerState::MODE_RUNNING, s.mode);
    EXPECT_LT(s.position_error, 0.1);
    EXPECT_TRUE(std::isfinite(s.weight_norm_f) && std::isfinite(s.weight_norm_g) &&
                std::isfinite(s.weight_norm_delta));
  }
  EXPECT_GT(checked, 50);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "nasmc_rostest");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
