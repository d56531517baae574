// pioneer_sim_node: a simulated Pioneer that speaks RosAria's interface,
// driven by the C plant (nasmc/plant.h) with a scenario's disturbances.
//
// RosAria-compatible names, all private (so a node named RosAria has
// /RosAria/cmd_vel, /RosAria/pose, ...): ~cmd_vel in, ~pose out (frame odom,
// child base_link, at the plant's sample time), TF odom -> base_link,
// ~enable_motors / ~disable_motors (std_srvs/Empty); the speed drops to
// zero when no cmd_vel came for ~cmd_timeout (0.6 s, as RosAria).
//
// Firmware acceleration limits as RosAria presents a real robot's: a
// dynamic_reconfigure server (cfg/PioneerSim.cfg: trans_accel, trans_decel,
// rot_accel, rot_decel) whose ~parameter_descriptions dflt are the
// simulated firmware's values (~max_accel, ~max_decel, or the scenario's
// plant.max_accel) and whose ~set_parameters changes them live.
//
// Time: with ~publish_clock false it steps on a ros::Timer (wall time, or
// the /clock of someone else). With ~publish_clock true it owns /clock and
// runs ~real_time_factor times faster than real time, advancing the clock in
// ~clock_steps_per_sample sub-steps per sample so that the other nodes'
// timers and the command of each period arrive before the next sample.
// ~wait_for_command (wall seconds, 0 = off) makes it wait, before each
// sample, for a command that came after the previous one's odometry: on a
// loaded machine the simulation then slows down instead of delaying the
// commands, and a fast run gives the same figures as an idle one.
//
// Faults on request, for tests of what watches the robot: ~fault/pose_jump
// (geometry_msgs/Pose2D: moves the robot by x, y [m] and turns it by theta
// [rad] once, odometry included), ~fault/push (geometry_msgs/Twist: an
// outside velocity linear.x, linear.y [m/s] in the odom frame and angular.z
// [rad/s] added to the robot's motion until a zero one comes; the measured
// speeds see its part along the heading, as encoders would),
// ~fault/stuck_wheel (std_msgs/String "left" | "right" | "none") and
// ~fault/odometry_every (std_msgs/UInt32: publish odometry every N-th
// sample; 0 = none, 1 = normal).
#ifndef NASMC_NODE_PIONEER_SIM_HPP
#define NASMC_NODE_PIONEER_SIM_HPP

#include <memory>
#include <string>

#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/Pose2D.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/transform_broadcaster.h>
#include <boost/thread/recursive_mutex.hpp>

#include "nasmc/PioneerSimConfig.h"
#include "nasmc/plant.h"
#include "sim_firmware.hpp"
#include "sim_watchdog.hpp"

namespace nasmc_node {

class PioneerSim {
 public:
  PioneerSim(ros::NodeHandle nh, ros::NodeHandle pnh);
  void init();  // throws std::exception naming the bad parameter
  // Blocks until shutdown; clock master or timer-driven.
  void run();

 private:
  // The plant from ~scenario_file, ~robot and the plant parameters, and the
  // firmware's own rates; returns the plant's settings.
  nasmc_plant_settings init_plant();
  // Watchdog, clock, frames and wheels.
  void read_node_parameters();
  void log_settings(const nasmc_plant_settings& s) const;
  // Topics and the motor services.
  void advertise();
  void on_cmd_vel(const geometry_msgs::Twist::ConstPtr& msg);
  void on_pose_jump(const geometry_msgs::Pose2D::ConstPtr& msg);
  void on_push(const geometry_msgs::Twist::ConstPtr& msg);
  void on_stuck_wheel(const std_msgs::String::ConstPtr& msg);
  void on_odometry_every(const std_msgs::UInt32::ConstPtr& msg);
  bool on_enable(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool on_disable(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void on_timer(const ros::TimerEvent&);
  void on_reconfigure(nasmc::PioneerSimConfig& config, uint32_t level);
  void start_reconfigure_server();
  // One plant sample under the firmware's accel/decel rates.
  void plant_step(const double command[2]);
  void step_and_publish(const ros::Time& stamp);
  double now_seconds() const;

  ros::NodeHandle nh_, pnh_;
  ros::Subscriber cmd_sub_;
  ros::Subscriber pose_jump_sub_, push_sub_, stuck_wheel_sub_, odometry_every_sub_;
  ros::Publisher pose_pub_, clock_pub_, joint_pub_;
  ros::ServiceServer enable_srv_, disable_srv_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster tf_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<nasmc::PioneerSimConfig>> reconfigure_;

  nasmc_plant plant_{};
  FirmwareLimits flash_;     // what the firmware starts with (dflt)
  FirmwareLimits firmware_;  // in effect, after ~set_parameters
  double last_command_[2] = {0, 0};
  double last_command_time_ = -1e9;
  bool motors_enabled_ = true;
  double cmd_timeout_ = 0.6;
  double command_quantum_[2] = {0.001, 0.017453292519943295};  // 1 mm/s, 1 deg/s

  bool publish_clock_ = false;
  double real_time_factor_ = 1.0;
  int clock_steps_ = 10;
  bool wait_for_subscribers_ = true;
  double wait_for_command_ = 0;  // clock master: wall seconds, 0 = never wait
  long commands_received_ = 0;   // finite cmd_vel messages so far
  long commands_missed_ = 0;     // samples that ~wait_for_command gave up on
  double sim_time_ = 1.0;        // clock master: current /clock [s]
  double last_sample_time_ = 0;  // timer mode: due time of the last sample
  double stop_after_ = 0;        // clock master: stop at this sim time, 0 = never

  std::string odom_frame_ = "odom", base_frame_ = "base_link";
  bool publish_tf_ = true;
  bool publish_joints_ = true;
  std::string left_joint_, right_joint_;
  double wheel_radius_ = 0.0825, track_width_ = 0.33;
  double wheel_angle_[2] = {0, 0};

  // Faults on request.
  double push_[3] = {0, 0, 0};  // [m/s, m/s, rad/s] in the odom frame
  int stuck_wheel_ = 0;         // -1 left, +1 right, 0 none
  unsigned odometry_every_ = 1;
  unsigned long samples_ = 0;
};

}  // namespace nasmc_node

#endif
