// nasmc/sweep.hpp - random scenarios for the sweep benchmark (bench/sweep,
// nasmc_sweep) and the tests that reuse them: each drawn from a seed and an
// index alone, so any case can be drawn again, written as a scenario file
// and run by hand with nasmc_sim --scenario.
#ifndef NASMC_SWEEP_HPP
#define NASMC_SWEEP_HPP

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "nasmc/closed_loop.hpp"
#include "nasmc/config.hpp"

namespace nasmc {

// Every sweep scenario lasts this long and is measured after the settle
// time, like the shipped pentagons.
constexpr double kSweepDuration = 150.0;   // [s]
constexpr double kSweepSettleTime = 50.0;  // [s]
constexpr double kSweepWithinM = 0.02;     // "on the path": within 20 mm
// A run that is within kSweepWithinM for less than this share of the time
// after settle does not converge to the path: a limit cycle or worse.
constexpr double kSweepLimitCycleShare = 0.4;
// g_hat against the robot's g = T0/theta is watched from this time on [s]
// (the first seconds bring it down from g_init); a channel is on the floor
// while g_hat <= kSweepGHatOnFloor g_min although the robot's g is above
// kSweepGHatCollapse g_min.
constexpr double kSweepGHatFrom = 10.0;
constexpr double kSweepGHatOnFloor = 1.1;
constexpr double kSweepGHatCollapse = 2.0;

// How far ahead a controller sees the path: nasmc_input.ref holds r_ref(k)
// to r_ref(k + kSweepSamplesAhead).
#ifdef NASMC_REF_SAMPLES
constexpr int kSweepSamplesAhead = NASMC_REF_SAMPLES - 1;
#else
constexpr int kSweepSamplesAhead = 2;
#endif

// Classes of trajectory; index i of a sweep is of class i mod 4, so every
// class gets a quarter of the cases.
enum class SweepClass { kPolygon = 0, kCircle, kLemniscate, kWaypoints, kCount };
const char* sweep_class_name(SweepClass c);

// What the controller is told about the robot.
//   kNotTold: nothing, the defaults of config/nasmc.yaml (acceleration
//             limits 1 m/s^2 and 5 rad/s^2, delay estimated online).
//   kTold:    the scenario's `controller:` section sets limits.max_accel to
//             the firmware's and delay_steps to the true command delay.
//   kNotToldBlended, kToldBlended: the same, with the corners of polygons
//             and waypoints blended (trajectory.corner_accel) at
//             kSweepCornerShare of the linear limit the controller has (the
//             firmware's when told, the default 1 m/s^2 when not). The error
//             is still measured against the sharp path.
enum class SweepMode { kNotTold = 0, kTold, kNotToldBlended, kToldBlended };
// "not_told", "told", "not_told_blended", "told_blended"
const char* sweep_mode_name(SweepMode m);
// The mode of that name; false for an unknown one.
bool sweep_mode_from_name(const std::string& name, SweepMode* mode);
// Chosen on the sweep's seeds 1, 3 and 4 (0.3 to 1.5 tried; README).
constexpr double kSweepCornerShare = 0.4;

// One drawn case. Ranges (uniform unless said; values rounded to a few
// decimals so that a written file reads as it was drawn):
//   robot        one of the five identified theta sets (nasmc_robot_theta)
//   polygon      pentagon or square, side 1-3 m, random first heading
//   circle       radius 0.8-2.5 m
//   lemniscate   half-width 1-2.5 m, period such that the peak path speed
//                (at the crossing) is the drawn path speed
//   waypoints    a random walk of 0.8-2.5 m legs in a 6 m box, turns up to
//                150 deg, some pauses of 2-6 s, until the end of the run
//   path speed   0.1-0.5 m/s
//   firmware     max_accel 0.3-1.0 m/s^2 and 1.745-5 rad/s^2, delay 0-3
//                samples, max_speed the plant's default
//   load change  theta1 and theta2 each scaled by 0.7-2.5 at 20-130 s
//   disturbance  0 to twice pentagon_disturbed.yaml's: slip 0-1 mm,
//                speed bias +-0.02 m/s and rad/s, speed noise 0-0.004 m/s
//                and 0-0.01 rad/s, odometry noise 0-2 mm, 0-0.004 rad,
//                0-0.004 m/s
//   start        base pose on the path's start, offset by up to 0.3 m on
//                each axis and 0.5 rad
// The scenario has no `controller:` section (mode kNotTold).
struct SweepCase {
  std::uint64_t seed = 0;
  int index = 0;
  SweepClass klass = SweepClass::kPolygon;
  std::string robot;      // nasmc_robot_name
  double path_speed = 0;  // [m/s]; lemniscate: the peak
  std::string summary;    // one line with the drawn parameters
  Scenario scenario;
};

SweepCase draw_sweep_case(std::uint64_t seed, int index);
inline Scenario draw_sweep_scenario(std::uint64_t seed, int index) {
  return draw_sweep_case(seed, index).scenario;
}

// The case's scenario as run in a mode (name and path set to
// sweep_s<seed>_<index>_<mode>).
Scenario sweep_scenario(const SweepCase& c, SweepMode mode);

// One controller on one scenario, with the sweep's measures.
struct SweepRun {
  Metrics metrics;           // of run_closed_loop
  double share_within = 0;   // of the samples after settle, within 20 mm
  bool limit_cycle = false;  // share_within < kSweepLimitCycleShare
  // commands beyond the controller's own limits: |u| > max_speed (as
  // metrics.limit_violations) or |u(k) - u(k-1)| > max_accel T0
  long rate_violations = 0;
  long first_violation_step = -1;        // the first of them, -1 if none
  unsigned first_violation_status = 0;   // its nasmc_output.status
  double worst_violation = 0;            // largest excess over the limit [m/s or rad/s]
  double max_reference_lag = 0;          // governor [s]
  int final_delay_steps = 0;             // delay in effect at the end
  double final_accel_limit[2] = {0, 0};  // acceleration limit in effect at the end
  // from kSweepGHatFrom on: the lowest g_hat / g (the law's g_hat, or its
  // model's g; none before: infinite, null in JSON) and the time g_hat
  // spent on the floor (above)
  double min_g_hat_ratio[2] = {std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity()};
  double g_hat_on_floor_s[2] = {0, 0};
};

// config_path "" is config/nasmc.yaml. Throws ConfigError.
SweepRun run_sweep(const Scenario& scenario, nasmc_controller_type type,
                   const std::string& config_path = "");
// The same with the controller's settings as given.
SweepRun run_sweep(const Scenario& scenario, const nasmc_settings& settings);

// How close any controller could stay at the reference's corners, from
// the limits and the robot's response (2) alone (noise left out).
//
// At a corner the reference velocity jumps by Delta = |v_out - v_in|
// (2 V sin(beta/2) for a turn beta at speed V). The control point r, a
// ahead of the axle, has the velocity R(psi) q, q = (v, a w), so a robot
// that ran steadily on the straight (speed V, w = 0) and may change its
// speeds from sample 0 on has, over sample m, a point velocity off the
// straight run's by at most
//   W_m = sqrt(y_v,m^2 + (a y_w,m)^2) + V |psi_m - psi_0|,
// y_m the most a speed can have moved: the firmware lets the command move
// by A T0 per sample and (2) passes it on as y_m = |1 - theta_b T0/theta_a| y_{m-1}
// + (T0/theta_a) (m + 1) A T0 (theta_a, theta_b = theta1, theta4 linear,
// theta2, theta6 angular; the cross terms theta3 w^2 and theta5 v w add
// their largest share), and |psi_m - psi_0| <= T0 sum_{j<m} y_w,j. After n
// samples the point is at most P_n = T0 sum_{m<n} W_m off the straight,
// so along the jump's direction the error at a sample s after the corner is
//   e(s) >= Delta s - P_n.
// Along that direction, at beta from the heading (pi/2 + beta_turn/2 at a
// corner, pi at a stop), v moves r along the heading and w across it: with
// H_m the bound of |psi_m - psi_0|, W_m takes the smaller of the norm above
// and c_v y_v,m + c_w a y_w,m + V H_m, c_v and c_w the most |cos| and |sin|
// of beta - h for |h| <= H_m. A start from rest has no heading to measure
// beta from and keeps the norm.
// A controller that sees the path h = kSweepSamplesAhead samples ahead
// (every controller here: nasmc_input.ref, h = 6) sees the corner at the
// first step k with (k + h) T0 > corner time; through a delay of d samples
// its u(k) changes the speed of sample k + d + 1 on, about
// L = (d + 1 - h) T0 after the corner (before it for d < h - 1).
// Summed over the corners after settle and sampled like the metrics,
// that pointwise bound gives a lower bound on the RMS and an upper bound
// on the time within 20 mm. Where the speeds may change before the
// corner, a point that left the straight early is off the reference
// there: D along the jump at the last sample before the corner (D <= P
// there, P_b) is an error of D, and after the corner
// e(s) >= Delta s - D - (P_n - P_b), so the largest error (peak_causal)
// is at least max(D, G - D) >= max(G / 2, G - P_b) with G the largest
// Delta s - P_n + P_b; without an early change, the pointwise bound's
// peak. Knowing every corner in advance, any controller still peaks at
// Delta^2 / (8 A) or more (peak_any, turning half before the corner and
// half after), A = sqrt((A_v/theta4)^2 + (a A_w/theta6)^2)
// + w_max sqrt(v_max^2 + (a w_max)^2) the most the point can accelerate
// (its second term turns r' at up to w_max). theta is the one in effect at
// the corner. Smooth paths (circle, lemniscate) have no jump: bound 0.
struct ReachBound {
  int jumps = 0;                // velocity jumps after settle
  double worst_jump = 0;        // Delta of the corner with the largest peak_causal [m/s]
  double worst_turn = 0;        // its turn angle [rad]
  double accel_envelope = 0;    // A of the robot as drawn [m/s^2]
  double lag = 0;               // L [s]; negative: the speeds may change before the corner
  double peak_any = 0;          // largest over the corners [m]
  double peak_causal = 0;       // largest over the corners [m]
  double rms_causal = 0;        // [m], after settle
  double share_within_max = 1;  // within kSweepWithinM at most this share after settle
  // The worst corner sample by sample, for the report: time after the
  // corner s [s], Delta s, P_n, the bound Delta s - P_n [m].
  std::vector<std::array<double, 4>> worst_trace;
  double worst_reaction = 0;  // when its speeds may first change, after the corner [s]
  // How far along the jump its point may be off the straight at the last
  // sample before the corner (P_n there; 0 if its speeds change after) [m].
  double worst_early_reach = 0;
};

// P_n above: how far the control point of a robot with this theta, which
// ran steadily along a straight at path_speed, can be off that straight
// `samples` samples after its speeds may first change [m]; along the
// direction at beta [rad] from its heading, or in any direction if beta < 0.
double reach_off_straight(const nasmc_plant_settings& plant, const nasmc_theta& theta,
                          double path_speed, long samples, double beta = -1.0);
// A above for a plant (its base theta).
double control_point_accel_envelope(const nasmc_plant_settings& plant);
// Jumps of the reference velocity after settle, and the bounds above.
ReachBound reach_bound(const Scenario& scenario);

}  // namespace nasmc

#endif  // NASMC_SWEEP_HPP
