// nasmc_node: the ROS side of the controller. It owns time, topics and
// safety; nasmc_controller_step does the control. One thread: the timer,
// the odometry callback, the services and dynamic_reconfigure all run from
// the global callback queue, so they never race.
#ifndef NASMC_NODE_CONTROLLER_NODE_HPP
#define NASMC_NODE_CONTROLLER_NODE_HPP

#include <climits>
#include <map>
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <boost/thread/recursive_mutex.hpp>

#include "drive_limits.hpp"
#include "nasmc/ControllerState.h"
#include "nasmc/NasmcGainsConfig.h"
#include "nasmc/controller.h"
#include "nasmc/trajectory.h"
#include "node_diagnostics.hpp"
#include "odometry_input.hpp"
#include "odometry_reset.hpp"
#include "reference_clock.hpp"
#include "ros_settings.hpp"
#include "timing_stats.hpp"
#include "tracking_supervisor.hpp"
#include "urdf_geometry.hpp"
#include "weights_file.hpp"

#ifdef NASMC_HAVE_TELEMETRY
#include "nasmc/telemetry.hpp"
#endif

namespace nasmc_node {

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

  // Reads and validates every parameter, loads weights, sets up topics.
  // Throws std::exception with a message naming the bad parameter.
  void init();

  // Sends a zero command now (shutdown, stop).
  void publish_zero();
  void log_timing_summary() const;

 private:
  enum class Trigger { kTimer, kOdometry };
  enum class Driver { kRosAria, kP2os, kNone };

