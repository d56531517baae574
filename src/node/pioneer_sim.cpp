#include "pioneer_sim.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "nasmc/config.hpp"

namespace nasmc_node {
namespace {

// Reads an optional list parameter of exactly n numbers into out.
void read_vector(const ros::NodeHandle& pnh, const std::string& name, double* out, int n) {
  if (!pnh.hasParam(name)) return;
  std::vector<double> v;
  if (!pnh.getParam(name, v) || static_cast<int>(v.size()) != n)
    throw std::invalid_argument("~" + name + " must be a list of " + std::to_string(n) +
                                " numbers");
  for (int i = 0; i < n; ++i) out[i] = v[static_cast<std::size_t>(i)];
}

}  // namespace

PioneerSim::PioneerSim(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {}

void PioneerSim::init() {
  const nasmc_plant_settings s = init_plant();
  read_node_parameters();
  log_settings(s);
  advertise();
  start_reconfigure_server();
}

nasmc_plant_settings PioneerSim::init_plant() {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  std::string scenario;
  pnh_.param<std::string>("scenario_file", scenario, "");
  if (!scenario.empty()) {
    s = nasmc::load_scenario(scenario).plant;
    ROS_INFO("plant from scenario %s", scenario.c_str());
  }
  std::string robot;
  if (pnh_.getParam("robot", robot)) {
    int id = 0;
    for (; id < NASMC_ROBOT_COUNT; ++id)
      if (robot == nasmc_robot_name(static_cast<nasmc_robot_id>(id))) break;
    if (id == NASMC_ROBOT_COUNT)
      throw std::invalid_argument("~robot '" + robot + "' is not a known robot");
    s.theta = *nasmc_robot_theta(static_cast<nasmc_robot_id>(id));
  }
  pnh_.param("t0", s.t0, s.t0);
  read_vector(pnh_, "initial_pose", s.initial_pose, 3);
  read_vector(pnh_, "speed_bias", s.speed_bias, 2);
  read_vector(pnh_, "speed_noise_std", s.speed_noise_std, 2);
  read_vector(pnh_, "odometry_noise_std", s.odometry_noise_std, 3);
  read_vector(pnh_, "max_speed", s.max_speed, 2);
  read_vector(pnh_, "max_accel", s.max_accel, 2);
  // Deceleration as the firmware's own second rate; the plant's one rate
  // (scenario or ~max_accel) when not given.
  double max_decel[2] = {s.max_accel[0], s.max_accel[1]};
  read_vector(pnh_, "max_decel", max_decel, 2);
  for (int i = 0; i < 2; ++i)
    if (!(std::isfinite(max_decel[i]) && max_decel[i] > 0))
      throw std::invalid_argument("~max_decel must be two numbers > 0");
  pnh_.param("slip_std", s.slip_std, s.slip_std);
  pnh_.param("delay_steps", s.delay_steps, s.delay_steps);
  int seed = static_cast<int>(s.seed);
  pnh_.param("seed", seed, seed);
  s.seed = static_cast<uint64_t>(seed);
  char message[192];
  if (nasmc_plant_init(&plant_, &s, message, sizeof message) != 0)
    throw std::invalid_argument(std::string("plant: ") + message);
  for (int i = 0; i < 2; ++i) {
    flash_.accel[i] = s.max_accel[i];
    flash_.decel[i] = max_decel[i];
  }
  firmware_ = flash_;
  return s;
}

void PioneerSim::read_node_parameters() {
  pnh_.param("cmd_timeout", cmd_timeout_, 0.6);
  read_vector(pnh_, "command_quantum", command_quantum_, 2);
  for (int i = 0; i < 2; ++i)
    if (!(std::isfinite(command_quantum_[i]) && command_quantum_[i] >= 0))
      throw std::invalid_argument("~command_quantum must be two numbers >= 0");
  pnh_.param("motors_enabled", motors_enabled_, true);
  pnh_.param("publish_clock", publish_clock_, false);
  pnh_.param("real_time_factor", real_time_factor_, 1.0);
  pnh_.param("clock_steps_per_sample", clock_steps_, 10);
  pnh_.param("wait_for_subscribers", wait_for_subscribers_, true);
  pnh_.param("wait_for_command", wait_for_command_, 0.0);
  if (!(std::isfinite(wait_for_command_) && wait_for_command_ >= 0))
    throw std::invalid_argument("~wait_for_command must be a number of seconds >= 0");
  if (wait_for_command_ > 0 && !publish_clock_)
    ROS_WARN(
        "pioneer_sim: ~wait_for_command %.2f s ignored: only a clock master (~publish_clock) "
        "can wait",
        wait_for_command_);
  pnh_.param("stop_after", stop_after_, 0.0);
  pnh_.param<std::string>("odom_frame", odom_frame_, "odom");
  pnh_.param<std::string>("base_frame", base_frame_, "base_link");
  pnh_.param("publish_tf", publish_tf_, true);
  pnh_.param("publish_joint_states", publish_joints_, true);
  pnh_.param<std::string>("left_wheel_joint", left_joint_, "left_wheel_joint");
  pnh_.param<std::string>("right_wheel_joint", right_joint_, "right_wheel_joint");
  pnh_.param("wheel_radius", wheel_radius_, 0.0825);
  pnh_.param("track_width", track_width_, 0.33);
  if (!(real_time_factor_ > 0) || clock_steps_ < 1 || !(cmd_timeout_ > 0) || !(wheel_radius_ > 0) ||
      !(track_width_ > 0))
    throw std::invalid_argument(
        "~real_time_factor, ~clock_steps_per_sample, ~cmd_timeout, "
        "~wheel_radius and ~track_width must be > 0");
}

void PioneerSim::log_settings(const nasmc_plant_settings& s) const {
  ROS_INFO(
      "pioneer_sim: T0 %.3f s, theta [%g %g %g %g %g %g], bias [%g %g], "
      "cmd timeout %.2f s, commands in steps of %g m/s and %g rad/s, %s",
      s.t0, s.theta.theta[0], s.theta.theta[1], s.theta.theta[2], s.theta.theta[3],
      s.theta.theta[4], s.theta.theta[5], s.speed_bias[0], s.speed_bias[1], cmd_timeout_,
      command_quantum_[0], command_quantum_[1],
      publish_clock_ ? "publishing /clock" : "timer-driven");
  ROS_INFO(
      "pioneer_sim: firmware accel %g m/s^2, decel %g m/s^2, rot accel "
      "%g rad/s^2, rot decel %g rad/s^2; speed limits %g m/s, %g rad/s",
      flash_.accel[0], flash_.decel[0], flash_.accel[1], flash_.decel[1], s.max_speed[0],
      s.max_speed[1]);
}

void PioneerSim::advertise() {
  pose_pub_ = pnh_.advertise<nav_msgs::Odometry>("pose", 20);
  if (publish_joints_) joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 20);
  cmd_sub_ = pnh_.subscribe("cmd_vel", 5, &PioneerSim::on_cmd_vel, this,
                            ros::TransportHints().tcpNoDelay());
  enable_srv_ = pnh_.advertiseService("enable_motors", &PioneerSim::on_enable, this);
  disable_srv_ = pnh_.advertiseService("disable_motors", &PioneerSim::on_disable, this);
  pose_jump_sub_ = pnh_.subscribe("fault/pose_jump", 5, &PioneerSim::on_pose_jump, this);
  push_sub_ = pnh_.subscribe("fault/push", 5, &PioneerSim::on_push, this);
  stuck_wheel_sub_ = pnh_.subscribe("fault/stuck_wheel", 5, &PioneerSim::on_stuck_wheel, this);
  odometry_every_sub_ =
      pnh_.subscribe("fault/odometry_every", 5, &PioneerSim::on_odometry_every, this);
  if (publish_clock_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
}

void PioneerSim::start_reconfigure_server() {
  reconfigure_.reset(
      new dynamic_reconfigure::Server<nasmc::PioneerSimConfig>(reconfigure_mutex_, pnh_));
  // As RosAria: the values start at 0 ("the robot's own") and the
  // firmware's own values are published as the defaults.
  nasmc::PioneerSimConfig flash;
  reconfigure_->getConfigDefault(flash);
  flash.trans_accel = flash_.accel[0];
  flash.trans_decel = flash_.decel[0];
  flash.rot_accel = flash_.accel[1];
  flash.rot_decel = flash_.decel[1];
  reconfigure_->setConfigDefault(flash);
  reconfigure_->setCallback(
      [this](nasmc::PioneerSimConfig& config, uint32_t level) { on_reconfigure(config, level); });
}

void PioneerSim::on_reconfigure(nasmc::PioneerSimConfig& config, uint32_t) {
  struct Field {
    double requested;
    double* in_effect;
    const char* name;
  };
  const Field fields[] = {{config.trans_accel, &firmware_.accel[0], "trans_accel [m/s^2]"},
                          {config.trans_decel, &firmware_.decel[0], "trans_decel [m/s^2]"},
                          {config.rot_accel, &firmware_.accel[1], "rot_accel [rad/s^2]"},
                          {config.rot_decel, &firmware_.decel[1], "rot_decel [rad/s^2]"}};
  // 0 or less keeps the firmware as it is, as RosAria does.
  for (const Field& f : fields)
    if (std::isfinite(f.requested) && f.requested > 0 && f.requested != *f.in_effect) {
      ROS_INFO("pioneer_sim: setting %s %g -> %g", f.name, *f.in_effect, f.requested);
      *f.in_effect = f.requested;
    }
}

void PioneerSim::plant_step(const double command[2]) {
  double motors[2] = {command[0], command[1]};
  stuck_wheel_command(stuck_wheel_, track_width_, motors);
  apply_firmware_rates(firmware_, motors, &plant_);
  nasmc_plant_step(&plant_, motors);
  const double t0 = plant_.settings.t0;
  for (int i = 0; i < 3; ++i) plant_.point[i] += push_[i] * t0;
}

void PioneerSim::on_pose_jump(const geometry_msgs::Pose2D::ConstPtr& msg) {
  if (!std::isfinite(msg->x) || !std::isfinite(msg->y) || !std::isfinite(msg->theta)) {
    ROS_WARN("pioneer_sim: non-finite ~fault/pose_jump ignored");
    return;
  }
  plant_.point[0] += msg->x;
  plant_.point[1] += msg->y;
  plant_.point[2] += msg->theta;
  ROS_WARN("pioneer_sim: fault: robot moved by (%.3f m, %.3f m) and turned %.3f rad", msg->x,
           msg->y, msg->theta);
}

void PioneerSim::on_push(const geometry_msgs::Twist::ConstPtr& msg) {
  const double push[3] = {msg->linear.x, msg->linear.y, msg->angular.z};
  for (double v : push)
    if (!std::isfinite(v)) {
      ROS_WARN("pioneer_sim: non-finite ~fault/push ignored");
      return;
    }
  for (int i = 0; i < 3; ++i) push_[i] = push[i];
  ROS_WARN("pioneer_sim: fault: pushed at (%.3f m/s, %.3f m/s, %.3f rad/s)", push[0], push[1],
           push[2]);
}

void PioneerSim::on_stuck_wheel(const std_msgs::String::ConstPtr& msg) {
  if (msg->data == "left") stuck_wheel_ = -1;
  else if (msg->data == "right") stuck_wheel_ = 1;
  else if (msg->data == "none" || msg->data.empty()) stuck_wheel_ = 0;
  else {
    ROS_WARN("pioneer_sim: ~fault/stuck_wheel '%s' ignored: left, right or none",
             msg->data.c_str());
    return;
  }
  ROS_WARN("pioneer_sim: fault: stuck wheel %s", stuck_wheel_ < 0   ? "left"
                                                 : stuck_wheel_ > 0 ? "right"
                                                                    : "none");
}

void PioneerSim::on_odometry_every(const std_msgs::UInt32::ConstPtr& msg) {
  odometry_every_ = msg->data;
  if (odometry_every_ == 0) ROS_WARN("pioneer_sim: fault: odometry stopped");
  else ROS_WARN("pioneer_sim: fault: odometry every %u samples", odometry_every_);
}

double PioneerSim::now_seconds() const {
  return publish_clock_ ? sim_time_ : ros::Time::now().toSec();
}

void PioneerSim::on_cmd_vel(const geometry_msgs::Twist::ConstPtr& msg) {
  if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->angular.z)) {
    ROS_WARN_THROTTLE(1.0, "pioneer_sim: non-finite cmd_vel ignored");
    return;
  }
  last_command_[0] = msg->linear.x;
  last_command_[1] = msg->angular.z;
  last_command_time_ = now_seconds();
  ++commands_received_;
}

