<?xml version="1.0"?>
<!--
  LCM telemetry logging: lcm-logger writes every nasmc telemetry message into
  a dated file, LOG_DIR/LOG_PREFIX-YYYYmmdd-HHMMSS.lcmlog (LOG_DIR defaults to
  ~/.ros/nasmc_logs).
  Include it from a launch that runs nasmc_node with telemetry on:

    <include if="$(arg telemetry)" file="$(find nasmc)/launch/telemetry.launch">
      <arg name="lcm_url" value="$(arg lcm_url)"/>
    </include>

  or run it alone next to a robot:  roslaunch nasmc telemetry.launch
  Plot a log afterwards:  rosrun nasmc nasmc-plot ~/.ros/nasmc_logs/FILE.lcmlog
  Watch live:             rosrun nasmc nasmc-spy
-->
<launch>
  <!-- LCM network the node publishes on (its lcm_url parameter). -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <!-- Channels to record, a regular expression: the node's channel is
       NASMC_TELEMETRY_<NAMESPACE>, so the default records every robot. -->
  <arg name="channel" default="NASMC_TELEMETRY.*"/>
  <!-- Directory of the logs, created when missing; empty: $ROS_HOME/nasmc_logs,
       that is ~/.ros/nasmc_logs unless ROS_HOME is set. -->
  <arg name="log_dir" default=""/>
  <!-- First part of the file name: one logger per robot needs its own. -->
  <arg name="log_prefix" default="nasmc"/>
  <!-- [MB] a new piece of the log past this size (FILE.00, .01, ...); 0 = one file. -->
  <arg name="log_split_mb" default="0"/>
  <!-- With log_split_mb: keep only the newest this many pieces; 0 = every piece. -->
  <arg name="log_max_files" default="0"/>

  <node pkg="nasmc" type="nasmc-lcm-logger" name="nasmc_lcm_logger"
        output="screen"
        args="--lcm-url=$(arg lcm_url) --channel=$(arg channel) --dir=$(arg log_dir) --prefix=$(arg log_prefix) --split-mb=$(arg log_split_mb) --max-files=$(arg log_max_files)"/>
</launch>
