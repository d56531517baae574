#include "controller_node.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <geometry_msgs/Twist.h>
#include <std_srvs/Empty.h>

#include "gain_reconfigure.hpp"
#include "nasmc/ControllerState.h"
#include "nasmc/DriveLimits.h"
#include "nasmc/config.hpp"
#include "reference_path.hpp"
#include "ros_settings.hpp"

namespace nasmc_node {
namespace {

// The node's own private parameters (config/node.yaml), kept apart from
// the controller settings that share the namespace.
std::vector<std::string> node_parameter_names() {
  std::vector<std::string> names = {"odom_timeout",
                                    "trigger",
                                    "autostart",
                                    "on_odometry_reset",
                                    "odometry_jump_distance",
                                    "odometry_jump_angle",
                                    "max_position_error",
                                    "max_error_duration",
                                    "max_idle_speed",
                                    "stop_allowance",
                                    "diagnostics",
                                    "diagnostic_period",
                                    "report_period",
                                    "trajectory",
                                    "reference_path_duration",
                                    "travelled_path_stride",
                                    "travelled_path_max",
                                    "weights_file",
                                    "initial_weights_file",
                                    "use_robot_description",
                                    "robot_description_param",
                                    "base_frame",
                                    "left_wheel_joint",
                                    "right_wheel_joint",
                                    "wheel_radius",
                                    "track_width",
                                    "wheel_max_speed",
                                    "axle_offset_x",
                                    "axle_offset_y",
                                    "enable_motors_service",
                                    "enable_motors_wait",
                                    "telemetry",
                                    "lcm_url",
                                    "lcm_channel",
                                    "frame_id",
                                    "driver",
                                    "driver_namespace",
                                    "driver_limits_wait"};
  // dynamic_reconfigure keeps its fields as parameters of the node too.
  for (const auto& d : nasmc::NasmcGainsConfig::__getParamDescriptions__())
    names.push_back(d->name);
  return names;
}

double wall_now() { return ros::WallTime::now().toSec(); }

std::string default_weights_path() {
  const char* ros_home = std::getenv("ROS_HOME");
  if (ros_home && *ros_home) return std::string(ros_home) + "/nasmc_weights.txt";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.ros/nasmc_weights.txt";
}

}  // namespace

ControllerNode::ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {}

void ControllerNode::init() {
  ParamLog log;
  nasmc_settings settings = settings_from_params(pnh_, node_parameter_names(), &log);
  trajectory_ = trajectory_from_params(pnh_, &log);
  read_node_parameters();
  init_controller(settings);
  log_parameters(log);
  advertise_and_subscribe();
  setup_reconfigure();
  setup_telemetry();
  setup_diagnostics();
  call_enable_motors();
  listen_to_driver();
  start_loop();
}

void ControllerNode::read_node_parameters() {
  pnh_.param("odom_timeout", odom_timeout_, 0.3);
  if (!(odom_timeout_ > 0) || !std::isfinite(odom_timeout_))
    throw std::invalid_argument("~odom_timeout must be > 0 s");
  pnh_.param<std::string>("trigger", trigger_name_, "timer");
  if (trigger_name_ == "timer") trigger_ = Trigger::kTimer;
  else if (trigger_name_ == "odometry") trigger_ = Trigger::kOdometry;
  else
    throw std::invalid_argument("~trigger must be 'timer' or 'odometry', not '" + trigger_name_ +
                                "'");
  pnh_.param("autostart", autostart_, true);
  std::string on_reset;
  pnh_.param<std::string>("on_odometry_reset", on_reset, "stop");
  if (!parse_on_odometry_reset(on_reset, &on_odometry_reset_))
    throw std::invalid_argument("~on_odometry_reset must be 'stop' or 'reanchor', not '" +
                                on_reset + "'");
  pnh_.param("odometry_jump_distance", jump_limits_.distance, 0.3);
  pnh_.param("odometry_jump_angle", jump_limits_.angle, 0.5);
  if (!(jump_limits_.distance > 0) || !std::isfinite(jump_limits_.distance) ||
      !(jump_limits_.angle > 0) || !std::isfinite(jump_limits_.angle))
    throw std::invalid_argument(
        "~odometry_jump_distance [m] and ~odometry_jump_angle [rad] must be finite and > 0");
  pnh_.param<std::string>("weights_file", weights_file_, "");
  if (weights_file_.empty()) weights_file_ = default_weights_path();
  pnh_.param<std::string>("initial_weights_file", initial_weights_file_, "");
  pnh_.param<std::string>("frame_id", frame_id_, "odom");
  pnh_.param("reference_path_duration", reference_path_duration_, 100.0);
  pnh_.param("travelled_path_stride", travelled_path_stride_, 5);
  pnh_.param("travelled_path_max", travelled_path_max_, 2000);
  pnh_.param("report_period", report_period_, 0.0);
  if (travelled_path_stride_ < 1 || travelled_path_max_ < 1 || travelled_path_max_ > 1000000)
    throw std::invalid_argument(
        "~travelled_path_stride must be >= 1 and ~travelled_path_max in [1, 1000000]");
  const std::size_t poses = static_cast<std::size_t>(travelled_path_max_);
  travelled_ring_.assign(poses, geometry_msgs::PoseStamped());
  travelled_.poses.assign(poses, geometry_msgs::PoseStamped());
  travelled_.poses.clear();  // the capacity stays
  read_supervision_parameters();
}

void ControllerNode::read_supervision_parameters() {
  SupervisorLimits l;
  pnh_.param("max_position_error", l.max_position_error, l.max_position_error);
  pnh_.param("max_error_duration", l.max_error_duration, l.max_error_duration);
  pnh_.param("stop_allowance", l.stop_allowance, l.stop_allowance);
  if (pnh_.hasParam("max_idle_speed")) {
    std::vector<double> v;
    if (!pnh_.getParam("max_idle_speed", v) || v.size() != 2)
      throw std::invalid_argument("~max_idle_speed must be a list of 2 numbers [m/s, rad/s]");
    l.max_idle_speed[0] = v[0];
    l.max_idle_speed[1] = v[1];
  }
  std::string problem = validate_supervisor_limits(l);
  if (!problem.empty()) throw std::invalid_argument(problem);
  supervisor_.set_limits(l);

  DiagnosticThresholds& t = diagnostic_thresholds_;
  // A misspelt threshold would be ignored silently: refuse it.
  const std::vector<std::string> known = {
      "rate_tolerance",    "rate_window",      "position_error_warn", "saturation_window",
      "saturation_warn",   "saturation_error", "delay_warn",          "g_margin_warn",
      "weight_bound_warn", "covariance_warn"};
  XmlRpc::XmlRpcValue given;
  if (pnh_.getParam("diagnostics", given)) {
    if (given.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw std::invalid_argument("~diagnostics must be a mapping of thresholds");
    for (auto it = given.begin(); it != given.end(); ++it)
      if (std::find(known.begin(), known.end(), it->first) == known.end())
        throw std::invalid_argument("unknown parameter ~diagnostics/" + it->first +
                                    " (config/node.yaml lists the thresholds)");
  }
  pnh_.param("diagnostics/rate_tolerance", t.rate_tolerance, t.rate_tolerance);
  pnh_.param("diagnostics/rate_window", t.rate_window, t.rate_window);
  pnh_.param("diagnostics/position_error_warn", t.position_error_warn, t.position_error_warn);
  pnh_.param("diagnostics/saturation_window", t.saturation_window, t.saturation_window);
  pnh_.param("diagnostics/saturation_warn", t.saturation_warn, t.saturation_warn);
  pnh_.param("diagnostics/saturation_error", t.saturation_error, t.saturation_error);
  pnh_.param("diagnostics/delay_warn", t.delay_warn, t.delay_warn);
  pnh_.param("diagnostics/g_margin_warn", t.g_margin_warn, t.g_margin_warn);
  pnh_.param("diagnostics/weight_bound_warn", t.weight_bound_warn, t.weight_bound_warn);
  pnh_.param("diagnostics/covariance_warn", t.covariance_warn, t.covariance_warn);
  problem = validate_diagnostic_thresholds(t);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

// The controller on the tighter of the own, URDF and driver limits.
void ControllerNode::init_controller(nasmc_settings settings) {
  read_geometry();
  for (int i = 0; i < 2; ++i) {
    own_max_speed_[i] = settings.max_speed[i];
    own_max_accel_[i] = settings.max_accel[i];
  }
  urdf_max_speed_[0] = geometry_.max_linear_speed;
  urdf_max_speed_[1] = geometry_.max_angular_speed;
  setup_driver_limits();
  limits_in_effect_ = combined_limits();
  for (int i = 0; i < 2; ++i) {
    settings.max_speed[i] = limits_in_effect_.max_speed[i].value;
    settings.max_accel[i] = limits_in_effect_.max_accel[i].value;
  }
  nasmc::validate_or_throw(settings, "limits from the settings, URDF and driver");

  nasmc_error_info info;
  if (nasmc_controller_init(&controller_, &settings, &info) != NASMC_OK)
    throw nasmc::ConfigError(std::string("controller settings: ") + info.message);
  reference_clock_ = ReferenceClock(settings.t0);
  warn_if_too_fast("~trajectory");
  for (int i = 0; i < 2; ++i) last_output_.accel_limit[i] = settings.max_accel[i];
  last_output_.delay_steps = settings.delay_steps < 0 ? 0 : settings.delay_steps;
  last_output_.reference_rate = 1.0;
  last_output_.kinematic_scale = 1.0;
  load_initial_weights();
}

void ControllerNode::log_parameters(const ParamLog& log) const {
  ROS_INFO("nasmc_node parameters (%s):", pnh_.getNamespace().c_str());
  for (const auto& entry : log) ROS_INFO("  ~%s = %s", entry.first.c_str(), entry.second.c_str());
  ROS_INFO(
      "  in effect: ~odom_timeout = %.3f s, ~trigger = %s, ~autostart = %s, "
      "~weights_file = '%s', ~initial_weights_file = '%s'",
      odom_timeout_, trigger_name_.c_str(), autostart_ ? "true" : "false", weights_file_.c_str(),
      initial_weights_file_.c_str());
  ROS_INFO(
      "  odometry jumps beyond %.3f m / %.3f rad (past what the last speed "
      "explains): ~on_odometry_reset = %s",
      jump_limits_.distance, jump_limits_.angle, on_odometry_reset_name(on_odometry_reset_));
  ROS_INFO("  limits in effect at start: %s", describe_limits(limits_in_effect_).c_str());
  ROS_INFO("  loop: ros::Timer at T0 = %.4f s on %s time", controller_.settings.t0,
           ros::Time::isSimTime() ? "simulated" : "wall");
  const nasmc_settings& st = controller_.settings;
  if (st.t0 != st.design_sample_time)
    ROS_INFO(
        "  ~sample_time %.4f s is not ~design_sample_time %.4f s: the per-sample settings "
        "(kinematic gain, saturation and design_gain, far_g_floor, g_min) are used times %.3f "
        "(g_min in effect %.4f)",
        st.t0, st.design_sample_time, st.t0 / st.design_sample_time, nasmc_settings_g_min(&st));
}

void ControllerNode::advertise_and_subscribe() {
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  state_pub_ = pnh_.advertise<nasmc::ControllerState>("state", 50);
  reference_path_pub_ = pnh_.advertise<nav_msgs::Path>("reference_path", 1, true);
  travelled_pub_ = pnh_.advertise<nav_msgs::Path>("travelled_path", 1);
  limits_pub_ = pnh_.advertise<nasmc::DriveLimits>("limits", 1, true);
  publish_limits();
  odom_sub_ = nh_.subscribe("odom", 20, &ControllerNode::on_odometry, this,
                            ros::TransportHints().tcpNoDelay());
  path_sub_ = nh_.subscribe("reference_trajectory", 1, &ControllerNode::on_reference_path, this);
  start_srv_ = pnh_.advertiseService("start", &ControllerNode::on_start, this);
  stop_srv_ = pnh_.advertiseService("stop", &ControllerNode::on_stop, this);
  reset_srv_ = pnh_.advertiseService("reset", &ControllerNode::on_reset, this);
  save_srv_ = pnh_.advertiseService("save_weights", &ControllerNode::on_save_weights, this);
}

void ControllerNode::setup_reconfigure() {
  for (const std::string& key : unmatched_gain_keys())
    ROS_WARN(
        "dynamic_reconfigure field for '%s' has no matching controller "
        "setting; it is ignored",
        key.c_str());
  reconfigure_.reset(
      new dynamic_reconfigure::Server<nasmc::NasmcGainsConfig>(reconfigure_mutex_, pnh_));
  nasmc::NasmcGainsConfig current;
  gains_from_settings(settings_with_own_limits(), &current);
  reconfigure_->updateConfig(current);
  reconfigure_->setCallback(
      [this](nasmc::NasmcGainsConfig& config, uint32_t level) { on_reconfigure(config, level); });
}

void ControllerNode::setup_telemetry() {
#ifdef NASMC_HAVE_TELEMETRY
  bool telemetry = false;
  pnh_.param("telemetry", telemetry, false);
  if (!telemetry) return;
  nasmc::TelemetryOptions options;
  std::string ns = nh_.getNamespace();
  std::string channel = "NASMC_TELEMETRY";
  if (ns != "/" && !ns.empty()) {
    std::string tag = ns.substr(ns.find_first_not_of('/'));
    for (char& c : tag) c = (c == '/') ? '_' : static_cast<char>(std::toupper(c));
    channel += "_" + tag;
  }
  pnh_.param<std::string>("lcm_url", options.url, options.url);
  pnh_.param<std::string>("lcm_channel", options.channel, channel);
  telemetry_.reset(new nasmc::TelemetryPublisher(options));
  if (!telemetry_->ok()) ROS_WARN("telemetry disabled: %s", telemetry_->error().c_str());
  else ROS_INFO("  telemetry on LCM %s channel %s", options.url.c_str(), options.channel.c_str());
#endif
}

void ControllerNode::setup_diagnostics() {
  using diagnostic_updater::FrequencyStatusParam;
  using diagnostic_updater::TimeStampStatusParam;
  const DiagnosticThresholds& t = diagnostic_thresholds_;
  const double t0 = controller_.settings.t0;
  odometry_rate_[0] = odometry_rate_[1] = 1.0 / t0;
  saturation_ = SaturationWindow(static_cast<std::size_t>(std::ceil(t.saturation_window / t0)));
  diagnostics_.reset(new diagnostic_updater::Updater(nh_, pnh_));
  std::string hardware = driver_namespace_.empty() ? nh_.resolveName("odom") : driver_namespace_;
  diagnostics_->setHardwareID(nh_.resolveName(hardware));
  odometry_rate_status_.reset(new diagnostic_updater::FrequencyStatus(
      FrequencyStatusParam(&odometry_rate_[0], &odometry_rate_[1], t.rate_tolerance, t.rate_window),
      "odometry rate"));
  // Stamps up to 0.1 s in the future (clock skew) or ~odom_timeout old.
  odometry_age_status_.reset(new diagnostic_updater::TimeStampStatus(
      TimeStampStatusParam(-0.1, odom_timeout_), "odometry age"));
  diagnostics_->add(*odometry_rate_status_);
  diagnostics_->add(*odometry_age_status_);
  diagnostics_->add("tracking", this, &ControllerNode::diagnose_tracking);
  diagnostics_->add("command saturation", this, &ControllerNode::diagnose_saturation);
  diagnostics_->add("limits", this, &ControllerNode::diagnose_limits);
  diagnostics_->add("command delay", this, &ControllerNode::diagnose_delay);
  diagnostics_->add("adaptation", this, &ControllerNode::diagnose_adaptation);
  diagnostics_->add("telemetry", this, &ControllerNode::diagnose_telemetry);
}

void ControllerNode::diagnose_tracking(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  TrackingSnapshot s;
  s.running = running_;
  s.have_step = stepped_since_start_;
  s.position_error = last_position_error_;
  s.bound = supervisor_.position_bound();
  s.supervisor_stopped = stopped_by_supervisor_;
  s.jump_stopped = stopped_by_jump_;
  s.stop_reason = supervisor_.reason();
  tracking_status(s, diagnostic_thresholds_, &stat);
}

void ControllerNode::diagnose_saturation(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  saturation_status(saturation_, diagnostic_thresholds_, &stat);
}

void ControllerNode::diagnose_limits(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  limits_status(describe_limits(limits_in_effect_), controller_.settings.max_accel,
                last_output_.accel_limit, last_output_.status, &stat);
}

void ControllerNode::diagnose_delay(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  delay_status(last_output_.delay_steps, controller_.settings.delay_steps == NASMC_DELAY_AUTO,
               diagnostic_thresholds_, &stat);
}

void ControllerNode::diagnose_adaptation(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  adaptation_status(controller_, diagnostic_thresholds_, &stat);
}

void ControllerNode::diagnose_telemetry(diagnostic_updater::DiagnosticStatusWrapper& stat) {
#ifdef NASMC_HAVE_TELEMETRY
  if (telemetry_) {
    const uint64_t dropped = telemetry_->dropped();
    telemetry_status(true, dropped, telemetry_dropped_reported_,
                     telemetry_->ok() ? "" : telemetry_->error(), &stat);
    telemetry_dropped_reported_ = dropped;
    return;
  }
#endif
  telemetry_status(false, 0, 0, "", &stat);
}

// After the publishers: a latched message may arrive at the first spin.
void ControllerNode::listen_to_driver() {
  if (driver_ == Driver::kRosAria) {
    driver_description_sub_ = nh_.subscribe(driver_namespace_ + "/parameter_descriptions", 1,
                                            &ControllerNode::on_driver_description, this);
    driver_update_sub_ = nh_.subscribe(driver_namespace_ + "/parameter_updates", 1,
                                       &ControllerNode::on_driver_update, this);
  } else if (driver_ == Driver::kP2os) {
    // p2os reads its parameters once at its start; a change means a
    // restarted driver. Cached reads: no call to the master once subscribed.
    p2os_poll_timer_ = nh_.createWallTimer(
        ros::WallDuration(2.0), [this](const ros::WallTimerEvent&) { read_p2os_parameters(true); });
  }
  if (driver_ != Driver::kNone)
    driver_wait_timer_ = nh_.createWallTimer(ros::WallDuration(driver_limits_wait_),
                                             &ControllerNode::on_driver_wait, this, true);
}

void ControllerNode::start_loop() {
  publish_reference_path();
  running_ = autostart_;
  resume_pending_ = true;
  timer_ = nh_.createTimer(ros::Duration(controller_.settings.t0), &ControllerNode::on_timer, this);
  path_timer_ = nh_.createTimer(ros::Duration(1.0), &ControllerNode::on_path_timer, this);
  last_report_wall_ = wall_now();
}

void ControllerNode::read_geometry() {
  std::string param_name, left, right, base;
  pnh_.param<std::string>("robot_description_param", param_name, "robot_description");
  pnh_.param<std::string>("left_wheel_joint", left, "left_wheel_joint");
  pnh_.param<std::string>("right_wheel_joint", right, "right_wheel_joint");
  pnh_.param<std::string>("base_frame", base, "base_link");
  bool use_urdf = true;
  pnh_.param("use_robot_description", use_urdf, true);

  std::string xml;
  if (use_urdf && nh_.getParam(param_name, xml)) {
    geometry_ = drive_geometry_from_urdf(xml, left, right, base);
    urdf_source_ = "URDF " + nh_.resolveName(param_name);
    ROS_INFO(
        "geometry from %s: wheel radius %.4f m, track %.4f m, axle at "
        "(%.4f, %.4f) m in %s, wheel limit %.3f rad/s",
        nh_.resolveName(param_name).c_str(), geometry_.wheel_radius, geometry_.track_width,
        geometry_.axle_offset[0], geometry_.axle_offset[1], base.c_str(),
        geometry_.wheel_max_speed);
  } else {
    double radius, track, wheel_max;
    pnh_.param("wheel_radius", radius, 0.0825);
    pnh_.param("track_width", track, 0.33);
    pnh_.param("wheel_max_speed", wheel_max, 0.0);
    geometry_ = drive_geometry_from_values(radius, track, wheel_max);
    urdf_source_ = "~wheel_max_speed";
    double offset[2] = {0, 0};
    pnh_.param("axle_offset_x", offset[0], 0.0);
    pnh_.param("axle_offset_y", offset[1], 0.0);
    geometry_.axle_offset[0] = offset[0];
    geometry_.axle_offset[1] = offset[1];
    if (use_urdf)
      ROS_WARN(
          "no URDF at %s: geometry from parameters (~wheel_radius %.4f m, "
          "~track_width %.4f m, ~axle_offset_x/y %.3f/%.3f m)",
          nh_.resolveName(param_name).c_str(), radius, track, offset[0], offset[1]);
  }
  for (const std::string& w : geometry_.warnings) ROS_WARN("%s", w.c_str());
}

nasmc_settings ControllerNode::settings_with_own_limits() const {
  nasmc_settings s = controller_.settings;
  for (int i = 0; i < 2; ++i) {
    s.max_speed[i] = own_max_speed_[i];
    s.max_accel[i] = own_max_accel_[i];
  }
  return s;
}

void ControllerNode::setup_driver_limits() {
  pnh_.param<std::string>("driver", driver_name_, "rosaria");
  if (driver_name_ == "rosaria") driver_ = Driver::kRosAria;
  else if (driver_name_ == "p2os") driver_ = Driver::kP2os;
  else if (driver_name_ == "none") driver_ = Driver::kNone;
  else
    throw std::invalid_argument(
        "~driver must be 'rosaria', 'p2os' or 'none', "
        "not '" +
        driver_name_ + "'");
  std::string ns;
  pnh_.param<std::string>("driver_namespace", ns, "");
  // RosAria's node is named RosAria; p2os_driver's executable names itself p2os.
  if (ns.empty()) ns = driver_ == Driver::kP2os ? "p2os" : "RosAria";
  driver_namespace_ = nh_.resolveName(ns);
  pnh_.param("driver_limits_wait", driver_limits_wait_, 5.0);
  if (!(driver_limits_wait_ > 0) || !std::isfinite(driver_limits_wait_))
    throw std::invalid_argument("~driver_limits_wait must be > 0 s");

  switch (driver_) {
    case Driver::kRosAria:
      rosaria_limits_.reset(new RosAriaLimitReader(driver_namespace_ + "/parameter_descriptions",
                                                   driver_namespace_ + "/parameter_updates"));
      ROS_INFO(
          "driver limits: RosAria's dynamic_reconfigure on %s/"
          "parameter_descriptions and parameter_updates (read as they come)",
          driver_namespace_.c_str());
      break;
    case Driver::kP2os:
      ROS_INFO("driver limits: p2os parameters under %s", driver_namespace_.c_str());
      // First read subscribes to the parameters: at start-up, before the
      // control loop exists.
      read_p2os_parameters(true);
      break;
    case Driver::kNone: ROS_INFO("driver limits: not read (~driver none)"); break;
  }
}

LimitSet ControllerNode::combined_limits() const {
  return combine_limits(own_max_speed_, own_max_accel_, urdf_max_speed_, urdf_source_,
                        driver_limits_);
}

void ControllerNode::apply_limits(const std::string& why) {
  const LimitSet next = combined_limits();
  if (!next.same_values(limits_in_effect_)) {
    double speed[2], accel[2];
    for (int i = 0; i < 2; ++i) {
      speed[i] = next.max_speed[i].value;
      accel[i] = next.max_accel[i].value;
    }
    nasmc_error_info info;
    if (nasmc_controller_set_limits(&controller_, speed, accel, &info) != NASMC_OK) {
      ROS_ERROR("limits after %s refused, keeping %s: %s", why.c_str(),
                describe_limits(limits_in_effect_).c_str(), info.message);
      return;
    }
    // The core starts observing again from the new limits.
    for (int i = 0; i < 2; ++i) last_output_.accel_limit[i] = accel[i];
    ROS_INFO("limits in effect after %s: %s", why.c_str(), describe_limits(next).c_str());
  } else {
    ROS_INFO("limits unchanged after %s: %s", why.c_str(), describe_limits(next).c_str());
  }
  limits_in_effect_ = next;
  publish_limits();
}

void ControllerNode::publish_limits() {
  nasmc::DriveLimits msg;
  msg.header.stamp = ros::Time::now();
  for (int i = 0; i < 2; ++i) {
    msg.max_speed[i] = limits_in_effect_.max_speed[i].value;
    msg.max_accel[i] = limits_in_effect_.max_accel[i].value;
    msg.max_speed_source[i] = limits_in_effect_.max_speed[i].source;
    msg.max_accel_source[i] = limits_in_effect_.max_accel[i].source;
    msg.own_max_speed[i] = own_max_speed_[i];
    msg.own_max_accel[i] = own_max_accel_[i];
    msg.urdf_max_speed[i] = urdf_max_speed_[i];
    msg.driver_max_speed[i] = driver_limits_.max_speed[i].value;
    msg.driver_accel[i] = driver_limits_.accel[i].value;
    msg.driver_decel[i] = driver_limits_.decel[i].value;
  }
  msg.driver = driver_name_;
  msg.driver_namespace = driver_namespace_;
  msg.driver_heard = driver_heard_;
  limits_pub_.publish(msg);
}

namespace {

std::string describe_driver(const DriverLimits& d) {
  char text[256];
  std::snprintf(text, sizeof text,
                "speed [%g m/s, %g rad/s], accel [%g m/s^2, %g rad/s^2], "
                "decel [%g m/s^2, %g rad/s^2] (0 = not given)",
                d.max_speed[0].value, d.max_speed[1].value, d.accel[0].value, d.accel[1].value,
                d.decel[0].value, d.decel[1].value);
  return text;
}

}  // namespace

void ControllerNode::on_driver_description(
    const dynamic_reconfigure::ConfigDescription::ConstPtr& msg) {
  if (!rosaria_limits_->on_description(*msg)) return;
  driver_limits_ = rosaria_limits_->limits();
  driver_heard_ = driver_heard_ || driver_limits_.any_known();
  ROS_INFO("driver limits from %s: %s", driver_description_sub_.getTopic().c_str(),
           describe_driver(driver_limits_).c_str());
  apply_limits(driver_description_sub_.getTopic());
}

void ControllerNode::on_driver_update(const dynamic_reconfigure::Config::ConstPtr& msg) {
  if (!rosaria_limits_->on_update(*msg)) return;
  driver_limits_ = rosaria_limits_->limits();
  driver_heard_ = driver_heard_ || driver_limits_.any_known();
  ROS_INFO("driver limits from %s: %s", driver_update_sub_.getTopic().c_str(),
           describe_driver(driver_limits_).c_str());
  apply_limits(driver_update_sub_.getTopic());
}

void ControllerNode::read_p2os_parameters(bool cached) {
  int count = 0;
  const char* const* names = p2os_limit_parameter_names(&count);
  std::map<std::string, double> found;
  for (int i = 0; i < count; ++i) {
    const std::string key = driver_namespace_ + "/" + names[i];
    double v = 0;
    if (cached ? ros::param::getCached(key, v) : ros::param::get(key, v)) found[names[i]] = v;
  }
  if (found == p2os_parameters_) return;
  p2os_parameters_ = found;
  const DriverLimits next = p2os_limits(found, driver_namespace_);
  const bool changed = !next.same_values(driver_limits_);
  driver_limits_ = next;
  if (!changed) return;
  driver_heard_ = driver_heard_ || next.any_known();
  ROS_INFO("driver limits from the parameters under %s: %s", driver_namespace_.c_str(),
           describe_driver(driver_limits_).c_str());
  // At start-up the controller does not exist yet: init() combines them.
  if (limits_pub_) apply_limits("p2os parameters under " + driver_namespace_);
}

void ControllerNode::on_driver_wait(const ros::WallTimerEvent&) {
  if (driver_heard_) return;
  ROS_INFO(
      "no limits from the driver under %s within %.1f s: keeping %s; "
      "they are taken whenever the driver gives them",
      driver_namespace_.c_str(), driver_limits_wait_, describe_limits(limits_in_effect_).c_str());
}

void ControllerNode::report_step_output(const nasmc_output& out) {
  if (out.status & NASMC_STATUS_LIMIT_OBSERVED)
    ROS_WARN_THROTTLE(10.0,
                      "the robot accelerates more slowly than the limit "
                      "applied: the controller uses [%.3f m/s^2, %.3f rad/s^2] "
                      "as observed; applied [%.3f m/s^2 (%s), %.3f rad/s^2 (%s)]",
                      out.accel_limit[0], out.accel_limit[1], limits_in_effect_.max_accel[0].value,
                      limits_in_effect_.max_accel[0].source.c_str(),
                      limits_in_effect_.max_accel[1].value,
                      limits_in_effect_.max_accel[1].source.c_str());
  if (out.status & NASMC_STATUS_MODEL_CHANGED)
    ROS_INFO_THROTTLE(10.0,
                      "the speed prediction error jumped (a load change?): the least squares fit "
                      "reopened its covariance; g_hat now [%.3f, %.3f]",
                      out.g_hat[0], out.g_hat[1]);
  if (out.kinematic_scale < last_kinematic_scale_)
    ROS_WARN(
        "the speed reference swung between its limits with the error not shrinking: the pose "
        "loop is faster than the robot follows (a firmware acceleration limit or a command delay "
        "the controller was not told?). Kinematic gains backed off to %.2f of kinematic.gain "
        "(floor kinematic.swing_floor %.2f); limits in effect [%.3f m/s^2, %.3f rad/s^2], delay %d",
        out.kinematic_scale, controller_.settings.kinematic_swing_floor, out.accel_limit[0],
        out.accel_limit[1], out.delay_steps);
  last_kinematic_scale_ = out.kinematic_scale;
  if (out.delay_steps != last_delay_steps_) {
    ROS_INFO("command delay in effect: %d samples (%s)", out.delay_steps,
             controller_.settings.delay_steps == NASMC_DELAY_AUTO
                 ? "estimated online, delay_steps auto"
                 : "fixed by delay_steps");
    last_delay_steps_ = out.delay_steps;
  }
}

void ControllerNode::load_initial_weights() {
  if (initial_weights_file_.empty()) return;
  // A bad file is fatal rather than silently ignored: the user asked for
  // trained weights and would otherwise run with untrained ones.
  initial_weights_ = load_weights_file(initial_weights_file_);
  std::string error;
  if (!apply_initial_weights(&error))
    throw WeightsError("weights file '" + initial_weights_file_ + "': " + error);
  have_initial_weights_ = true;
  ROS_INFO("initial weights loaded from '%s'", initial_weights_file_.c_str());
}

// The core checks them against the settings (g range, projection bounds).
bool ControllerNode::apply_initial_weights(std::string* error) {
  nasmc_error_info info;
  if (nasmc_controller_set_weights(&controller_, NASMC_NEURONS, &initial_weights_.w_f[0][0],
                                   initial_weights_.w_g, &initial_weights_.w_delta[0][0],
                                   &info) == NASMC_OK)
    return true;
  *error = info.message;
  return false;
}

void ControllerNode::call_enable_motors() {
  std::string service;
  pnh_.param<std::string>("enable_motors_service", service, "");
  if (service.empty()) return;
  double wait = 5.0;
  pnh_.param("enable_motors_wait", wait, 5.0);
  if (!ros::service::waitForService(service, ros::Duration(wait))) {
    ROS_WARN(
        "%s did not appear within %.1f s: motors not enabled by "
        "nasmc_node",
        service.c_str(), wait);
    return;
  }
  std_srvs::Empty call;
  if (ros::service::call(service, call)) ROS_INFO("motors enabled through %s", service.c_str());
  else ROS_WARN("call to %s failed: motors may be off", service.c_str());
}

bool ControllerNode::check_time_jump(const ros::Time& now) {
  const double t = now.toSec();
  const bool jumped = last_now_ >= 0 && t < last_now_;
  if (jumped) {
    // A restarted simulation or bag: every sample seen so far is stamped in
    // the new timeline's future. Forget it (it would be taken as fresh, and
    // every new one refused as stamped back in time); zero command until
    // odometry of the new timeline arrives; the rate limit then restarts.
    ++time_jumps_;
    ROS_WARN(
        "ROS time jumped backwards by %.3f s (%.3f -> %.3f s): odometry "
        "history dropped, zero command until fresh odometry (%llu jumps "
        "so far)",
        last_now_ - t, last_now_, t, static_cast<unsigned long long>(time_jumps_));
    have_odometry_ = false;
    last_verdict_ = OdometryVerdict::kAccepted;
    last_step_stamp_ = -1;
    resume_pending_ = true;
    if (!stopped_by_supervisor_) supervisor_.rearm();  // its timers are of the old timeline
  }
  last_now_ = t;
  return jumped;
}

void ControllerNode::on_odometry(const nav_msgs::Odometry::ConstPtr& msg) {
  const ros::Time now = ros::Time::now();
  check_time_jump(now);
  OdometrySample sample;
  const OdometryVerdict verdict = convert_odometry(*msg, geometry_.axle_offset, now.toSec(),
                                                   have_odometry_ ? latest_.stamp : -1.0, &sample);
  switch (verdict) {
    case OdometryVerdict::kAccepted: {
      const OdometrySample raw = sample;
      if (have_odometry_) {
        odometry_period_.add(sample.stamp - latest_.stamp);
        if (!latest_used_ && running_) ++odometry_skipped_;
        const OdometryJump jump = OdometryAnchor::check(
            last_driver_pose_, latest_.stamp, latest_.speed, raw.pose, raw.stamp, jump_limits_);
        if (jump.jumped) on_odometry_jump(jump, raw.pose);
      }
      anchor_.apply(raw.pose, sample.pose);
      std::memcpy(last_driver_pose_, raw.pose, sizeof last_driver_pose_);
      latest_ = sample;
      have_odometry_ = true;
      latest_receipt_wall_ = wall_now();
      latest_used_ = false;
      if (odometry_rate_status_) {
        odometry_rate_status_->tick();
        odometry_age_status_->tick(msg->header.stamp);
      }
      if (!msg->header.frame_id.empty()) frame_id_ = msg->header.frame_id;
      break;
    }
    case OdometryVerdict::kDuplicate: return;  // same sample again: nothing new, nothing wrong
    case OdometryVerdict::kNonFinite: ++rejected_non_finite_; break;
    case OdometryVerdict::kBackwards: ++rejected_backwards_; break;
  }
  last_verdict_ = verdict;
  if (verdict != OdometryVerdict::kAccepted) {
    ROS_WARN_THROTTLE(1.0,
                      "odometry rejected (%s; %llu non-finite, %llu "
                      "backwards so far): zero command until a good one comes",
                      verdict_name(verdict), static_cast<unsigned long long>(rejected_non_finite_),
                      static_cast<unsigned long long>(rejected_backwards_));
    return;
  }
  if (trigger_ == Trigger::kOdometry && running_ &&
      (last_step_stamp_ < 0 || sample.stamp - last_step_stamp_ >= 0.5 * controller_.settings.t0))
    control_period();
}

// A restarted driver's odometry starts over (RosAria: at the origin). The
// robot did not move: the new frame is mapped onto the old one, so the
// reference stays where it was relative to the robot, and with "stop" the
// robot also waits for ~start.
void ControllerNode::on_odometry_jump(const OdometryJump& jump, const double driver_pose[3]) {
  ++odometry_resets_;
  anchor_.reanchor(latest_.pose, driver_pose);
  resume_pending_ = true;  // the driver starts from rest
  const bool stop = on_odometry_reset_ == OnOdometryReset::kStop;
  char what[256];
  std::snprintf(what, sizeof what,
                "odometry jumped %.3f m and %.3f rad in %.3f s (limits ~odometry_jump_distance "
                "%.3f m, ~odometry_jump_angle %.3f rad past the last speed): a driver restart? "
                "Odometry is mapped onto the old frame (reset %llu)",
                jump.distance, jump.angle, jump.gap, jump_limits_.distance, jump_limits_.angle,
                static_cast<unsigned long long>(odometry_resets_));
  if (stop && running_) {
    running_ = false;
    stopped_by_jump_ = true;
    publish_zero();
    ROS_ERROR("%s; stopped (~on_odometry_reset stop): call ~start to go on", what);
  } else {
    ROS_WARN("%s; %s", what,
             stop ? "not running" : "tracking goes on (~on_odometry_reset reanchor)");
  }
}

// A reference faster than the robot may go is followed, but the error it
// costs is no controller's fault: say so, naming the value and the limit.
void ControllerNode::warn_if_too_fast(const std::string& what) const {
  const std::string problem =
      nasmc::trajectory_speed_problem(trajectory_, controller_.settings.max_speed);
  if (!problem.empty())
    ROS_WARN("%s cannot be tracked within the limits: %s", what.c_str(), problem.c_str());
}

void ControllerNode::on_reference_path(const nav_msgs::Path::ConstPtr& msg) {
  nasmc_trajectory t;
  std::string error;
  if (!trajectory_from_path(*msg, &t, &error)) {
    ROS_ERROR("reference_trajectory refused, keeping the current one: %s", error.c_str());
    return;
  }
  // ~trajectory/corner_accel blends a reference path's corners too
  t.corner_accel = trajectory_.corner_accel;
  trajectory_ = t;
  supervisor_.rearm();
  warn_if_too_fast("the reference path");
  // The path's stamps are its time law from now on: its own clock from 0.
  reference_clock_.reset();
  ROS_INFO("following a %d-pose reference path over %.2f s%s", t.waypoint_count,
           t.waypoint_time[t.waypoint_count - 1],
           t.corner_accel > 0.0 ? ", corners blended (~trajectory/corner_accel)" : "");
  publish_reference_path();
}

void ControllerNode::on_timer(const ros::TimerEvent& event) {
  const double now_wall = wall_now();
  if (last_tick_wall_ >= 0) period_wall_.add(now_wall - last_tick_wall_);
  last_tick_wall_ = now_wall;
  lateness_.add((event.current_real - event.current_expected).toSec());

  // Before the check below: a sample from before a jump looks fresh.
  check_time_jump(ros::Time::now());
  // In odometry-triggered mode the timer only acts when no step came.
  const bool steps_elsewhere =
      trigger_ == Trigger::kOdometry && running_ && have_odometry_ &&
      last_verdict_ == OdometryVerdict::kAccepted &&
      !odometry_is_stale(latest_.stamp, ros::Time::now().toSec(), odom_timeout_);
  if (!steps_elsewhere) control_period();
  if (diagnostics_) diagnostics_->update();

  if (report_period_ > 0 && now_wall - last_report_wall_ >= report_period_) {
    log_timing_summary();
    last_report_wall_ = now_wall;
  }
}

void ControllerNode::control_period() {
  const ros::Time now = ros::Time::now();
  check_time_jump(now);
  nasmc::ControllerState state = period_state(now);
  if (state.mode != nasmc::ControllerState::MODE_RUNNING) {
    hold(&state);
    return;
  }
  nasmc_input in = step_input();
  // No new odometry since the last step: x(k) = x(k-1) would read as a robot
  // that did not answer its command (g_hat towards g_min). Command, but learn
  // nothing from it.
  if (latest_used_) in.freeze_adaptation = 1;
  // The robot has been sent zero since the last step: the rate limit ramps
  // from there and no weight update is taken with the stale regressors.
  if (resume_pending_) {
    nasmc_controller_notify_stopped(&controller_);
  } else if (step_follows_a_skip(latest_.stamp, last_step_stamp_, controller_.settings.t0)) {
    in.freeze_adaptation = 1;
    ++steps_after_skip_;
  }

  nasmc_output out;
  const double step_start_wall = wall_now();
  nasmc_controller_step(&controller_, &in, &out);
  const double step_duration = wall_now() - step_start_wall;
  double command[2];
  send_command(out, command);
  const double rate = advance_reference_clock(out);
  resume_pending_ = false;
  last_step_stamp_ = latest_.stamp;
  report_step_output(out);
  last_output_ = out;
  saturation_.add((out.status & (NASMC_STATUS_SPEED_LIMITED | NASMC_STATUS_ACCEL_LIMITED)) != 0);

#ifdef NASMC_HAVE_TELEMETRY
  if (telemetry_)
    telemetry_->publish(static_cast<int64_t>(now.toNSec() / 1000), controller_, in, out,
                        step_duration);
#else
  (void)step_duration;
#endif

  double point[3];
  nasmc_base_to_control_point(latest_.pose, controller_.settings.a, point);
  publish_step_state(&state, in, out, command, rate, point);
  record_travelled(now, point);
  supervise_step(now, state.position_error);
}

void ControllerNode::supervise_step(const ros::Time& now, double position_error) {
  last_position_error_ = position_error;
  stepped_since_start_ = true;
  const SupervisorTrip trip = supervisor_.on_step(now.toSec(), position_error);
  if (trip != SupervisorTrip::kNone) on_supervisor_trip();
}

void ControllerNode::supervise_hold(const ros::Time& now, const nasmc::ControllerState& state) {
  const bool fresh = have_odometry_ && last_verdict_ == OdometryVerdict::kAccepted &&
                     !odometry_is_stale(latest_.stamp, now.toSec(), odom_timeout_);
  const bool judged = fresh && (state.mode == nasmc::ControllerState::MODE_IDLE ||
                                state.mode == nasmc::ControllerState::MODE_SUPERVISOR_STOP);
  if (!judged) {
    supervisor_.on_no_measurement();
    return;
  }
  const SupervisorTrip trip =
      supervisor_.on_zero_command(now.toSec(), latest_.speed, controller_.settings.max_accel);
  if (trip != SupervisorTrip::kNone) on_supervisor_trip();
}

// Zero command and no step (so no adaptation) until ~start.
void ControllerNode::on_supervisor_trip() {
  const bool was_running = running_;
  running_ = false;
  stopped_by_supervisor_ = true;
  publish_zero();
  ROS_ERROR("tracking supervisor: %s; %s: call ~start to go on", supervisor_.reason().c_str(),
            was_running ? "robot stopped" : "the robot stays commanded zero");
  if (diagnostics_) diagnostics_->force_update();
}

// What the node does this period (and why not a step), with what every
// ~state message carries.
nasmc::ControllerState ControllerNode::period_state(const ros::Time& now) const {
  nasmc::ControllerState state;
  state.header.stamp = now;
  state.header.frame_id = frame_id_;
  state.controller = nasmc_controller_type_name(controller_.settings.type);
  state.odometry_fault = nasmc::ControllerState::FAULT_NONE;
  state.supervisor_trip = static_cast<uint8_t>(supervisor_.tripped());
  state.stop_reason = supervisor_.reason();
  if (!running_ && stopped_by_supervisor_) {
    state.mode = nasmc::ControllerState::MODE_SUPERVISOR_STOP;
  } else if (!running_) {
    state.mode = nasmc::ControllerState::MODE_IDLE;
    if (stopped_by_jump_) state.odometry_fault = nasmc::ControllerState::FAULT_POSE_JUMP;
  } else if (!have_odometry_) {
    state.mode = nasmc::ControllerState::MODE_WAITING;
    state.odometry_fault = nasmc::ControllerState::FAULT_NO_ODOMETRY;
    ROS_WARN_THROTTLE(5.0, "no odometry on %s yet: sending zero", odom_sub_.getTopic().c_str());
  } else if (last_verdict_ != OdometryVerdict::kAccepted) {
    state.mode = nasmc::ControllerState::MODE_ODOMETRY_FAULT;
    state.odometry_fault = last_verdict_ == OdometryVerdict::kNonFinite
                               ? nasmc::ControllerState::FAULT_NON_FINITE
                               : nasmc::ControllerState::FAULT_BACKWARDS;
  } else if (odometry_is_stale(latest_.stamp, now.toSec(), odom_timeout_)) {
    state.mode = nasmc::ControllerState::MODE_ODOMETRY_FAULT;
    state.odometry_fault = nasmc::ControllerState::FAULT_STALE;
    ROS_WARN_THROTTLE(1.0,
                      "odometry on %s is %.3f s old (limit ~odom_timeout "
                      "%.3f s): zero command, adaptation frozen",
                      odom_sub_.getTopic().c_str(), now.toSec() - latest_.stamp, odom_timeout_);
  } else {
    state.mode = nasmc::ControllerState::MODE_RUNNING;
  }
  state.trajectory_time = reference_clock_.time();
  state.step = controller_.state.steps;
  if (have_odometry_) state.odometry_age = now.toSec() - latest_.stamp;
  for (int i = 0; i < 2; ++i) {
    state.max_speed[i] = controller_.settings.max_speed[i];
    state.max_accel[i] = controller_.settings.max_accel[i];
  }
  return state;
}

// No step: zero command, the last step's estimates, the reference clock held.
void ControllerNode::hold(nasmc::ControllerState* state) {
  if (running_) resume_pending_ = true;
  publish_zero();
  supervise_hold(state->header.stamp, *state);
  for (int i = 0; i < 2; ++i) state->accel_limit[i] = last_output_.accel_limit[i];
  state->delay_steps = last_output_.delay_steps;
  state->kinematic_scale = last_output_.kinematic_scale;
  state->reference_rate = 0;
  state->reference_lag = last_output_.reference_lag;
  state_pub_.publish(*state);
}

// The newest odometry and r_ref(k) .. r_ref(k+d+2) on the reference clock,
// spaced at its rate: the core reads as far ahead as the command delay needs.
nasmc_input ControllerNode::step_input() const {
  const double ref_rate =
      std::isfinite(last_output_.reference_rate) && last_output_.reference_rate > 0
          ? last_output_.reference_rate
          : 1.0;
  nasmc_input in;
  nasmc_input_fill(&in, latest_.pose, latest_.speed, &trajectory_, reference_clock_.time(),
                   ref_rate * controller_.settings.t0);
  return in;
}

void ControllerNode::send_command(const nasmc_output& out, double command[2]) {
  if (guard_command(out.u, controller_.settings.max_speed, command)) {
    ++guarded_commands_;
    ROS_ERROR_THROTTLE(1.0,
                       "controller output [%g, %g] was not finite or "
                       "beyond the limits; sent [%g, %g] (%llu times)",
                       out.u[0], out.u[1], command[0], command[1],
                       static_cast<unsigned long long>(guarded_commands_));
  }
  geometry_msgs::Twist twist;
  twist.linear.x = command[0];
  twist.angular.z = command[1];
  cmd_pub_.publish(twist);
  if (!latest_used_) {
    latency_.add(wall_now() - latest_receipt_wall_);
    latest_used_ = true;
  } else {
    ++odometry_reused_;
  }
}

// The governor's rate moves the reference clock; off, it is 1.
double ControllerNode::advance_reference_clock(const nasmc_output& out) {
  const nasmc_settings& s = controller_.settings;
  return s.governor_enabled ? reference_clock_.advance(out.reference_rate, s.governor_min_rate,
                                                       s.governor_max_rate)
                            : reference_clock_.advance(1.0, 1.0, 1.0);
}

void ControllerNode::publish_step_state(nasmc::ControllerState* state, const nasmc_input& in,
                                        const nasmc_output& out, const double command[2],
                                        double rate, const double point[3]) {
  for (int i = 0; i < 2; ++i) {
    state->reference[i] = in.ref[0][i];
    state->control_point[i] = point[i];
    state->pose_error[i] = out.pose_error[i];
    state->speed[i] = in.speed[i];
    state->x_ref[i] = out.x_ref[i];
    state->e[i] = out.e[i];
    state->s[i] = out.s[i];
    state->u[i] = command[i];
    state->f_hat[i] = out.f_hat[i];
    state->g_hat[i] = out.g_hat[i];
    state->delta_hat[i] = out.delta_hat[i];
    state->accel_limit[i] = out.accel_limit[i];
  }
  state->position_error = std::hypot(out.pose_error[0], out.pose_error[1]);
  state->weight_norm_f = out.weight_norm_f;
  state->weight_norm_g = out.weight_norm_g;
  state->weight_norm_delta = out.weight_norm_delta;
  // The weights flattened channel-major, as telemetry_t's Wf, Wg, Wdelta (for bags).
  static_assert(sizeof(state->w_f) == sizeof(controller_.state.w_f) &&
                    sizeof(state->w_delta) == sizeof(controller_.state.w_delta),
                "ControllerState.msg sizes w_f and w_delta for 5 neurons");
  std::memcpy(state->w_f.data(), controller_.state.w_f, sizeof(controller_.state.w_f));
  std::memcpy(state->w_delta.data(), controller_.state.w_delta, sizeof(controller_.state.w_delta));
  std::memcpy(state->w_g.data(), controller_.state.w_g, sizeof(controller_.state.w_g));
  state->f_structure = static_cast<uint8_t>(controller_.settings.f_structure);
  state->adaptation_law = static_cast<uint8_t>(controller_.settings.adaptation_law);
  state->delay_steps = out.delay_steps;
  state->kinematic_scale = out.kinematic_scale;
  state->reference_rate = rate;
  state->reference_lag = out.reference_lag;
  state->status = out.status;
  state->step = controller_.state.steps;
  state_pub_.publish(*state);
}

// Every travelled_path_stride-th control point, the last travelled_path_max.
void ControllerNode::record_travelled(const ros::Time& now, const double point[3]) {
  if (reference_clock_.steps() % static_cast<uint64_t>(travelled_path_stride_) != 0) return;
  geometry_msgs::PoseStamped pose;
  pose.header.stamp = now;
  pose.header.frame_id = frame_id_;
  pose.pose.position.x = point[0];
  pose.pose.position.y = point[1];
  pose.pose.orientation.z = std::sin(0.5 * point[2]);
  pose.pose.orientation.w = std::cos(0.5 * point[2]);
  travelled_ring_[travelled_next_] = pose;
  travelled_next_ = (travelled_next_ + 1) % travelled_ring_.size();
  travelled_count_ = std::min(travelled_count_ + 1, travelled_ring_.size());
}

void ControllerNode::on_path_timer(const ros::TimerEvent&) {
  if (travelled_pub_.getNumSubscribers() == 0) return;
  travelled_.header.stamp = ros::Time::now();
  travelled_.header.frame_id = frame_id_;
  const std::size_t n = travelled_ring_.size();
  travelled_.poses.resize(travelled_count_);
  for (std::size_t i = 0; i < travelled_count_; ++i)
    travelled_.poses[i] = travelled_ring_[(travelled_next_ + n - travelled_count_ + i) % n];
  travelled_pub_.publish(travelled_);
}

void ControllerNode::publish_reference_path() {
  double duration = reference_path_duration_;
  if (trajectory_.type == NASMC_TRAJ_WAYPOINTS)
    duration = trajectory_.waypoint_time[trajectory_.waypoint_count - 1];
  reference_path_pub_.publish(
      path_from_trajectory(trajectory_, duration, 0.5, frame_id_, ros::Time::now()));
}

void ControllerNode::publish_zero() { cmd_pub_.publish(geometry_msgs::Twist()); }

void ControllerNode::log_timing_summary() const {
  ROS_INFO("timer period (wall): %s", period_wall_.summary_ms().c_str());
  ROS_INFO("timer lateness (ROS time): %s", lateness_.summary_ms().c_str());
  ROS_INFO("odometry receipt -> cmd_vel publish: %s", latency_.summary_ms().c_str());
  ROS_INFO(
      "odometry period (stamps, T0 = %.1f ms): %s; %llu samples "
      "skipped (a newer one came before the step), %llu steps reused "
      "the previous sample",
      1e3 * controller_.settings.t0, odometry_period_.summary_ms().c_str(),
      static_cast<unsigned long long>(odometry_skipped_),
      static_cast<unsigned long long>(odometry_reused_));
  ROS_INFO("steps after a skipped odometry sample, learning held: %llu",
           static_cast<unsigned long long>(steps_after_skip_));
  ROS_INFO(
      "odometry rejected: %llu non-finite, %llu backwards; guarded "
      "commands: %llu; ROS time jumped backwards %llu times",
      static_cast<unsigned long long>(rejected_non_finite_),
      static_cast<unsigned long long>(rejected_backwards_),
      static_cast<unsigned long long>(guarded_commands_),
      static_cast<unsigned long long>(time_jumps_));
}

void ControllerNode::on_reconfigure(nasmc::NasmcGainsConfig& config, uint32_t /*level*/) {
  // The gains server shows and edits the node's own limits; the controller
  // runs on the tighter of them, the URDF's and the driver's.
  const nasmc_settings own = settings_with_own_limits();
  nasmc_settings candidate;
  std::string changes;
  LimitSet next;
  try {
    candidate = settings_with_gains(own, config, &changes);
    if (changes.empty()) return;
    next = combine_limits(candidate.max_speed, candidate.max_accel, urdf_max_speed_, urdf_source_,
                          driver_limits_);
  } catch (const std::exception& e) {
    ROS_ERROR("dynamic_reconfigure change refused, gains unchanged: %s", e.what());
    gains_from_settings(own, &config);
    return;
  }
  const double own_speed[2] = {candidate.max_speed[0], candidate.max_speed[1]};
  const double own_accel[2] = {candidate.max_accel[0], candidate.max_accel[1]};
  for (int i = 0; i < 2; ++i) {
    candidate.max_speed[i] = next.max_speed[i].value;
    candidate.max_accel[i] = next.max_accel[i].value;
  }
  // What has been learned is kept.
  nasmc_error_info info;
  if (nasmc_controller_update_settings(&controller_, &candidate, &info) != NASMC_OK) {
    ROS_ERROR("dynamic_reconfigure change refused: %s", info.message);
    gains_from_settings(own, &config);
    return;
  }
  for (int i = 0; i < 2; ++i) {
    own_max_speed_[i] = own_speed[i];
    own_max_accel_[i] = own_accel[i];
  }
  ROS_INFO("gains changed:%s", changes.c_str());
  if (!next.same_values(limits_in_effect_)) {
    ROS_INFO("limits in effect after dynamic_reconfigure: %s", describe_limits(next).c_str());
    for (int i = 0; i < 2; ++i) last_output_.accel_limit[i] = candidate.max_accel[i];
  }
  limits_in_effect_ = next;
  publish_limits();
}

bool ControllerNode::on_start(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (!running_) {
    running_ = true;
    resume_pending_ = true;
    supervisor_.rearm();  // the robot may have been moved while stopped
    stepped_since_start_ = false;
  }
  stopped_by_jump_ = false;
  stopped_by_supervisor_ = false;
  res.success = true;
  res.message = "running at trajectory time " + std::to_string(reference_clock_.time()) + " s";
  ROS_INFO("%s", res.message.c_str());
  return true;
}

bool ControllerNode::on_stop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  running_ = false;
  publish_zero();
  res.success = true;
  res.message = "stopped; the reference time is held";
  ROS_INFO("%s", res.message.c_str());
  return true;
}

bool ControllerNode::on_reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  nasmc_controller_reset(&controller_);
  std::string error;
  if (have_initial_weights_ && !apply_initial_weights(&error))
    ROS_ERROR("initial weights refused after the reset: %s", error.c_str());
  reference_clock_.reset();
  resume_pending_ = true;
  travelled_next_ = travelled_count_ = 0;
  if (!stopped_by_supervisor_) supervisor_.rearm();  // the reference starts over
  res.success = true;
  res.message =
      std::string("controller reset, reference time 0, weights ") +
      (have_initial_weights_ ? "from ~initial_weights_file" : "to their seeded initial values");
  ROS_INFO("%s", res.message.c_str());
  return true;
}

bool ControllerNode::on_save_weights(std_srvs::Trigger::Request&,
                                     std_srvs::Trigger::Response& res) {
  try {
    save_weights_file(weights_file_, weights_of(controller_.state));
    res.success = true;
    res.message = "weights saved to " + weights_file_;
    ROS_INFO("%s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_ERROR("save_weights: %s", e.what());
  }
  return true;
}

}  // namespace nasmc_node
