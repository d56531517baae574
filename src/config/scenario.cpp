// Scenario files: the true robot, its disturbances, the trajectory and the
// metrics window. Every key is checked; an unknown one is an error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "nasmc/config.hpp"

namespace nasmc {
namespace {

void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                const std::string& section, const std::string& where) {
  if (!map.IsMap()) throw ConfigError(where + ": '" + section + "' must be a mapping");
  for (const auto& kv : map) {
    const std::string key =
        yaml_word(kv.first, section.empty() ? "a key" : "a key under " + section, where);
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(where + ": unknown key '" + (section.empty() ? key : section + "." + key) +
                        "' (allowed: " + list + ")");
    }
  }
}

std::string dotted(const std::string& section, const std::string& key) {
  return section.empty() ? key : section + "." + key;
}

double number(const YAML::Node& node, const std::string& key, const std::string& where) {
  const std::vector<double> v = yaml_numbers(node, key, where);
  if (v.size() != 1) throw ConfigError(where + ": '" + key + "' must be one number");
  return v[0];
}

// n numbers; a scalar is accepted for every entry when allow_scalar.
void numbers(const YAML::Node& node, const std::string& key, const std::string& where, int n,
             bool allow_scalar, double* out) {
  const std::vector<double> v = yaml_numbers(node, key, where);
  if (allow_scalar && v.size() == 1) {
    for (int i = 0; i < n; ++i) out[i] = v[0];
    return;
  }
  if (static_cast<int>(v.size()) != n) {
    std::ostringstream msg;
    msg << where << ": '" << key << "' must have " << n << " numbers, got " << v.size();
    throw ConfigError(msg.str());
  }
  for (int i = 0; i < n; ++i) out[i] = v[i];
}

void require(bool ok, const std::string& where, const std::string& key, const std::string& what) {
  if (!ok) throw ConfigError(where + ": '" + key + "' " + what);
}

// Path length of the Gerono lemniscate of half-width `size` (one period).
double lemniscate_length(double size) {
  const int n = 4000;
  double length = 0.0, px = 0.0, py = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const double x = size * std::sin(a), y = 0.5 * size * std::sin(2.0 * a);
    length += std::hypot(x - px, y - py);
    px = x;
    py = y;
  }
  return length;
}

void parse_theta(const YAML::Node& node, const std::string& key, const std::string& where,
                 nasmc_theta* theta) {
  if (node.IsScalar()) {
    const nasmc_theta* named = theta_by_robot_name(node.Scalar());
    if (named) {
      *theta = *named;
      return;
    }
  }
  numbers(node, key, where, 6, false, theta->theta);
}

}  // namespace