bool PioneerSim::on_enable(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  motors_enabled_ = true;
  ROS_INFO("pioneer_sim: motors enabled");
  return true;
}

bool PioneerSim::on_disable(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  motors_enabled_ = false;
  ROS_INFO("pioneer_sim: motors disabled");
  return true;
}

void PioneerSim::step_and_publish(const ros::Time& stamp) {
  double command[2];
  watchdog_command(last_command_, last_command_time_, stamp.toSec(), cmd_timeout_, motors_enabled_,
                   command);
  quantize_command(command_quantum_, command);
  plant_step(command);
  nasmc_odometry odom;
  nasmc_plant_measure(&plant_, &odom);
  // Encoders turn with a push along the robot's heading; a sideways one
  // skids the wheels and shows in the pose only.
  odom.speed[0] += push_[0] * std::cos(odom.pose[2]) + push_[1] * std::sin(odom.pose[2]);
  odom.speed[1] += push_[2];
  ++samples_;
  const bool publish_odometry = odometry_every_ > 0 && samples_ % odometry_every_ == 0;

  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = odom_frame_;
  msg.child_frame_id = base_frame_;
  msg.pose.pose.position.x = odom.pose[0];
  msg.pose.pose.position.y = odom.pose[1];
  msg.pose.pose.orientation.z = std::sin(0.5 * odom.pose[2]);
  msg.pose.pose.orientation.w = std::cos(0.5 * odom.pose[2]);
  msg.twist.twist.linear.x = odom.speed[0];
  msg.twist.twist.angular.z = odom.speed[1];
  if (publish_odometry) pose_pub_.publish(msg);

  if (publish_tf_) {
    geometry_msgs::TransformStamped tf;
    tf.header = msg.header;
    tf.child_frame_id = base_frame_;
    tf.transform.translation.x = odom.pose[0];
    tf.transform.translation.y = odom.pose[1];
    tf.transform.rotation = msg.pose.pose.orientation;
    tf_.sendTransform(tf);
  }
  if (publish_joints_) {
    const double t0 = plant_.settings.t0;
    const double half = 0.5 * track_width_ * odom.speed[1];
    wheel_angle_[0] += (odom.speed[0] - half) / wheel_radius_ * t0;
    wheel_angle_[1] += (odom.speed[0] + half) / wheel_radius_ * t0;
    sensor_msgs::JointState joints;
    joints.header.stamp = stamp;
    joints.name = {left_joint_, right_joint_};
    joints.position = {std::remainder(wheel_angle_[0], 2 * M_PI),
                       std::remainder(wheel_angle_[1], 2 * M_PI)};
    joints.velocity = {(odom.speed[0] - half) / wheel_radius_,
                       (odom.speed[0] + half) / wheel_radius_};
    joint_pub_.publish(joints);
  }
}

