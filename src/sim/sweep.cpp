// Random sweep scenarios, their runs and the corner bounds (sweep.hpp).
#include "nasmc/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace nasmc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A uniform stream from (seed, index) alone: splitmix64 of the plant,
// started from both mixed so that neighbouring indices share nothing.
class Draw {
 public:
  Draw(std::uint64_t seed, int index)
      : state_(seed * 0x9E3779B97F4A7C15ull ^
               (static_cast<std::uint64_t>(index) + 1) * 0xD1B54A32D192ED03ull) {
    nasmc_rng_next(&state_);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * nasmc_rng_uniform(&state_); }
  int integer(int lo, int hi) {  // lo..hi inclusive
    const int n = hi - lo + 1;
    return std::min(hi, lo + static_cast<int>(nasmc_rng_uniform(&state_) * n));
  }
  std::uint64_t bits() { return nasmc_rng_next(&state_); }

 private:
  std::uint64_t state_;
};

// Rounded to 1/per_unit (a power of ten): the nearest double to that
// decimal, so a written file reads back as drawn.
double round_to(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

void draw_polygon(Draw& d, double speed, nasmc_trajectory* t, std::string* what) {
  const bool pentagon = d.uniform(0, 1) < 0.5;
  t->type = pentagon ? NASMC_TRAJ_PENTAGON : NASMC_TRAJ_SQUARE;
  t->size = round_to(d.uniform(1.0, 3.0), 100);
  t->speed = speed;
  t->start[0] = t->start[1] = 0.0;
  t->heading = round_to(d.uniform(0.0, 2 * kPi), 1000);
  *what = std::string(pentagon ? "pentagon" : "square") + " side " + fmt("%.2f", t->size) +
          " m at " + fmt("%.3f", speed) + " m/s";
}

void draw_circle(Draw& d, double speed, nasmc_trajectory* t, std::string* what) {
  t->type = NASMC_TRAJ_CIRCLE;
  t->radius = round_to(d.uniform(0.8, 2.5), 100);
  t->speed = speed;
  t->center[0] = 0.0;
  t->center[1] = t->radius;
  *what = "circle radius " + fmt("%.2f", t->radius) + " m at " + fmt("%.3f", speed) + " m/s";
}

void draw_lemniscate(Draw& d, double peak_speed, nasmc_trajectory* t, std::string* what) {
  t->type = NASMC_TRAJ_LEMNISCATE;
  t->size = round_to(d.uniform(1.0, 2.5), 100);
  // peak path speed sqrt(2) size w at the crossing; the period is rounded
  // up so the peak stays at or below the drawn speed
  t->period = std::ceil(2 * kPi * std::sqrt(2.0) * t->size / peak_speed * 100) / 100;
  t->center[0] = t->center[1] = 0.0;
  *what = "lemniscate half-width " + fmt("%.2f", t->size) + " m, period " + fmt("%.2f", t->period) +
          " s (peak " + fmt("%.3f", peak_speed) + " m/s)";
}

void draw_waypoints(Draw& d, double speed, double duration, nasmc_trajectory* t,
                    std::string* what) {
  t->type = NASMC_TRAJ_WAYPOINTS;
  constexpr double kBox = 3.0;  // |x|, |y| <= kBox [m]
  double x = 0, y = 0, time = 0, heading = d.uniform(0.0, 2 * kPi);
  int n = 0, pauses = 0;
  t->waypoint_time[n] = 0;
  t->waypoint[n][0] = t->waypoint[n][1] = 0;
  ++n;
  while (time < duration && n < NASMC_MAX_WAYPOINTS) {
    if (n > 1 && d.uniform(0, 1) < 0.15) {  // a pause at the point
      time = round_to(time + d.uniform(2.0, 6.0), 100);
      ++pauses;
    } else {
      constexpr double kMaxTurn = 150.0 * kPi / 180.0;
      const double length = d.uniform(0.8, 2.5);
      double turn = d.uniform(-kMaxTurn, kMaxTurn);
      double nx = x + length * std::cos(heading + turn), ny = y + length * std::sin(heading + turn);
      if (std::fabs(nx) > kBox || std::fabs(ny) > kBox) {
        // turn back towards the middle, but no sharper than the others
        const double back = std::atan2(-y, -x) + d.uniform(-0.8, 0.8) - heading;
        turn = std::max(-kMaxTurn, std::min(kMaxTurn, std::atan2(std::sin(back), std::cos(back))));
        nx = x + length * std::cos(heading + turn);
        ny = y + length * std::sin(heading + turn);
      }
      heading += turn;
      nx = round_to(nx, 1000);
      ny = round_to(ny, 1000);
      // leg time rounded up: the leg's speed stays at or below the drawn one
      time = std::ceil((time + std::hypot(nx - x, ny - y) / speed) * 100) / 100;
      x = nx;
      y = ny;
    }
    t->waypoint_time[n] = time;
    t->waypoint[n][0] = x;
    t->waypoint[n][1] = y;
    ++n;
  }
  t->waypoint_count = n;
  *what = "waypoints: " + std::to_string(n) + " points at " + fmt("%.3f", speed) + " m/s, " +
          std::to_string(pauses) + " pauses";
}

}  // namespace

