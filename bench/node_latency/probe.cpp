// Latency and period probe for nasmc_node (bench/node_latency/run).
//
// mode "latency": every 1/rate s publishes one nav_msgs/Odometry on
// ctrl/odom and, half a period apart, the same pose on relay/odom (which
// path goes first alternates), and times odometry publish -> Twist receipt
// on ctrl/cmd_vel and relay/cmd_vel (steady clock, one process, so both ends
// read the same clock). The pose comes from the C plant driven by the
// controller's own commands, so the controller runs a real closed loop.
// Each reply is matched to the odometry that caused it, not by order: the
// relay echoes the stamp; for nasmc_node the ~state of the same step (same
// command, odometry stamp = state stamp - odometry_age) names it, so a lost
// message cannot shift every later match.
//
// mode "period": odometry at `rate` on ctrl/odom only; records the arrival
// time of every ctrl/cmd_vel and reports |period - expected_period|.
//
// Results go to ~out as JSON; nothing is printed that the driver parses.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "nasmc/ControllerState.h"
#include "nasmc/plant.h"

namespace {

int64_t steady_ns() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

void sleep_until_ns(int64_t deadline) {
  timespec t;
  t.tv_sec = static_cast<time_t>(deadline / 1000000000);
  t.tv_nsec = static_cast<long>(deadline % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

struct Summary {
  size_t n = 0;
  double min = 0, median = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

// Nearest-rank percentiles, in microseconds.
Summary summarise(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
  };
  s.min = v.front();
  s.max = v.back();
  s.median = rank(0.5);
  s.p99 = rank(0.99);
  s.p999 = rank(0.999);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

std::string json(const Summary& s) {
  char text[320];
  std::snprintf(text, sizeof text,
                "{\"n\": %zu, \"min_us\": %.3f, \"median_us\": %.3f, "
                "\"p99_us\": %.3f, \"p999_us\": %.3f, \"max_us\": %.3f, "
                "\"mean_us\": %.3f}",
                s.n, s.min, s.median, s.p99, s.p999, s.max, s.mean);
  return text;
}

// Replies of one path (controller or relay). Guarded by `mutex`.
struct Path {
  std::vector<int64_t> published_ns;  // by odometry index; -1: not sent yet
  std::vector<char> answered;
  std::vector<double> latency_us;  // measured samples only
  uint64_t unmatched = 0;          // after the warm-up: a reply that no odometry explains
  uint64_t duplicate = 0;          // a second reply to the same odometry
  uint64_t warmup_replies = 0;
  int64_t last_sent = -1;
};

struct PendingCommand {
  double u[2];
  int64_t received_ns;
};
struct PendingState {
  double u[2];
  int64_t odometry_stamp_ns;
};

std::mutex mutex;
Path ctrl, relay;
std::deque<PendingCommand> ctrl_pending;  // nasmc_node commands not yet explained
// States read before their command (two connections, no order between them).
std::deque<PendingState> state_pending;
std::vector<int64_t> ctrl_arrivals_ns;
double last_command[2] = {0, 0};
int64_t measure_from = 0;  // first odometry index that counts
int64_t stamp0_ns = 0, period_ns = 0;
bool latency_mode = true;
std::atomic<bool> collecting_arrivals{false};

// Index of the odometry stamped `stamp_ns` (stamps are nominal, exactly one
// period apart), or -1.
int64_t index_of_stamp(int64_t stamp_ns, const Path& p) {
  const int64_t offset = stamp_ns - stamp0_ns;
  const int64_t k = (offset + period_ns / 2) / period_ns;
  if (offset < -period_ns / 2 || k >= static_cast<int64_t>(p.published_ns.size())) return -1;
  return k;
}

void answer(Path* p, int64_t k, int64_t received_ns) {
  if (k < 0 || p->published_ns[k] < 0) {
    if (p->last_sent >= measure_from) ++p->unmatched;
    return;
  }
  if (p->answered[k]) {
    ++p->duplicate;
    return;
  }
  p->answered[k] = 1;
  if (k >= measure_from)
    p->latency_us.push_back(1e-3 * static_cast<double>(received_ns - p->published_ns[k]));
  else ++p->warmup_replies;
}

// A relay echoes the odometry stamp in angular.x (s) and angular.y (ns).
bool echoed_stamp(const geometry_msgs::Twist& t, int64_t* stamp_ns) {
  if (t.angular.x <= 0) return false;
  *stamp_ns = static_cast<int64_t>(t.angular.x) * 1000000000 + static_cast<int64_t>(t.angular.y);
  return true;
}

void on_ctrl_cmd(const geometry_msgs::Twist::ConstPtr& msg) {
  const int64_t now = steady_ns();
  std::lock_guard<std::mutex> lock(mutex);
  last_command[0] = msg->linear.x;
  last_command[1] = msg->angular.z;
  if (collecting_arrivals) ctrl_arrivals_ns.push_back(now);
  if (!latency_mode) return;
  int64_t stamp;
  if (echoed_stamp(*msg, &stamp)) {  // the A/A check puts a relay here
    answer(&ctrl, index_of_stamp(stamp, ctrl), now);
    return;
  }
  // nasmc_node's Twist carries no stamp: the ~state message of the same
  // step names the odometry it used.
  for (auto it = state_pending.begin(); it != state_pending.end(); ++it) {
    if (it->u[0] == msg->linear.x && it->u[1] == msg->angular.z) {
      const int64_t used = it->odometry_stamp_ns;
      state_pending.erase(state_pending.begin(), it + 1);
      answer(&ctrl, index_of_stamp(used, ctrl), now);
      return;
    }
  }
  ctrl_pending.push_back({{msg->linear.x, msg->angular.z}, now});
  if (ctrl_pending.size() > 1000) ctrl_pending.pop_front();
}

void on_ctrl_state(const nasmc::ControllerState::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex);
  if (msg->mode != nasmc::ControllerState::MODE_RUNNING) return;
  // state.u is the command sent in that step, the same doubles as the Twist.
  auto it = ctrl_pending.begin();
  while (it != ctrl_pending.end() && !(it->u[0] == msg->u[0] && it->u[1] == msg->u[1])) ++it;
  const int64_t stamp =
      static_cast<int64_t>(msg->header.stamp.toNSec()) - std::llround(1e9 * msg->odometry_age);
  if (it == ctrl_pending.end()) {
    state_pending.push_back({{msg->u[0], msg->u[1]}, stamp});
    if (state_pending.size() > 1000) state_pending.pop_front();
    return;
  }
  const int64_t received = it->received_ns;
  ctrl_pending.erase(ctrl_pending.begin(), it + 1);  // older ones: zero commands
  answer(&ctrl, index_of_stamp(stamp, ctrl), received);
}

void on_relay_cmd(const geometry_msgs::Twist::ConstPtr& msg) {
  const int64_t now = steady_ns();
  std::lock_guard<std::mutex> lock(mutex);
  int64_t stamp;
  if (echoed_stamp(*msg, &stamp)) answer(&relay, index_of_stamp(stamp, relay), now);
  else if (relay.last_sent >= measure_from) ++relay.unmatched;
}

nav_msgs::Odometry odometry_of(const nasmc_odometry& o, int64_t stamp_ns) {
  nav_msgs::Odometry m;
  m.header.stamp.fromNSec(static_cast<uint64_t>(stamp_ns));
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = o.pose[0];
  m.pose.pose.position.y = o.pose[1];
  m.pose.pose.orientation.z = std::sin(0.5 * o.pose[2]);
  m.pose.pose.orientation.w = std::cos(0.5 * o.pose[2]);
  m.twist.twist.linear.x = o.speed[0];
  m.twist.twist.angular.z = o.speed[1];
  return m;
}

bool wait_for_graph(const std::vector<ros::Publisher>& pubs,
                    const std::vector<ros::Subscriber>& subs, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end) {
    bool ready = true;
    for (const auto& p : pubs) ready = ready && p.getNumSubscribers() > 0;
    for (const auto& s : subs) ready = ready && s.getNumPublishers() > 0;
    if (ready) return true;
    ros::WallDuration(0.05).sleep();
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "latency_probe");
  ros::NodeHandle nh, pnh("~");
  std::string mode, out;
  double rate = 100.0, expected_period = 0.1;
  int samples = 10000, warmup = 500;
  pnh.param<std::string>("mode", mode, "latency");
  pnh.param<std::string>("out", out, "node_latency_probe.json");
  std::string order;  // controller_first | relay_first | alternate
  pnh.param<std::string>("order", order, "alternate");
  pnh.param("rate", rate, 100.0);
  pnh.param("samples", samples, 10000);
  pnh.param("warmup", warmup, 500);
  pnh.param("expected_period", expected_period, 0.1);
  latency_mode = mode == "latency";
  if (!latency_mode && mode != "period") {
    ROS_FATAL("~mode must be latency or period");
    return 2;
  }
  period_ns = static_cast<int64_t>(std::llround(1e9 / rate));
  measure_from = warmup;

  // The probe's own receive side: TCP_NODELAY on both subscriptions, as
  // nasmc_node and the relay ask for it on their odometry subscriptions.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  ros::Publisher ctrl_pub = nh.advertise<nav_msgs::Odometry>("ctrl/odom", 20);
  ros::Subscriber ctrl_sub = nh.subscribe("ctrl/cmd_vel", 100, on_ctrl_cmd, hints);
  ros::Subscriber state_sub;
  bool match_by_state = false;  // false when a relay stands in for nasmc_node
  pnh.param("match_by_state", match_by_state, true);
  ros::Publisher relay_pub;
  ros::Subscriber relay_sub;
  std::vector<ros::Publisher> pubs = {ctrl_pub};
  std::vector<ros::Subscriber> subs = {ctrl_sub};
  if (latency_mode) {
    relay_pub = nh.advertise<nav_msgs::Odometry>("relay/odom", 20);
    relay_sub = nh.subscribe("relay/cmd_vel", 100, on_relay_cmd, hints);
    pubs.push_back(relay_pub);
    subs.push_back(relay_sub);
    if (match_by_state) {
      state_sub = nh.subscribe("ctrl/nasmc_node/state", 100, on_ctrl_state, hints);
      subs.push_back(state_sub);
    }
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!wait_for_graph(pubs, subs, 30.0)) {
    ROS_FATAL("probe: controller/relay did not connect within 30 s");
    return 3;
  }
  ros::WallDuration(0.5).sleep();  // let every link finish its handshake

  nasmc_plant_settings ps;
  nasmc_plant_settings_default(&ps);
  ps.t0 = 1.0 / rate;
  nasmc_plant plant;
  char message[200];
  if (nasmc_plant_init(&plant, &ps, message, sizeof message) != 0) {
    ROS_FATAL("plant: %s", message);
    return 2;
  }

  // In period mode `samples` counts command periods after the warm-up. In
  // latency mode up to 10% more are sent to make up for lost replies.
  const int64_t total = latency_mode ? warmup + samples + samples / 10 : 1 << 30;
  if (latency_mode) {
    for (Path* p : {&ctrl, &relay}) {
      p->published_ns.assign(static_cast<size_t>(total), -1);
      p->answered.assign(static_cast<size_t>(total), 0);
    }
  }
  stamp0_ns = static_cast<int64_t>(ros::Time::now().toNSec());
  const int64_t start = steady_ns() + period_ns;
  int64_t sent = 0;
  for (int64_t k = 0; k < total && ros::ok(); ++k) {
    if (!latency_mode && k == warmup) collecting_arrivals = true;
    if (!latency_mode && collecting_arrivals) {
      std::lock_guard<std::mutex> lock(mutex);
      if (ctrl_arrivals_ns.size() > static_cast<size_t>(samples)) break;
    }
    if (latency_mode) {
      std::lock_guard<std::mutex> lock(mutex);
      if (ctrl.latency_us.size() >= static_cast<size_t>(samples) &&
          relay.latency_us.size() >= static_cast<size_t>(samples))
        break;
    }
    double command[2];
    {
      std::lock_guard<std::mutex> lock(mutex);
      command[0] = last_command[0];
      command[1] = last_command[1];
    }
    nasmc_plant_step(&plant, command);
    nasmc_odometry o;
    nasmc_plant_measure(&plant, &o);
    // Nominal stamps: exactly one period apart whatever the probe's own
    // jitter, so nasmc_node's "one step per T0/2" rule never skips one.
    const nav_msgs::Odometry msg = odometry_of(o, stamp0_ns + k * period_ns);

    auto send_ctrl = [&](int64_t at) {
      sleep_until_ns(at);
      if (latency_mode) {
        // Before publish(): the reply may arrive before publish() returns.
        std::lock_guard<std::mutex> lock(mutex);
        ctrl.published_ns[k] = steady_ns();
        ctrl.last_sent = k;
      }
      ctrl_pub.publish(msg);
    };
    auto send_relay = [&](int64_t at) {
      sleep_until_ns(at);
      {
        std::lock_guard<std::mutex> lock(mutex);
        relay.published_ns[k] = steady_ns();
        relay.last_sent = k;
      }
      relay_pub.publish(msg);
    };
    // The two paths half a period apart, so that they never compete for the
    // CPU; which goes first is a setting, to show the slot does not matter.
    const int64_t slot = start + k * period_ns;
    const bool relay_first = order == "relay_first" || (order == "alternate" && k % 2 == 1);
    if (!latency_mode) {
      send_ctrl(slot);
    } else if (relay_first) {
      send_relay(slot);
      send_ctrl(slot + period_ns / 2);
    } else {
      send_ctrl(slot);
      send_relay(slot + period_ns / 2);
    }
    ++sent;
  }
  sleep_until_ns(steady_ns() + 200000000);  // last replies
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    ROS_FATAL("cannot write %s", out.c_str());
    return 4;
  }
  std::fprintf(f,
               "{\n  \"mode\": \"%s\",\n  \"rate_hz\": %.6g,\n  \"sent\": %lld,\n"
               "  \"warmup\": %d,\n  \"order\": \"%s\",\n",
               mode.c_str(), rate, static_cast<long long>(sent), warmup, order.c_str());
  if (latency_mode) {
    auto path_json = [&](const char* name, const Path& p, bool last) {
      // Odometry sent after the warm-up that never got its reply.
      std::string lost;
      long long lost_count = 0;
      for (int64_t k = measure_from; k <= p.last_sent; ++k) {
        if (p.answered[k]) continue;
        if (++lost_count <= 40) lost += (lost.empty() ? "" : ", ") + std::to_string(k);
      }
      std::fprintf(f,
                   "  \"%s\": {\"latency\": %s, \"unmatched\": %llu, "
                   "\"duplicate\": %llu, \"lost\": %lld, \"lost_first_indices\": [%s], "
                   "\"warmup_replies\": %llu}%s\n",
                   name, json(summarise(p.latency_us)).c_str(),
                   static_cast<unsigned long long>(p.unmatched),
                   static_cast<unsigned long long>(p.duplicate), lost_count, lost.c_str(),
                   static_cast<unsigned long long>(p.warmup_replies), last ? "" : ",");
    };
    path_json("controller", ctrl, false);
    path_json("relay", relay, true);
  } else {
    std::vector<double> deviation_us, period_us;
    for (size_t i = 1; i < ctrl_arrivals_ns.size(); ++i) {
      const double d = 1e-3 * static_cast<double>(ctrl_arrivals_ns[i] - ctrl_arrivals_ns[i - 1]);
      period_us.push_back(d);
      deviation_us.push_back(std::fabs(d - 1e6 * expected_period));
    }
    std::fprintf(f,
                 "  \"expected_period_s\": %.6g,\n  \"period\": %s,\n"
                 "  \"abs_deviation\": %s\n",
                 expected_period, json(summarise(period_us)).c_str(),
                 json(summarise(deviation_us)).c_str());
  }
  std::fprintf(f, "}\n");
  std::fclose(f);
  return 0;
}
