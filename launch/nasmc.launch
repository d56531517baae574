<?xml version="1.0"?>
<!--
  The NA-SMC controller for a real Pioneer.

    roslaunch nasmc nasmc.launch                       # RosAria, global names
    roslaunch nasmc nasmc.launch driver:=p2os ns:=robot1 trajectory:=circle

  driver:=rosaria  odom <- RosAria/pose, cmd_vel -> RosAria/cmd_vel, and
                   RosAria/enable_motors is called at start (enable_motors:=false
                   to skip).
  driver:=p2os     odom <- pose, cmd_vel -> cmd_vel. p2os keeps its motors off
                   until a p2os_msgs/MotorState with state 1 is published on
                   cmd_motor_state: do that yourself (nasmc does not depend on
                   p2os_msgs).
  Names are relative: with ns:=robot1 they resolve to /robot1/RosAria/pose etc.

  The acceleration and speed limits applied are the tighter of config's
  limits.*, the URDF's and the driver's, read under driver_namespace:
  RosAria's dynamic_reconfigure (trans_accel, trans_decel, rot_accel,
  rot_decel; the robot's own values are the dflt of parameter_descriptions)
  or p2os's max_xspeed, max_yawspeed, max_xaccel, max_yawaccel, max_xdecel,
  max_yawdecel parameters. read_driver_limits:=false ignores the driver.

  telemetry:=true runs lcm-logger (launch/telemetry.launch); record:=true
  runs rosbag record (launch/record.launch) of the odometry, cmd_vel,
  nasmc_node/state (under ns), /tf, /tf_static and /diagnostics. Both write
  into ~/.ros/nasmc_logs (log_dir:=DIR) with the launch's date:
  <log_prefix>-YYYYmmdd-HHMMSS.lcmlog and .bag. nasmc-plot reads either.
-->
<launch>
  <arg name="driver" default="rosaria"/>
  <!-- The driver node's namespace, relative to ns (RosAria's node is
       RosAria; the p2os_driver executable names itself p2os). -->
  <arg name="driver_namespace" default="$(eval 'p2os' if driver == 'p2os' else 'RosAria')"/>
  <arg name="read_driver_limits" default="true"/>
  <arg name="ns" default="/"/>
  <arg name="config" default="$(find nasmc)/config/nasmc.yaml"/>
  <arg name="node_config" default="$(find nasmc)/config/node.yaml"/>
  <!-- Extra parameters on top of both files (a test's or a robot's). -->
  <arg name="overrides" default="$(find nasmc)/config/node.yaml"/>
  <arg name="trajectory" default="pentagon"/>
  <!-- [m/s^2] blend the corners of polygons and waypoint paths (reference
       paths on reference_trajectory too) at this acceleration of the
       control point; 0 = sharp. About 0.4 of the firmware's TransAccel
       (README, "Corner blending"). Empty: the value of the files
       (config/node.yaml: 0). -->
  <arg name="corner_accel" default=""/>
  <!-- odometry: step on each odometry message (a real driver's packets are
       the robot's clock); timer: on a T0 timer, whose phase against the
       packets drifts: when it crosses them, every step uses a sample one
       packet old (through RosAria on AMRISim: 2.9-3.0 mm RMS on a
       circle instead of 1.2-1.3 mm, bench/amrisim). -->
  <arg name="trigger" default="odometry"/>
  <!-- [s] wall period of the timing report; 0: only at shutdown. -->
  <arg name="report_period" default="0"/>
  <arg name="enable_motors" default="true"/>
  <arg name="output" default="screen"/>
  <!-- LCM telemetry of every step; telemetry:=true also runs lcm-logger
       into ~/.ros/nasmc_logs/<log_prefix>-<date>.lcmlog (log_dir:=DIR). -->
  <arg name="telemetry" default="false"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="log_dir" default=""/>
  <arg name="log_prefix" default="nasmc"/>
  <!-- rosbag record into ~/.ros/nasmc_logs/<log_prefix>-<date>.bag. -->
  <arg name="record" default="false"/>
  <!-- [MB] both logs continue in a new piece past this size (every piece
       kept unless log_max_files > 0: then only the newest that many); 0 = one file. -->
  <arg name="log_split_mb" default="0"/>
  <arg name="log_max_files" default="0"/>

  <arg name="rosaria" value="$(eval driver == 'rosaria')"/>
  <arg name="p2os" value="$(eval driver == 'p2os')"/>
  <!-- An unknown driver stops roslaunch here with a division by zero in eval. -->
  <arg name="driver_is_known" value="$(eval 1 / int(driver in ('rosaria', 'p2os')))"/>

  <group ns="$(arg ns)">
    <node pkg="nasmc" type="nasmc_node" name="nasmc_node" output="$(arg output)"
          required="true">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam command="load" file="$(arg node_config)"/>
      <rosparam command="load" file="$(arg overrides)"/>
      <param name="trajectory/type" value="$(arg trajectory)"/>
      <param if="$(eval corner_accel != '')" name="trajectory/corner_accel" type="double"
             value="$(arg corner_accel)"/>
      <param name="trigger" value="$(arg trigger)"/>
      <param name="report_period" value="$(arg report_period)"/>
      <param name="driver" value="$(eval driver if read_driver_limits else 'none')"/>
      <param name="driver_namespace" value="$(arg driver_namespace)"/>
      <remap if="$(arg rosaria)" from="odom" to="RosAria/pose"/>
      <remap if="$(arg rosaria)" from="cmd_vel" to="RosAria/cmd_vel"/>
      <param if="$(eval rosaria and enable_motors)" name="enable_motors_service"
             value="RosAria/enable_motors"/>
      <remap if="$(arg p2os)" from="odom" to="pose"/>
      <param name="telemetry" value="$(arg telemetry)"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>
  <include if="$(arg telemetry)" file="$(find nasmc)/launch/telemetry.launch">
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="log_dir" value="$(arg log_dir)"/>
    <arg name="log_prefix" value="$(arg log_prefix)"/>
    <arg name="log_split_mb" value="$(arg log_split_mb)"/>
    <arg name="log_max_files" value="$(arg log_max_files)"/>
  </include>
  <include if="$(arg record)" file="$(find nasmc)/launch/record.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="odom_topic" value="$(eval 'pose' if p2os else 'RosAria/pose')"/>
    <arg name="cmd_vel_topic" value="$(eval 'cmd_vel' if p2os else 'RosAria/cmd_vel')"/>
    <arg name="log_dir" value="$(arg log_dir)"/>
    <arg name="log_prefix" value="$(arg log_prefix)"/>
    <arg name="log_split_mb" value="$(arg log_split_mb)"/>
    <arg name="log_max_files" value="$(arg log_max_files)"/>
  </include>
</launch>