const char* sweep_class_name(SweepClass c) {
  switch (c) {
    case SweepClass::kPolygon: return "polygon";
    case SweepClass::kCircle: return "circle";
    case SweepClass::kLemniscate: return "lemniscate";
    case SweepClass::kWaypoints: return "waypoints";
    default: return "unknown";
  }
}

namespace {
const char* const kModeName[] = {"not_told", "told", "not_told_blended", "told_blended"};
}  // namespace

const char* sweep_mode_name(SweepMode m) { return kModeName[static_cast<int>(m)]; }

bool sweep_mode_from_name(const std::string& name, SweepMode* mode) {
  for (int m = 0; m < 4; ++m)
    if (name == kModeName[m]) {
      *mode = static_cast<SweepMode>(m);
      return true;
    }
  return false;
}

// The order of the draws is part of the definition: changing it changes
// every case of every seed.
SweepCase draw_sweep_case(std::uint64_t seed, int index) {
  SweepCase c;
  c.seed = seed;
  c.index = index;
  c.klass = static_cast<SweepClass>(index % static_cast<int>(SweepClass::kCount));
  Draw d(seed, index);

  Scenario& sc = c.scenario;
  sc.duration = kSweepDuration;
  sc.sample_time = 0.1;
  sc.settle_time = kSweepSettleTime;
  sc.seed = d.bits() % 1000000000000000ull;  // parse_scenario takes < 9e15
  nasmc_plant_settings_default(&sc.plant);
  nasmc_plant_settings& p = sc.plant;
  p.t0 = sc.sample_time;
  p.seed = sc.seed;

  const auto robot = static_cast<nasmc_robot_id>(d.integer(0, NASMC_ROBOT_COUNT - 1));
  p.theta = *nasmc_robot_theta(robot);
  c.robot = nasmc_robot_name(robot);

  c.path_speed = round_to(d.uniform(0.1, 0.5), 1000);
  nasmc_trajectory_default(&sc.trajectory);
  std::string path;
  switch (c.klass) {
    case SweepClass::kPolygon: draw_polygon(d, c.path_speed, &sc.trajectory, &path); break;
    case SweepClass::kCircle: draw_circle(d, c.path_speed, &sc.trajectory, &path); break;
    case SweepClass::kLemniscate: draw_lemniscate(d, c.path_speed, &sc.trajectory, &path); break;
    default: draw_waypoints(d, c.path_speed, sc.duration, &sc.trajectory, &path); break;
  }

  p.max_accel[0] = round_to(d.uniform(0.3, 1.0), 1000);
  p.max_accel[1] = round_to(d.uniform(1.745, 5.0), 1000);
  p.delay_steps = d.integer(0, 3);

  p.load_change_count = 1;
  nasmc_load_change& load = p.load_changes[0];
  load.time = round_to(d.uniform(20.0, 130.0), 10);
  for (double& s : load.theta_scale) s = 1.0;
  load.theta_scale[0] = round_to(d.uniform(0.7, 2.5), 100);
  load.theta_scale[1] = round_to(d.uniform(0.7, 2.5), 100);

  p.slip_std = round_to(d.uniform(0.0, 0.001), 1e6);
  p.speed_bias[0] = round_to(d.uniform(-0.02, 0.02), 1e4);
  p.speed_bias[1] = round_to(d.uniform(-0.02, 0.02), 1e4);
  p.speed_noise_std[0] = round_to(d.uniform(0.0, 0.004), 1e5);
  p.speed_noise_std[1] = round_to(d.uniform(0.0, 0.01), 1e5);
  p.odometry_noise_std[0] = round_to(d.uniform(0.0, 0.002), 1e5);
  p.odometry_noise_std[1] = round_to(d.uniform(0.0, 0.004), 1e5);
  p.odometry_noise_std[2] = round_to(d.uniform(0.0, 0.004), 1e5);

  // The base behind the path's start, facing along it, then offset.
  double start[2];
  nasmc_trajectory_eval(&sc.trajectory, 0.0, start);
  const double heading = nasmc_trajectory_heading(&sc.trajectory, 0.0);
  p.initial_pose[0] = round_to(start[0] - p.a * std::cos(heading) + d.uniform(-0.3, 0.3), 1e4);
  p.initial_pose[1] = round_to(start[1] - p.a * std::sin(heading) + d.uniform(-0.3, 0.3), 1e4);
  p.initial_pose[2] = round_to(heading + d.uniform(-0.5, 0.5), 1e4);

  std::ostringstream s;
  s << path << "; " << c.robot << "; firmware " << fmt("%.3f", p.max_accel[0]) << " m/s^2, "
    << fmt("%.3f", p.max_accel[1]) << " rad/s^2, delay " << p.delay_steps << "; load x"
    << fmt("%.2f", load.theta_scale[0]) << "/x" << fmt("%.2f", load.theta_scale[1]) << " at "
    << fmt("%.1f", load.time) << " s; slip " << fmt("%.2f", 1e3 * p.slip_std) << " mm, bias ["
    << fmt("%.4f", p.speed_bias[0]) << ", " << fmt("%.4f", p.speed_bias[1]) << "], noise ["
    << fmt("%.4f", p.speed_noise_std[0]) << ", " << fmt("%.4f", p.speed_noise_std[1])
    << "], odometry [" << fmt("%.4f", p.odometry_noise_std[0]) << ", "
    << fmt("%.4f", p.odometry_noise_std[1]) << ", " << fmt("%.4f", p.odometry_noise_std[2]) << "]";
  c.summary = s.str();
  sc.name = "sweep_s" + std::to_string(seed) + "_" + std::to_string(index);
  return c;
}

