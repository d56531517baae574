<?xml version="1.0"?>
<!--
  Simulated Pioneer (pioneer_sim_node, RosAria-compatible) + nasmc_node +
  robot_state_publisher with the Pioneer 2DX URDF.

    roslaunch nasmc sim.launch                         # real time
    roslaunch nasmc sim.launch fast:=true real_time_factor:=20
    roslaunch nasmc sim.launch rviz:=true

  fast:=true sets /use_sim_time and lets the simulator publish /clock,
  real_time_factor times faster than real time. Only one simulator in a
  graph may own /clock (clock_master); the others follow it.

  The simulator offers its firmware's acceleration limits as RosAria does
  (RosAria/parameter_descriptions dflt, RosAria/set_parameters);
  firmware_max_accel:="[0.3, 1.745]" (and firmware_max_decel) replace the
  scenario's plant.max_accel. nasmc_node reads them unless
  read_driver_limits:=false.

  telemetry:=true and record:=true log the run as in nasmc.launch: an
  lcm-logger log and a rosbag bag, side by side in ~/.ros/nasmc_logs
  (log_dir:=DIR), named <log_prefix>-YYYYmmdd-HHMMSS.lcmlog and .bag:

    roslaunch nasmc sim.launch fast:=true real_time_factor:=10 telemetry:=true record:=true
-->
<launch>
  <arg name="ns" default="/"/>
  <arg name="rviz" default="false"/>
  <arg name="trajectory" default="pentagon"/>
  <!-- [m/s^2] corner blending, as in nasmc.launch; 0 = sharp, empty = the files'. -->
  <arg name="corner_accel" default=""/>
  <!-- timer: step on a T0 timer; odometry: step on each odometry message. -->
  <arg name="trigger" default="timer"/>
  <!-- [s] wall period of the timing report; 0: only at shutdown. -->
  <arg name="report_period" default="0"/>
  <arg name="scenario" default="$(find nasmc)/config/scenarios/pentagon_disturbed.yaml"/>
  <arg name="config" default="$(find nasmc)/config/nasmc.yaml"/>
  <arg name="overrides" default="$(find nasmc)/config/node.yaml"/>
  <arg name="fast" default="false"/>
  <arg name="clock_master" default="$(arg fast)"/>
  <arg name="real_time_factor" default="1.0"/>
  <!-- [wall s] clock master only: before each sample, wait this long at most
       for the controller's command, so that a loaded machine slows the
       simulation instead of delaying the commands; 0 = never (a robot
       does not wait). -->
  <arg name="wait_for_command" default="0"/>
  <arg name="output" default="screen"/>
  <!-- LCM telemetry and lcm-logger, as in nasmc.launch. -->
  <arg name="telemetry" default="false"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <!-- rosbag record of the run, as in nasmc.launch. -->
  <arg name="record" default="false"/>
  <arg name="log_dir" default=""/>
  <arg name="log_prefix" default="nasmc"/>
  <arg name="log_split_mb" default="0"/>
  <arg name="log_max_files" default="0"/>
  <!-- [m/s^2, rad/s^2] as a YAML list; "" = the scenario's plant.max_accel. -->
  <arg name="firmware_max_accel" default=""/>
  <arg name="firmware_max_decel" default=""/>
  <!-- [m/s, rad/s] steps the simulated firmware rounds commands to, as a YAML
       list; "" = ARIA's whole mm/s and deg/s, "[0, 0]" = none (the C plant's). -->
  <arg name="firmware_command_quantum" default=""/>
  <arg name="read_driver_limits" default="true"/>
  <!-- false: the launch leaves nasmc_node out (a test or a bench starts its own). -->
  <arg name="controller" default="true"/>
  <arg name="frame_prefix" default="$(eval '' if ns == '/' else ns.strip('/') + '/')"/>

  <param if="$(arg fast)" name="/use_sim_time" value="true"/>

  <group ns="$(arg ns)">
    <param name="robot_description" textfile="$(find nasmc)/urdf/pioneer2dx.urdf"/>

    <node pkg="nasmc" type="pioneer_sim_node" name="RosAria" output="$(arg output)"
          required="true">
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="publish_clock" value="$(arg clock_master)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="wait_for_command" value="$(arg wait_for_command)"/>
      <param name="odom_frame" value="$(arg frame_prefix)odom"/>
      <param name="base_frame" value="$(arg frame_prefix)base_link"/>
      <rosparam if="$(eval firmware_max_accel != '')" param="max_accel"
                subst_value="true">$(arg firmware_max_accel)</rosparam>
      <rosparam if="$(eval firmware_max_decel != '')" param="max_decel"
                subst_value="true">$(arg firmware_max_decel)</rosparam>
      <rosparam if="$(eval firmware_command_quantum != '')" param="command_quantum"
                subst_value="true">$(arg firmware_command_quantum)</rosparam>
    </node>

    <node pkg="robot_state_publisher" type="robot_state_publisher"
          name="robot_state_publisher">
      <!-- robot_state_publisher adds the "/" itself. -->
      <param name="tf_prefix" value="$(eval frame_prefix.rstrip('/'))"/>
      <param name="publish_frequency" value="10.0"/>
    </node>
  </group>

  <include if="$(arg controller)" file="$(find nasmc)/launch/nasmc.launch">
    <arg name="driver" value="rosaria"/>
    <arg name="read_driver_limits" value="$(arg read_driver_limits)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="trajectory" value="$(arg trajectory)"/>
    <arg name="corner_accel" value="$(arg corner_accel)"/>
    <arg name="trigger" value="$(arg trigger)"/>
    <arg name="report_period" value="$(arg report_period)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="telemetry" value="$(arg telemetry)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="log_dir" value="$(arg log_dir)"/>
    <arg name="log_prefix" value="$(arg log_prefix)"/>
    <arg name="log_split_mb" value="$(arg log_split_mb)"/>
    <arg name="log_max_files" value="$(arg log_max_files)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find nasmc)/rviz/nasmc.rviz"/>
</launch>
