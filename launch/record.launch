<?xml version="1.0"?>
<!--
  rosbag recording of one controlled robot: nasmc-bag-recorder runs rosbag
  record into LOG_DIR/LOG_PREFIX-YYYYmmdd-HHMMSS.bag (LOG_DIR defaults to
  ~/.ros/nasmc_logs), beside telemetry.launch's .lcmlog of the same launch
  and with the same date. nasmc.launch and sim.launch include it with
  record:=true:

    roslaunch nasmc sim.launch fast:=true telemetry:=true record:=true

  It records the robot's odometry and cmd_vel, nasmc_node's ~state (in
  namespace ns), and the global /tf, /tf_static and /diagnostics. Plot a
  bag afterwards:  rosrun nasmc nasmc-plot ~/.ros/nasmc_logs/FILE.bag
-->
<launch>
  <!-- The robot's namespace: relative topics resolve in it. -->
  <arg name="ns" default="/"/>
  <!-- The topics nasmc_node's odom and cmd_vel are remapped to. -->
  <arg name="odom_topic" default="RosAria/pose"/>
  <arg name="cmd_vel_topic" default="RosAria/cmd_vel"/>
  <arg name="state_topic" default="nasmc_node/state"/>
  <!-- More topics, separated by spaces. -->
  <arg name="extra_topics" default=""/>
  <!-- Directory of the bags, created when missing; empty: $ROS_HOME/nasmc_logs,
       that is ~/.ros/nasmc_logs unless ROS_HOME is set. -->
  <arg name="log_dir" default=""/>
  <!-- First part of the file name: one recorder per robot needs its own. -->
  <arg name="log_prefix" default="nasmc"/>
  <!-- [MB] a new bag past this size (NAME_0.bag, _1.bag, ...); 0 = one bag. -->
  <arg name="log_split_mb" default="0"/>
  <!-- With log_split_mb: keep only the newest this many bags; 0 = every one. -->
  <arg name="log_max_files" default="0"/>

  <group ns="$(arg ns)">
    <node pkg="nasmc" type="nasmc-bag-recorder" name="nasmc_bag_recorder"
          output="screen"
          args="--dir=$(arg log_dir) --prefix=$(arg log_prefix) --split-mb=$(arg log_split_mb) --max-files=$(arg log_max_files) $(arg odom_topic) $(arg cmd_vel_topic) $(arg state_topic) /tf /tf_static /diagnostics $(arg extra_topics)"/>
  </group>
</launch>