Scenario sweep_scenario(const SweepCase& c, SweepMode mode) {
  Scenario sc = c.scenario;
  sc.name = "sweep_s" + std::to_string(c.seed) + "_" + std::to_string(c.index) + "_" +
            sweep_mode_name(mode);
  sc.path = sc.name;
  const bool told = mode == SweepMode::kTold || mode == SweepMode::kToldBlended;
  if (told) {
    // the drawn limits are multiples of 1e-3: %.3f is exact
    sc.controller =
        YAML::Load("{limits: {max_accel: [" + fmt("%.3f", c.scenario.plant.max_accel[0]) + ", " +
                   fmt("%.3f", c.scenario.plant.max_accel[1]) +
                   "]}, delay_steps: " + std::to_string(c.scenario.plant.delay_steps) + "}");
  } else {
    sc.controller = YAML::Node();
  }
  if (mode == SweepMode::kNotToldBlended || mode == SweepMode::kToldBlended) {
    nasmc_settings defaults;
    nasmc_settings_default(&defaults);
    const double limit = told ? c.scenario.plant.max_accel[0] : defaults.max_accel[0];
    const bool corners = c.klass == SweepClass::kPolygon || c.klass == SweepClass::kWaypoints;
    if (corners) sc.trajectory.corner_accel = kSweepCornerShare * limit;
  }
  return sc;
}

namespace {

// theta in effect at `time`: the base, or the last load change by then.
nasmc_theta theta_at(const nasmc_plant_settings& p, double time) {
  nasmc_theta theta = p.theta;
  for (int i = 0; i < p.load_change_count; ++i)
    if (p.load_changes[i].time <= time + 1e-9)
      for (int j = 0; j < 6; ++j)
        theta.theta[j] = p.theta.theta[j] * p.load_changes[i].theta_scale[j];
  return theta;
}

// Counts what run_closed_loop's metrics do not: time within 20 mm after
// settle, commands faster than the controller's own rate limit, what the
// controller ended up believing about the robot, and how low its g_hat went
// against the robot's g = T0/theta (after the load changes).
class SweepObserver : public StepObserver {
 public:
  SweepObserver(const Scenario& sc, const nasmc_settings& s)
      : settle_(sc.settle_time - 0.5 * sc.sample_time),
        max_step_{s.max_accel[0] * s.t0, s.max_accel[1] * s.t0},
        max_speed_{s.max_speed[0], s.max_speed[1]},
        plant_(sc.plant),
        g_min_(nasmc_settings_g_min(&s)) {}

