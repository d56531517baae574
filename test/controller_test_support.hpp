// controller_test_support.hpp - what the controller tests share: the
// settings the Eigen reference models, a disturbed and a nominal robot,
// the pentagon and a circle, and a closed loop of core and plant.
#ifndef NASMC_CONTROLLER_TEST_SUPPORT_HPP
#define NASMC_CONTROLLER_TEST_SUPPORT_HPP

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace nasmc_test {

constexpr double kT0 = 0.1;  // [s]
constexpr double kA = 0.2;   // [m]
constexpr double kLimitTol = 1e-12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

inline nasmc_settings default_settings(nasmc_controller_type type) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  s.type = type;
  s.t0 = kT0;
  s.a = kA;
  // The reference models the firmware with the delay fixed at 0 and
  // neither the limit detector nor the governor; test_firmware.cpp
  // covers those.
  s.delay_steps = 0;
  s.detect_limits = 0;
  s.governor_enabled = 0;
  s.kinematic_design_gain = 1e-3;   // nor the kinematic gains' scaling
  s.kinematic_preview_gain = 0.0;   // nor the corner preview (test_closed_loop.cpp)
  s.kinematic_swing_backoff = 1.0;  // nor the swing guard (test_swing_guard.cpp)
  return s;
}

inline nasmc_controller make_controller(const nasmc_settings& s) {
  nasmc_controller c;
  nasmc_error_info info;
  info.message[0] = '\0';
  const nasmc_error err = nasmc_controller_init(&c, &s, &info);
  EXPECT_EQ(err, NASMC_OK) << info.message;
  return c;
}

// A plant that differs from anything nominal: the Pioneer 3DX without
// laser, a speed bias, odometry noise and a load change.
inline nasmc_plant_settings disturbed_plant() {
  nasmc_plant_settings p;
  nasmc_plant_settings_default(&p);
  p.theta = *nasmc_robot_theta(NASMC_ROBOT_P3DX_WITHOUT_LASER);
  p.t0 = kT0;
  p.a = kA;
  p.initial_pose[0] = -0.3;  // off the path, so limits act at the start
  p.initial_pose[1] = -0.4;
  p.initial_pose[2] = 0.8;
  p.speed_bias[0] = 0.02;
  p.speed_bias[1] = -0.04;
  p.speed_noise_std[0] = 0.002;
  p.speed_noise_std[1] = 0.005;
  p.odometry_noise_std[0] = 0.001;
  p.odometry_noise_std[1] = 0.001;
  p.odometry_noise_std[2] = 0.002;
  p.load_change_count = 1;
  p.load_changes[0].time = 20.0;
  for (int i = 0; i < 6; ++i) p.load_changes[0].theta_scale[i] = 1.0;
  p.load_changes[0].theta_scale[0] = 1.5;
  p.load_changes[0].theta_scale[1] = 1.5;
  p.seed = 11;
  return p;
}

inline nasmc_plant_settings nominal_plant() {
  nasmc_plant_settings p;
  nasmc_plant_settings_default(&p);
  p.t0 = kT0;
  p.a = kA;
  return p;
}

inline nasmc_trajectory pentagon() {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  return t;
}

inline nasmc_trajectory circle() {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  t.type = NASMC_TRAJ_CIRCLE;
  t.radius = 1.0;
  t.speed = 0.2;
  t.center[0] = 0.0;
  t.center[1] = 1.0;
  return t;
}

inline nasmc_input make_input(const nasmc_odometry& o, const nasmc_trajectory& t, long k) {
  nasmc_input in;
  nasmc_input_fill(&in, o.pose, o.speed, &t, k * kT0, kT0);
  return in;
}

// Drives the plant with the core's command; calls visit(k, input, output,
// controller) after each step. edit(k, input) may alter the input first.
struct Loop {
  nasmc_plant plant;
  nasmc_controller ctl;
  nasmc_trajectory traj;
  bool feed_oracle = true;

  Loop(const nasmc_settings& s, const nasmc_plant_settings& ps, const nasmc_trajectory& t)
      : ctl(make_controller(s)), traj(t) {
    char msg[256] = {0};
    EXPECT_EQ(nasmc_plant_init(&plant, &ps, msg, sizeof msg), 0) << msg;
  }

  void run(int steps, const std::function<void(long, nasmc_input&)>& edit,
           const std::function<void(long, const nasmc_input&, const nasmc_output&)>& visit) {
    for (long k = 0; k < steps; ++k) {
      nasmc_odometry o;
      nasmc_plant_measure(&plant, &o);
      nasmc_input in = make_input(o, traj, k);
      if (edit) edit(k, in);
      if (feed_oracle) nasmc_controller_set_oracle_theta(&ctl, &plant.theta_now, nullptr);
      nasmc_output out;
      nasmc_controller_step(&ctl, &in, &out);
      if (visit) visit(k, in, out);
      nasmc_plant_step(&plant, out.u);
    }
  }
};

}  // namespace nasmc_test

#endif  // NASMC_CONTROLLER_TEST_SUPPORT_HPP