void PioneerSim::on_timer(const ros::TimerEvent& event) {
  // A late callback (load, or a /clock that jumped) must not slow the robot
  // down: take every sample that has come due, publish the last one,
  // stamped with its due time. Beyond kMaxCatchUp samples the clock has
  // jumped (paused simulation, restarted bag): start afresh from now.
  const int kMaxCatchUp = 50;
  const double t0 = plant_.settings.t0;
  const double due = event.current_expected.toSec();
  int samples = 1;
  bool restart = last_sample_time_ <= 0;
  if (!restart && due < last_sample_time_ - 0.5 * t0) {
    // The clock went backwards (restarted simulation or bag): without this
    // the robot would stay silent until the clock caught up again.
    ROS_WARN("pioneer_sim: clock jumped back by %.2f s; sampling from now",
             last_sample_time_ - due);
    restart = true;
  }
  if (!restart) {
    samples = static_cast<int>(std::lround((due - last_sample_time_) / t0));
    if (samples < 1) return;  // not due yet (duplicate or early callback)
    if (samples > kMaxCatchUp) {
      ROS_WARN("pioneer_sim: %.2f s since the last sample; not replaying them",
               due - last_sample_time_);
      samples = 1;
      restart = true;
    }
  }
  for (int i = 1; i < samples; ++i) {
    double command[2];
    watchdog_command(last_command_, last_command_time_, due, cmd_timeout_, motors_enabled_,
                     command);
    plant_step(command);
  }
  if (samples > 1)
    ROS_WARN_THROTTLE(5.0, "pioneer_sim: timer %d samples late, caught up", samples - 1);
  last_sample_time_ = restart ? due : last_sample_time_ + samples * t0;
  step_and_publish(ros::Time(last_sample_time_));
}