  void on_step(const StepRecord& r) override {
    const nasmc_output& o = r.output;
    for (int i = 0; i < 2; ++i) {
      const double excess = std::max(std::fabs(o.u[i] - u_prev_[i]) - max_step_[i],
                                     std::fabs(o.u[i]) - max_speed_[i]);
      // a relative margin for the rounding of the limits themselves
      if (std::isfinite(o.u[i]) && excess > 1e-9 * max_speed_[i]) {
        if (run.rate_violations++ == 0) {
          run.first_violation_step = r.step;
          run.first_violation_status = o.status;
        }
        run.worst_violation = std::max(run.worst_violation, excess);
      }
      u_prev_[i] = o.u[i];
    }
    if (r.time >= settle_) {
      ++after_;
      if (r.position_error <= kSweepWithinM) ++within_;
    }
    run.max_reference_lag = std::max(run.max_reference_lag, o.reference_lag);
    if (r.time >= kSweepGHatFrom - 0.5 * plant_.t0) {
      const nasmc_theta theta = theta_at(plant_, r.time);
      for (int i = 0; i < 2; ++i) {
        const double g = plant_.t0 / theta.theta[i];
        if (!std::isfinite(o.g_hat[i]) || !(g > 0)) continue;
        run.min_g_hat_ratio[i] = std::min(run.min_g_hat_ratio[i], o.g_hat[i] / g);
        if (g > kSweepGHatCollapse * g_min_ && o.g_hat[i] <= kSweepGHatOnFloor * g_min_)
          run.g_hat_on_floor_s[i] += plant_.t0;
      }
    }
    run.final_delay_steps = o.delay_steps;
    run.final_accel_limit[0] = o.accel_limit[0];
    run.final_accel_limit[1] = o.accel_limit[1];
  }
  double share_within() const { return after_ > 0 ? static_cast<double>(within_) / after_ : 0; }

  SweepRun run;

 private:
  double settle_;
  double max_step_[2], max_speed_[2];
  double u_prev_[2] = {0, 0};
  long after_ = 0, within_ = 0;
  nasmc_plant_settings plant_;
  double g_min_;
};

}  // namespace

SweepRun run_sweep(const Scenario& scenario, nasmc_controller_type type,
                   const std::string& config_path) {
  return run_sweep(scenario, settings_for_scenario(scenario, config_path, type));
}

SweepRun run_sweep(const Scenario& scenario, const nasmc_settings& s) {
  SweepObserver observer(scenario, s);
  const Metrics m = run_closed_loop(scenario, s, &observer);
  SweepRun r = observer.run;
  r.metrics = m;
  r.share_within = observer.share_within();
  r.limit_cycle = r.share_within < kSweepLimitCycleShare;
  return r;
}