nasmc_trajectory parse_trajectory(const YAML::Node& node, const std::string& where) {
  const std::string sec = "trajectory";
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  if (!node || node.IsNull()) return t;
  check_keys(node,
             {"type", "size", "radius", "speed", "period", "center", "start", "heading", "points",
              "accel", "turn_rate", "turn_accel", "corner_accel"},
             sec, where);
  if (node["type"]) {
    const std::string type = yaml_word(node["type"], dotted(sec, "type"), where);
    t.type = nasmc_trajectory_type_from_name(type.c_str());
    require(t.type != NASMC_TRAJ_TYPE_COUNT, where, dotted(sec, "type"),
            "must be pentagon, circle, square, lemniscate, waypoints or identification (got '" +
                type + "')");
  }
  if (t.type == NASMC_TRAJ_CIRCLE) t.center[1] = t.radius;
  if (node["size"]) t.size = number(node["size"], dotted(sec, "size"), where);
  if (node["radius"]) {
    t.radius = number(node["radius"], dotted(sec, "radius"), where);
    if (t.type == NASMC_TRAJ_CIRCLE) t.center[1] = t.radius;
  }
  if (node["speed"]) t.speed = number(node["speed"], dotted(sec, "speed"), where);
  if (node["period"]) t.period = number(node["period"], dotted(sec, "period"), where);
  if (node["center"]) numbers(node["center"], dotted(sec, "center"), where, 2, false, t.center);
  if (node["start"]) numbers(node["start"], dotted(sec, "start"), where, 2, false, t.start);
  if (node["heading"]) t.heading = number(node["heading"], dotted(sec, "heading"), where);
  if (node["accel"]) t.accel = number(node["accel"], dotted(sec, "accel"), where);
  if (node["turn_rate"]) t.turn_rate = number(node["turn_rate"], dotted(sec, "turn_rate"), where);
  if (node["turn_accel"])
    t.turn_accel = number(node["turn_accel"], dotted(sec, "turn_accel"), where);
  if (node["corner_accel"])
    t.corner_accel = number(node["corner_accel"], dotted(sec, "corner_accel"), where);
  if (t.type == NASMC_TRAJ_LEMNISCATE && node["speed"] && !node["period"]) {
    require(t.speed > 0.0 && t.size > 0.0, where, dotted(sec, "speed"), "and size must be > 0");
    t.period = lemniscate_length(t.size) / t.speed;
  }
  if (node["points"]) {
    const YAML::Node& pts = node["points"];
    require(pts.IsSequence(), where, dotted(sec, "points"), "must be a list of [time, x, y]");
    require(pts.size() >= 1 && pts.size() <= NASMC_MAX_WAYPOINTS, where, dotted(sec, "points"),
            "must hold 1 to 256 points");
    t.waypoint_count = static_cast<int>(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double p[3];
      numbers(pts[i], dotted(sec, "points") + "[" + std::to_string(i) + "]", where, 3, false, p);
      t.waypoint_time[i] = p[0];
      t.waypoint[i][0] = p[1];
      t.waypoint[i][1] = p[2];
    }
  }
  require(t.type != NASMC_TRAJ_WAYPOINTS || node["points"], where, dotted(sec, "points"),
          "is needed for type waypoints");
  char message[160];
  if (nasmc_trajectory_validate(&t, message, sizeof(message)) != 0)
    throw ConfigError(where + ": " + message);
  return t;
}

namespace {

// The keys each trajectory type reads; the others would be silently unused.
const std::map<nasmc_trajectory_type, std::set<std::string>>& keys_by_type() {
  static const std::map<nasmc_trajectory_type, std::set<std::string>> keys = {
      {NASMC_TRAJ_PENTAGON, {"type", "size", "speed", "start", "heading", "corner_accel"}},
      {NASMC_TRAJ_SQUARE, {"type", "size", "speed", "start", "heading", "corner_accel"}},
      {NASMC_TRAJ_CIRCLE, {"type", "radius", "speed", "center"}},
      {NASMC_TRAJ_LEMNISCATE, {"type", "size", "speed", "period", "center"}},
      {NASMC_TRAJ_WAYPOINTS, {"type", "points", "corner_accel"}},
      {NASMC_TRAJ_IDENTIFICATION,
       {"type", "size", "speed", "accel", "turn_rate", "turn_accel", "center"}}};
  return keys;
}

std::string join(const std::set<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// Shortest decimal that parses back to exactly v, so a written scenario
// reruns bit for bit; no exponent in the range people write by hand.
std::string exact_number(double v) {
  const bool plain = v == 0 || (std::fabs(v) >= 1e-4 && std::fabs(v) < 1e15);
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (plain && std::strchr(buf, 'e')) continue;
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string exact_list(const double* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + exact_number(v[i]);
  return out + "]";
}

// Largest |heading rate| of the Gerono lemniscate over one period, per
// unit of w = 2 pi / period. With th = w t the velocity is
// s w (cos th, cos 2th) and the heading rate
// w (sin th cos 2th - 2 cos th sin 2th) / (cos^2 th + cos^2 2th): it does
// not depend on the size.
double lemniscate_peak_turn_per_w() {
  static const double peak = [] {
    double best = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double th = 2.0 * M_PI * i / n;
      const double num = std::sin(th) * std::cos(2 * th) - 2 * std::cos(th) * std::sin(2 * th);
      const double den = std::cos(th) * std::cos(th) + std::cos(2 * th) * std::cos(2 * th);
      best = std::max(best, std::fabs(num / den));
    }
    return best;
  }();
  return peak;
}

}  // namespace

void check_trajectory_keys(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsMap()) return;  // parse_trajectory names the shape
  nasmc_trajectory_type type = NASMC_TRAJ_PENTAGON;
  if (node["type"] && node["type"].IsScalar()) {
    type = nasmc_trajectory_type_from_name(node["type"].Scalar().c_str());
    if (type == NASMC_TRAJ_TYPE_COUNT) return;  // parse_trajectory names it
  }
  const std::set<std::string>& used = keys_by_type().at(type);
  const std::string type_name = nasmc_trajectory_type_name(type);
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    if (!used.count(key))
      throw ConfigError(where + ": key 'trajectory." + key + "' does not apply to type " +
                        type_name + " (its keys: " + join(used) + ")");
  }
  if (type == NASMC_TRAJ_LEMNISCATE && node["speed"] && node["period"])
    throw ConfigError(where +
                      ": 'trajectory.speed' and 'trajectory.period' both set the "
                      "lemniscate's period: give one of them");
}