  // init(), in order: the node's own parameters, the controller on the
  // limits in effect, the log, topics and services, dynamic_reconfigure,
  // telemetry, the driver's limits, the loop.
  void read_node_parameters();
  // ~max_position_error ... and the ~diagnostics/ thresholds.
  void read_supervision_parameters();
  void init_controller(nasmc_settings settings);
  void log_parameters(const ParamLog& log) const;
  void advertise_and_subscribe();
  void setup_reconfigure();
  void setup_telemetry();
  // /diagnostics (REP 107): odometry rate and age, tracking, saturation,
  // limits, delay, adaptation, telemetry.
  void setup_diagnostics();
  void diagnose_tracking(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnose_saturation(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnose_limits(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnose_delay(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnose_adaptation(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnose_telemetry(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void listen_to_driver();
  void start_loop();
  void read_geometry();
  // Limits: the tighter of the own settings, the URDF and the driver.
  // Reading the driver is asynchronous (latched topics, cached parameters):
  // control never waits for it, and the own limits hold until it speaks.
  void setup_driver_limits();
  LimitSet combined_limits() const;
  // The settings in effect with the node's own limits in place of the
  // combined ones: what dynamic_reconfigure shows and edits.
  nasmc_settings settings_with_own_limits() const;
  void apply_limits(const std::string& why);
  void publish_limits();
  void on_driver_description(const dynamic_reconfigure::ConfigDescription::ConstPtr& msg);
  void on_driver_update(const dynamic_reconfigure::Config::ConstPtr& msg);
  void read_p2os_parameters(bool cached);
  void on_driver_wait(const ros::WallTimerEvent&);
  // Warnings and news from a step's output (observed limit, delay).
  void report_step_output(const nasmc_output& out);
  void load_initial_weights();
  // initial_weights_ into the controller; false (and why) if refused.
  bool apply_initial_weights(std::string* error);
  void call_enable_motors();

  void on_odometry(const nav_msgs::Odometry::ConstPtr& msg);
  void on_odometry_jump(const OdometryJump& jump, const double driver_pose[3]);
  void on_reference_path(const nav_msgs::Path::ConstPtr& msg);
  void warn_if_too_fast(const std::string& what) const;
  void on_timer(const ros::TimerEvent& event);
  void on_path_timer(const ros::TimerEvent&);
  // One period: mode, input, step, command, publish.
  void control_period();
  nasmc::ControllerState period_state(const ros::Time& now) const;
  void hold(nasmc::ControllerState* state);
  // The supervisor's verdict on a step, or on a period of zero command.
  void supervise_step(const ros::Time& now, double position_error);
  void supervise_hold(const ros::Time& now, const nasmc::ControllerState& state);
  void on_supervisor_trip();
  nasmc_input step_input() const;
  void send_command(const nasmc_output& out, double command[2]);
  double advance_reference_clock(const nasmc_output& out);
  void publish_step_state(nasmc::ControllerState* state, const nasmc_input& in,
                          const nasmc_output& out, const double command[2], double rate,
                          const double point[3]);
  void record_travelled(const ros::Time& now, const double point[3]);
  // True (and odometry history cleared) when ROS time went backwards.
  bool check_time_jump(const ros::Time& now);
  void publish_reference_path();
  void on_reconfigure(nasmc::NasmcGainsConfig& config, uint32_t level);

  bool on_start(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&);
  bool on_stop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&);
  bool on_reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&);
  bool on_save_weights(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&);

  ros::NodeHandle nh_, pnh_;
  ros::Subscriber odom_sub_, path_sub_;
  ros::Publisher cmd_pub_, state_pub_, reference_path_pub_, travelled_pub_;
  ros::Publisher limits_pub_;
  ros::Subscriber driver_description_sub_, driver_update_sub_;
  ros::WallTimer driver_wait_timer_, p2os_poll_timer_;
  ros::ServiceServer start_srv_, stop_srv_, reset_srv_, save_srv_;
  ros::Timer timer_, path_timer_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<nasmc::NasmcGainsConfig>> reconfigure_;

  // Parameters (config/node.yaml documents each one).
  double odom_timeout_ = 0.3;
  Trigger trigger_ = Trigger::kTimer;
  std::string trigger_name_ = "timer";
  bool autostart_ = true;
  std::string weights_file_, initial_weights_file_;
  std::string frame_id_ = "odom";
  double reference_path_duration_ = 100.0;
  int travelled_path_stride_ = 5;
  int travelled_path_max_ = 2000;
  double report_period_ = 0;

  nasmc_controller controller_{};
  nasmc_trajectory trajectory_{};
  DriveGeometry geometry_;
  bool have_initial_weights_ = false;
  Weights initial_weights_{};

  // Limits and their sources.
  double own_max_speed_[2] = {0, 0}, own_max_accel_[2] = {0, 0};
  double urdf_max_speed_[2] = {0, 0};  // 0 = the URDF gives none
  std::string urdf_source_;
  Driver driver_ = Driver::kRosAria;
  std::string driver_name_ = "rosaria", driver_namespace_;
  double driver_limits_wait_ = 5.0;
  std::unique_ptr<RosAriaLimitReader> rosaria_limits_;
  std::map<std::string, double> p2os_parameters_;
  DriverLimits driver_limits_;
  bool driver_heard_ = false;
  LimitSet limits_in_effect_;
  int last_delay_steps_ = INT_MIN;     // delay reported last; INT_MIN = none yet
  double last_kinematic_scale_ = 1.0;  // swing guard's factor reported last
  nasmc_output last_output_{};         // for the ~state of periods without a step

  // Odometry seen so far.
  OdometrySample latest_;
  bool have_odometry_ = false;
  OdometryVerdict last_verdict_ = OdometryVerdict::kAccepted;
  double latest_receipt_wall_ = 0;
  bool latest_used_ = false;
  uint64_t rejected_non_finite_ = 0, rejected_backwards_ = 0;
  uint64_t odometry_skipped_ = 0;           // accepted, replaced before any step used it
  uint64_t steps_after_skip_ = 0;           // steps that learned nothing for a skipped sample
  uint64_t odometry_reused_ = 0;            // steps that used the previous sample again
  RunningStats odometry_period_;            // header stamp interval of accepted samples
  double last_now_ = -1;                    // ROS time last seen [s]
  uint64_t time_jumps_ = 0;                 // ROS time went backwards
  double last_driver_pose_[3] = {0, 0, 0};  // newest pose as the driver gave it
  OdometryAnchor anchor_;                   // driver frame -> the frame of the reference
  OdometryJumpLimits jump_limits_;
  OnOdometryReset on_odometry_reset_ = OnOdometryReset::kStop;
  uint64_t odometry_resets_ = 0;
  bool stopped_by_jump_ = false;  // stopped by a jump until ~start

  // Tracking supervisor (~max_position_error, ...): a trip stops the robot
  // until ~start.
  TrackingSupervisor supervisor_;
  bool stopped_by_supervisor_ = false;
  double last_position_error_ = 0;  // [m] of the last step
  bool stepped_since_start_ = false;

  // Diagnostics.
  DiagnosticThresholds diagnostic_thresholds_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  double odometry_rate_[2] = {10, 10};  // [Hz] min, max: 1/T0
  std::unique_ptr<diagnostic_updater::FrequencyStatus> odometry_rate_status_;
  std::unique_ptr<diagnostic_updater::TimeStampStatus> odometry_age_status_;
  SaturationWindow saturation_;
  uint64_t telemetry_dropped_reported_ = 0;

  // Run state.
  bool running_ = false;
  bool resume_pending_ = true;      // next step starts from a zero command
  ReferenceClock reference_clock_;  // tau: where r_ref is evaluated
  double last_step_stamp_ = -1;
  uint64_t guarded_commands_ = 0;
  // The last travelled_path_max poses, a ring allocated (and touched) at
  // start, copied in order into travelled_ (its capacity reserved then too)
  // to publish: the node's memory does not grow as the path fills.
  std::vector<geometry_msgs::PoseStamped> travelled_ring_;
  std::size_t travelled_next_ = 0, travelled_count_ = 0;
  nav_msgs::Path travelled_;

  // Timing.
  RunningStats period_wall_, lateness_, latency_;
  double last_tick_wall_ = -1;
  double last_report_wall_ = 0;

#ifdef NASMC_HAVE_TELEMETRY
  std::unique_ptr<nasmc::TelemetryPublisher> telemetry_;
#endif
};

}  // namespace nasmc_node

#endif