namespace {

// The most |cos x| and |sin x| reach for x within h of beta.
double most_cos(double beta, double h) {
  if (h >= kPi / 2) return 1.0;
  const double lo = beta - h, hi = beta + h;
  // |cos| peaks at multiples of pi
  if (std::floor(hi / kPi) > std::floor(lo / kPi) || std::fmod(lo, kPi) == 0) return 1.0;
  return std::max(std::fabs(std::cos(lo)), std::fabs(std::cos(hi)));
}
double most_sin(double beta, double h) { return most_cos(beta - kPi / 2, h); }

// P_n of sweep.hpp, grown one sample at a time; along the direction at
// beta from the straight's heading, or any direction if beta < 0.
class Reach {
 public:
  Reach(const nasmc_plant_settings& p, const nasmc_theta& theta, double path_speed, double beta)
      : t0_(p.t0), a_(p.a), path_speed_(path_speed), v_max_(p.max_speed[0]), beta_(beta) {
    const double* th = theta.theta;
    gain_[0] = p.t0 / th[0];
    gain_[1] = p.t0 / th[1];
    pole_[0] = std::fabs(1.0 - th[3] * gain_[0]);
    // -theta5 v w: at most |theta5| v_max |w| more per sample
    pole_[1] = std::fabs(1.0 - th[5] * gain_[1]) + gain_[1] * std::fabs(th[4]) * v_max_;
    cross_ = gain_[0] * std::fabs(th[2]);  // theta3 w^2
    for (int i = 0; i < 2; ++i) step_[i] = p.max_accel[i] * p.t0;
    cap_[0] = 2 * p.max_speed[0];  // from full forward to full reverse
    cap_[1] = p.max_speed[1];      // w was 0 on the straight
  }
  double operator()(long n) {
    while (static_cast<long>(position_.size()) <= n) {
      const long m = static_cast<long>(position_.size()) - 1;
      // y_m = pole y_{m-1} + gain c_m (+ cross terms), the command c_m at
      // most (m + 1) A T0 off the straight run's
      const double w_before = speed_[1];
      speed_[1] = std::min(cap_[1], pole_[1] * speed_[1] + gain_[1] * (m + 1) * step_[1]);
      speed_[0] = std::min(cap_[0], pole_[0] * speed_[0] + gain_[0] * (m + 1) * step_[0] +
                                        cross_ * w_before * w_before);
      double off = std::hypot(speed_[0], a_ * speed_[1]);
      // v moves r along the heading, w across it: along the jump only
      // their shares, for any heading turned so far
      if (beta_ >= 0)
        off = std::min(off, most_cos(beta_, heading_) * speed_[0] +
                                most_sin(beta_, heading_) * a_ * speed_[1]);
      const double w = heading_ * path_speed_ + off;
      heading_ += t0_ * speed_[1];  // turned before sample m + 1
      position_.push_back(position_.back() + t0_ * w);
    }
    return position_[n];
  }

 private:
  double t0_, a_, path_speed_, v_max_, beta_;
  double gain_[2], pole_[2], step_[2], cap_[2], cross_;
  double speed_[2] = {0, 0};  // bounds of |v - V|, |w| over the sample
  double heading_ = 0;        // bound of |psi - psi_before|
  std::vector<double> position_{0.0};
};

}  // namespace

double reach_off_straight(const nasmc_plant_settings& plant, const nasmc_theta& theta,
                          double path_speed, long samples, double beta) {
  return Reach(plant, theta, path_speed, beta)(samples);
}

double control_point_accel_envelope(const nasmc_plant_settings& p) {
  // theta4, theta6 <= 0 (no top rate) would make it infinite; 1e-3 keeps
  // it finite and the bounds it gives valid (they only shrink with it)
  const double th4 = std::max(p.theta.theta[3], 1e-3), th6 = std::max(p.theta.theta[5], 1e-3);
  const double a = p.a, w_max = p.max_speed[1];
  return std::hypot(p.max_accel[0] / th4, a * p.max_accel[1] / th6) +
         w_max * std::hypot(p.max_speed[0], a * w_max);
}

namespace {

struct Jump {
  double time;          // [s]
  double gap;           // time to the next jump [s]
  double size;          // |v_out - v_in| [m/s]
  double turn;          // angle between v_in and v_out [rad]; 0 if either is zero
  double speed_before;  // |v_in| [m/s]
  double beta;          // angle between v_in and v_out - v_in [rad]; -1 if v_in is zero
};

double angle_between(double ax, double ay, double bx, double by) {
  if (std::hypot(ax, ay) == 0 || std::hypot(bx, by) == 0) return 0;
  return std::fabs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
}

std::vector<Jump> velocity_jumps(const Scenario& sc) {
  std::vector<Jump> jumps;
  const nasmc_trajectory& t = sc.trajectory;
  if (t.type == NASMC_TRAJ_PENTAGON || t.type == NASMC_TRAJ_SQUARE) {
    const int n = t.type == NASMC_TRAJ_PENTAGON ? 5 : 4;
    const double turn = 2 * kPi / n, side_time = t.size / t.speed;
    for (int j = 1; j * side_time < sc.duration; ++j)
      jumps.push_back({j * side_time, side_time, 2 * t.speed * std::sin(turn / 2), turn, t.speed,
                       kPi / 2 + turn / 2});
  } else if (t.type == NASMC_TRAJ_WAYPOINTS) {
    const int n = t.waypoint_count;
    // velocity of leg i (from point i to i + 1); zero before and after
    auto leg = [&](int i, double v[2]) {
      v[0] = v[1] = 0;
      if (i < 0 || i + 1 >= n) return;
      const double dt = t.waypoint_time[i + 1] - t.waypoint_time[i];
      v[0] = (t.waypoint[i + 1][0] - t.waypoint[i][0]) / dt;
      v[1] = (t.waypoint[i + 1][1] - t.waypoint[i][1]) / dt;
    };
    for (int i = 1; i < n; ++i) {
      double in[2], out[2];
      leg(i - 1, in);
      leg(i, out);
      const double gap = i + 1 < n ? t.waypoint_time[i + 1] - t.waypoint_time[i] : 1e9;
      const double size = std::hypot(out[0] - in[0], out[1] - in[1]);
      const double speed_in = std::hypot(in[0], in[1]);
      const double beta =
          speed_in > 0 ? angle_between(in[0], in[1], out[0] - in[0], out[1] - in[1]) : -1.0;
      if (size > 0)
        jumps.push_back({t.waypoint_time[i], gap, size, angle_between(in[0], in[1], out[0], out[1]),
                         speed_in, beta});
    }
  }
  return jumps;
}

}  // namespace