std::string trajectory_speed_problem(const nasmc_trajectory& t, const double max_speed[2]) {
  // a relative margin so that a path exactly at the limit passes
  const auto above = [](double value, double limit) { return value > limit * (1.0 + 1e-9); };
  const std::string lin_limit = "the linear speed limit " + short_number(max_speed[0]) + " m/s";
  const std::string ang_limit = "the angular speed limit " + short_number(max_speed[1]) + " rad/s";
  switch (t.type) {
    case NASMC_TRAJ_PENTAGON:
    case NASMC_TRAJ_SQUARE:
      if (above(t.speed, max_speed[0]))
        return "trajectory.speed " + short_number(t.speed) + " m/s is above " + lin_limit;
      return "";
    case NASMC_TRAJ_CIRCLE:
      if (above(t.speed, max_speed[0]))
        return "trajectory.speed " + short_number(t.speed) + " m/s is above " + lin_limit;
      if (above(t.speed / t.radius, max_speed[1]))
        return "the circle turns at speed/radius = " + short_number(t.speed / t.radius) +
               " rad/s (trajectory.speed " + short_number(t.speed) + " m/s, radius " +
               short_number(t.radius) + " m), above " + ang_limit;
      return "";
    case NASMC_TRAJ_LEMNISCATE: {
      const double w = 2.0 * M_PI / t.period;
      const double peak_speed = std::sqrt(2.0) * t.size * w;  // at the crossing
      const double peak_turn = lemniscate_peak_turn_per_w() * w;
      const std::string shape =
          " (size " + short_number(t.size) + " m, period " + short_number(t.period) + " s)";
      if (above(peak_speed, max_speed[0]))
        return "the lemniscate's peak path speed " + short_number(peak_speed) + " m/s" + shape +
               " is above " + lin_limit;
      if (above(peak_turn, max_speed[1]))
        return "the lemniscate's peak heading rate " + short_number(peak_turn) + " rad/s" + shape +
               " is above " + ang_limit;
      return "";
    }
    case NASMC_TRAJ_IDENTIFICATION:
      // its peaks stay within speed and turn_rate by construction
      if (above(t.speed, max_speed[0]))
        return "trajectory.speed " + short_number(t.speed) + " m/s is above " + lin_limit;
      if (above(t.turn_rate, max_speed[1]))
        return "trajectory.turn_rate " + short_number(t.turn_rate) + " rad/s is above " + ang_limit;
      return "";
    case NASMC_TRAJ_WAYPOINTS:
      for (int i = 1; i < t.waypoint_count; ++i) {
        const double speed = std::hypot(t.waypoint[i][0] - t.waypoint[i - 1][0],
                                        t.waypoint[i][1] - t.waypoint[i - 1][1]) /
                             (t.waypoint_time[i] - t.waypoint_time[i - 1]);
        if (above(speed, max_speed[0]))
          return "trajectory.points[" + std::to_string(i) + "] is reached at " +
                 short_number(speed) + " m/s from the point before, above " + lin_limit;
      }
      return "";
    default: return "";
  }
}