void PioneerSim::run() {
  const double t0 = plant_.settings.t0;
  if (!publish_clock_) {
    timer_ = nh_.createTimer(ros::Duration(t0), &PioneerSim::on_timer, this);
    ros::spin();
    return;
  }

  // Clock master: nobody else moves time, so wait for the controller to be
  // connected before the robot's clock starts.
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(sim_time_);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && wait_for_subscribers_ &&
         (pose_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0) &&
         ros::WallTime::now() < give_up) {
    clock_pub_.publish(clock);
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  clock_pub_.publish(clock);
  ros::WallDuration(0.2).sleep();  // let the others take the first /clock

  const double sub_step = t0 / clock_steps_;
  const ros::WallDuration wall_sub_step(sub_step / real_time_factor_);
  ros::WallTime next_wall = ros::WallTime::now();
  long samples = 0;
  // Sample k's odometry goes out one sub-step before /clock reaches t_k:
  // a controller timer in phase with the samples (both start on the same
  // clock tick) then finds it in its queue when it fires at t_k.
  auto advance_clock = [&](double to) {
    clock.clock = ros::Time(to);
    clock_pub_.publish(clock);
    next_wall += wall_sub_step;
    const ros::WallDuration left = next_wall - ros::WallTime::now();
    if (left > ros::WallDuration(0)) left.sleep();
    else next_wall = ros::WallTime::now();  // fell behind: slow down, never race
    ros::spinOnce();
  };
  // Waits (~wait_for_command) for a command newer than the last odometry.
  auto wait_for_answer = [&](long answered) {
    if (wait_for_command_ <= 0) return;
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_for_command_);
    while (ros::ok() && commands_received_ == answered && ros::WallTime::now() < until) {
      ros::WallDuration(0.0002).sleep();
      ros::spinOnce();
    }
    if (commands_received_ == answered) {
      ++commands_missed_;
      ROS_WARN_THROTTLE(5.0,
                        "pioneer_sim: no command within ~wait_for_command %.2f s of sample "
                        "%.1f s (%ld samples so far)",
                        wait_for_command_, sim_time_, commands_missed_);
    }
  };
  step_and_publish(ros::Time(sim_time_));
  ++samples;
  // Counted before /clock reaches the sample: the controller answers after.
  long answered = commands_received_;
  while (ros::ok() && (stop_after_ <= 0 || sim_time_ < stop_after_)) {
    const double sample_start = sim_time_;
    for (int i = 1; i < clock_steps_ && ros::ok(); ++i) advance_clock(sample_start + i * sub_step);
    wait_for_answer(answered);
    // Exact sample time, so that rounding does not drift.
    sim_time_ = sample_start + t0;
    step_and_publish(ros::Time(sim_time_));
    ++samples;
    answered = commands_received_;
    ros::WallDuration(0.5 * sub_step / real_time_factor_).sleep();
    advance_clock(sim_time_);
  }
  ROS_INFO(
      "pioneer_sim: stopped at sim time %.1f s after %ld samples (%ld without a command "
      "within ~wait_for_command)",
      sim_time_, samples, commands_missed_);
}

}  // namespace nasmc_node