ReachBound reach_bound(const Scenario& sc) {
  ReachBound b;
  b.accel_envelope = control_point_accel_envelope(sc.plant);
  b.lag = (sc.plant.delay_steps + 1 - kSweepSamplesAhead) * sc.sample_time;
  const double t0 = sc.sample_time, settle = sc.settle_time - 0.5 * t0;
  const long steps = std::lround(sc.duration / t0);
  // pointwise lower bound of the error at each sample, from the jump
  // before it (jumps are seconds apart; their bounds last tenths)
  std::vector<double> bound(steps, 0.0);
  for (const Jump& j : velocity_jumps(sc)) {
    if (j.time < settle) continue;
    ++b.jumps;
    const nasmc_theta theta = theta_at(sc.plant, j.time);
    Reach reach(sc.plant, theta, j.speed_before, j.beta);
    // r_ref(k + h) first shows the corner at the first step k with
    // (k + h) T0 > time (a sample on the corner is still on the straight);
    // u(k) leaves the delay line at k + d and changes the speed of sample
    // k + d + 1 on
    // before: the last sample on the straight
    const long before = static_cast<long>(std::floor(j.time / t0 + 1e-6));
    const long seen = before + 1 - kSweepSamplesAhead;
    const long react = seen + sc.plant.delay_steps + 1;
    // speeds that may change before the corner leave the straight early,
    // which is off the reference already there
    const double early_reach = before > react ? reach(before - react) : 0.0;
    double previous = -1e300, highest = -1e300;
    std::vector<std::array<double, 4>> trace;
    for (long k = static_cast<long>(std::ceil(j.time / t0 - 1e-6)); k < steps; ++k) {
      const double s = k * t0 - j.time;
      const double off = k > react ? reach(k - react) : 0.0;
      const double e = j.size * s - off;
      // Delta s - P is concave in k: once negative and falling, it stays so
      if (s >= j.gap || (e < 0 && e < previous)) break;
      bound[k] = std::max(bound[k], e);
      highest = std::max(highest, e);
      trace.push_back({s, j.size * s, off, e});
      previous = e;
    }
    // Off the straight by D along the jump at the last sample before the
    // corner (an error of D there), the point gains at most
    // P(k - react) - early_reach after it: e(k) >= Delta s - D -
    // (P(k - react) - early_reach). The peak is at least max(D, G - D),
    // G = highest + early_reach, for the best D in [0, early_reach].
    double peak = std::max(0.0, highest);
    if (early_reach > 0) peak = std::max(peak, 0.5 * (highest + early_reach));
    if (peak > b.peak_causal) {
      b.peak_causal = peak;
      b.worst_jump = j.size;
      b.worst_turn = j.turn;
      b.worst_trace = trace;
      b.worst_reaction = react * t0 - j.time;
      b.worst_early_reach = early_reach;
    }
    nasmc_plant_settings now = sc.plant;
    now.theta = theta;
    b.peak_any = std::max(b.peak_any, j.size * j.size / (8 * control_point_accel_envelope(now)));
  }
  double sum_sq = 0;
  long after = 0, outside = 0;
  for (long k = 0; k < steps; ++k) {
    if (k * t0 < settle) continue;
    ++after;
    sum_sq += bound[k] * bound[k];
    if (bound[k] > kSweepWithinM) ++outside;
  }
  if (after > 0) {
    b.rms_causal = std::sqrt(sum_sq / after);
    b.share_within_max = 1.0 - static_cast<double>(outside) / after;
  }
  return b;
}

}  // namespace nasmc