std::string scenario_to_yaml(const Scenario& sc, const std::string& description) {
  std::ostringstream y;
  YAML::Emitter text;
  text << YAML::DoubleQuoted << description;
  y << "description: " << text.c_str() << "\n"
    << "duration: " << exact_number(sc.duration) << "\n"
    << "sample_time: " << exact_number(sc.sample_time) << "\n"
    << "seed: " << sc.seed << "\n"
    << "initial_pose: " << exact_list(sc.plant.initial_pose, 3) << "\n";
  const nasmc_trajectory& t = sc.trajectory;
  y << "trajectory:\n  type: " << nasmc_trajectory_type_name(t.type) << "\n";
  switch (t.type) {
    case NASMC_TRAJ_PENTAGON:
    case NASMC_TRAJ_SQUARE:
      y << "  size: " << exact_number(t.size) << "\n  speed: " << exact_number(t.speed)
        << "\n  start: " << exact_list(t.start, 2) << "\n  heading: " << exact_number(t.heading)
        << "\n";
      if (t.corner_accel > 0.0) y << "  corner_accel: " << exact_number(t.corner_accel) << "\n";
      break;
    case NASMC_TRAJ_CIRCLE:
      y << "  radius: " << exact_number(t.radius) << "\n  speed: " << exact_number(t.speed)
        << "\n  center: " << exact_list(t.center, 2) << "\n";
      break;
    case NASMC_TRAJ_LEMNISCATE:
      y << "  size: " << exact_number(t.size) << "\n  period: " << exact_number(t.period)
        << "\n  center: " << exact_list(t.center, 2) << "\n";
      break;
    case NASMC_TRAJ_IDENTIFICATION:
      y << "  size: " << exact_number(t.size) << "\n  speed: " << exact_number(t.speed)
        << "\n  accel: " << exact_number(t.accel) << "\n  turn_rate: " << exact_number(t.turn_rate)
        << "\n  turn_accel: " << exact_number(t.turn_accel)
        << "\n  center: " << exact_list(t.center, 2) << "\n";
      break;
    case NASMC_TRAJ_WAYPOINTS:
      y << "  points:\n";
      for (int i = 0; i < t.waypoint_count; ++i) {
        const double p[3] = {t.waypoint_time[i], t.waypoint[i][0], t.waypoint[i][1]};
        y << "    - " << exact_list(p, 3) << "\n";
      }
      if (t.corner_accel > 0.0) y << "  corner_accel: " << exact_number(t.corner_accel) << "\n";
      break;
    default: break;
  }
  const nasmc_plant_settings& p = sc.plant;
  y << "plant:\n";
  const char* robot = nullptr;
  for (int r = 0; r < NASMC_ROBOT_COUNT; ++r) {
    const nasmc_theta* th = nasmc_robot_theta(static_cast<nasmc_robot_id>(r));
    bool same = true;
    for (int i = 0; i < 6; ++i) same = same && th->theta[i] == p.theta.theta[i];
    if (same) robot = nasmc_robot_name(static_cast<nasmc_robot_id>(r));
  }
  if (robot) y << "  robot: " << robot << "\n";
  else y << "  theta: " << exact_list(p.theta.theta, 6) << "\n";
  y << "  a: " << exact_number(p.a) << "\n"
    << "  max_speed: " << exact_list(p.max_speed, 2) << "\n"
    << "  max_accel: " << exact_list(p.max_accel, 2) << "\n"
    << "  delay_steps: " << p.delay_steps << "\n"
    << "  pose_update: " << (p.pose_from_new_speed ? "new_speed" : "previous_speed") << "\n"
    << "  slip_std: " << exact_number(p.slip_std) << "\n"
    << "  speed_noise_std: " << exact_list(p.speed_noise_std, 2) << "\n"
    << "  speed_bias: " << exact_list(p.speed_bias, 2) << "\n"
    << "  odometry_noise_std: " << exact_list(p.odometry_noise_std, 3) << "\n";
  if (p.load_change_count > 0) {
    y << "  load_changes:\n";
    for (int i = 0; i < p.load_change_count; ++i)
      y << "    - {time: " << exact_number(p.load_changes[i].time)
        << ", theta_scale: " << exact_list(p.load_changes[i].theta_scale, 6) << "}\n";
  }
  y << "metrics:\n  settle_time: " << exact_number(sc.settle_time) << "\n";
  if (sc.controller && !sc.controller.IsNull()) {
    YAML::Emitter section;
    section.SetDoublePrecision(17);
    section << YAML::Flow << sc.controller;
    y << "controller: " << section.c_str() << "\n";
  }
  return y.str();
}

namespace {

// duration, sample_time, seed and initial_pose.
void parse_run_keys(const YAML::Node& root, const std::string& where, Scenario& sc) {
  if (root["duration"]) sc.duration = number(root["duration"], "duration", where);
  require(sc.duration > 0.0 && sc.duration <= 1.0e6, where, "duration", "must be in (0, 1e6] s");
  if (root["sample_time"]) sc.sample_time = number(root["sample_time"], "sample_time", where);
  require(sc.sample_time >= 1e-4 && sc.sample_time <= 10.0, where, "sample_time",
          "must be in [1e-4, 10] s");
  if (root["seed"]) {
    const double seed = number(root["seed"], "seed", where);
    require(seed >= 0.0 && seed == std::floor(seed) && seed < 9.0e15, where, "seed",
            "must be a non-negative whole number");
    sc.seed = static_cast<unsigned long long>(seed);
  }
  if (root["initial_pose"])
    numbers(root["initial_pose"], "initial_pose", where, 3, false, sc.plant.initial_pose);
}

void parse_odometry_noise(const YAML::Node& node, const std::string& where,
                          nasmc_plant_settings& p) {
  const std::vector<double> v = yaml_numbers(node, "plant.odometry_noise_std", where);
  require(v.size() == 1 || v.size() == 3, where, "plant.odometry_noise_std",
          "must be one number (position, m) or [position m, heading rad, speed]");
  p.odometry_noise_std[0] = v[0];
  if (v.size() == 3) {
    p.odometry_noise_std[1] = v[1];
    p.odometry_noise_std[2] = v[2];
  }
}

void parse_load_changes(const YAML::Node& lcs, const std::string& where, nasmc_plant_settings& p) {
  require(lcs.IsSequence(), where, "plant.load_changes", "must be a list of {time, theta_scale}");
  require(lcs.size() <= NASMC_PLANT_MAX_LOAD_CHANGES, where, "plant.load_changes",
          "holds at most 16 entries");
  p.load_change_count = static_cast<int>(lcs.size());
  for (std::size_t i = 0; i < lcs.size(); ++i) {
    const std::string key = "plant.load_changes[" + std::to_string(i) + "]";
    check_keys(lcs[i], {"time", "theta_scale"}, key, where);
    require(lcs[i]["time"] && lcs[i]["theta_scale"], where, key, "needs both time and theta_scale");
    p.load_changes[i].time = number(lcs[i]["time"], key + ".time", where);
    numbers(lcs[i]["theta_scale"], key + ".theta_scale", where, 6, false,
            p.load_changes[i].theta_scale);
  }
}

// The plant: section; nasmc_plant_init checks the result as a whole.
void parse_plant(const YAML::Node& pl, const std::string& where, nasmc_plant_settings& p) {
  const std::string sec = "plant";
  check_keys(pl,
             {"theta", "robot", "a", "max_speed", "max_accel", "delay_steps", "pose_update",
              "slip_std", "speed_noise_std", "speed_bias", "odometry_noise_std", "load_changes"},
             sec, where);
  if (pl["robot"]) {
    const std::string name = yaml_word(pl["robot"], "plant.robot", where);
    const nasmc_theta* th = theta_by_robot_name(name);
    require(th != nullptr, where, "plant.robot", "is not a known robot (got '" + name + "')");
    p.theta = *th;
  }
  if (pl["theta"]) parse_theta(pl["theta"], "plant.theta", where, &p.theta);
  if (pl["a"]) p.a = number(pl["a"], "plant.a", where);
  if (pl["max_speed"]) numbers(pl["max_speed"], "plant.max_speed", where, 2, false, p.max_speed);
  if (pl["max_accel"]) numbers(pl["max_accel"], "plant.max_accel", where, 2, false, p.max_accel);
  if (pl["delay_steps"]) {
    const double d = number(pl["delay_steps"], "plant.delay_steps", where);
    require(d >= 0 && d <= NASMC_PLANT_MAX_DELAY && d == std::floor(d), where, "plant.delay_steps",
            "must be a whole number in [0, 32]");
    p.delay_steps = static_cast<int>(d);
  }
  if (pl["pose_update"]) {
    const std::string mode = yaml_word(pl["pose_update"], "plant.pose_update", where);
    require(mode == "previous_speed" || mode == "new_speed", where, "plant.pose_update",
            "must be previous_speed or new_speed (got '" + mode + "')");
    p.pose_from_new_speed = mode == "new_speed";
  }
  if (pl["slip_std"]) p.slip_std = number(pl["slip_std"], "plant.slip_std", where);
  if (pl["speed_noise_std"])
    numbers(pl["speed_noise_std"], "plant.speed_noise_std", where, 2, true, p.speed_noise_std);
  if (pl["speed_bias"]) numbers(pl["speed_bias"], "plant.speed_bias", where, 2, true, p.speed_bias);
  if (pl["odometry_noise_std"]) parse_odometry_noise(pl["odometry_noise_std"], where, p);
  if (pl["load_changes"]) parse_load_changes(pl["load_changes"], where, p);
}

// metrics: and controller:, then the path's speed against both robots' limits.
void parse_metrics_and_controller(const YAML::Node& root, const std::string& where, Scenario& sc) {
  if (root["metrics"]) {
    check_keys(root["metrics"], {"settle_time"}, "metrics", where);
    if (root["metrics"]["settle_time"])
      sc.settle_time = number(root["metrics"]["settle_time"], "metrics.settle_time", where);
  }
  require(sc.settle_time >= 0.0 && sc.settle_time < sc.duration, where, "metrics.settle_time",
          "must be in [0, duration)");
  nasmc_settings probe;  // the controller this scenario would run, at defaults
  nasmc_settings_default(&probe);
  if (root["controller"]) {
    sc.controller = root["controller"];
    // One clock for plant and controller: T0 is the scenario's.
    if (sc.controller.IsMap() && sc.controller["sample_time"])
      throw ConfigError(where +
                        ": 'controller.sample_time' cannot differ from the plant's; "
                        "set 'sample_time' at the top of the scenario");
    // Check it now so a typo fails at load time, not mid-run.
    apply_controller_yaml(sc.controller, &probe, where + " (controller)");
    validate_or_throw(probe, where + " (controller)");
  }
  // A path faster than the robot or the controller may go measures the
  // clamp, not the controller: refuse it.
  std::string problem = trajectory_speed_problem(sc.trajectory, sc.plant.max_speed);
  if (!problem.empty()) throw ConfigError(where + ": " + problem + " (plant.max_speed)");
  problem = trajectory_speed_problem(sc.trajectory, probe.max_speed);
  if (!problem.empty())
    throw ConfigError(where + ": " + problem + " (controller limits.max_speed)");
}

Scenario parse_scenario_checked(const YAML::Node& root, const std::string& where) {
  Scenario sc;
  nasmc_plant_settings_default(&sc.plant);
  nasmc_trajectory_default(&sc.trajectory);
  if (!root.IsMap()) throw ConfigError(where + ": a scenario must be a YAML mapping");
  check_keys(root,
             {"description", "duration", "sample_time", "seed", "initial_pose", "trajectory",
              "plant", "metrics", "controller"},
             "", where);
  parse_run_keys(root, where, sc);
  check_trajectory_keys(root["trajectory"], where);
  sc.trajectory = parse_trajectory(root["trajectory"], where);

  nasmc_plant_settings& p = sc.plant;
  p.t0 = sc.sample_time;
  p.seed = sc.seed;
  if (root["plant"]) parse_plant(root["plant"], where, p);
  char message[160];
  nasmc_plant scratch;  // plant init is the one validator of plant settings
  if (nasmc_plant_init(&scratch, &p, message, sizeof(message)) != 0)
    throw ConfigError(where + ": " + message);

  parse_metrics_and_controller(root, where, sc);
  return sc;
}

}  // namespace

Scenario parse_scenario(const YAML::Node& root, const std::string& where) {
  try {
    return parse_scenario_checked(root, where);
  } catch (const YAML::Exception& e) {  // a shape the checks missed
    throw ConfigError(where + ": " + e.what());
  }
}

Scenario load_scenario(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the scenario file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  Scenario sc = parse_scenario(root, path);
  sc.path = path;
  std::string stem = path.substr(path.find_last_of('/') + 1);
  const std::size_t dot = stem.rfind('.');
  sc.name = dot == std::string::npos ? stem : stem.substr(0, dot);
  return sc;
}

}  // namespace nasmc
