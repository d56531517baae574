<?xml version="1.0"?>
<!--
  The real driver stack without a robot: AMRISim (an emulated Pioneer
  firmware, headless under a private Xvfb) + RosAria on localhost:PORT +
  nasmc_node through nasmc.launch driver:=rosaria + robot_state_publisher.
  Build the stack first: scripts/install-pioneer-stack, then rebuild nasmc
  (its workspace overlays RosAria's).

    roslaunch nasmc amrisim.launch                      # P3-DX, pentagon
    roslaunch nasmc amrisim.launch model:=p2de trajectory:=circle
    roslaunch nasmc amrisim.launch telemetry:=true rviz:=true

  AMRISim runs in real time and gives every client a fresh robot at the
  origin, so a restarted RosAria starts over with its odometry at (0, 0, 0).
  Its firmware's acceleration limits (p3dx: 0.3 m/s^2, 100 deg/s^2) reach
  nasmc_node through RosAria's parameter_descriptions. Stopping the launch
  kills AMRISim (it ignores SIGINT/SIGTERM) and removes its world file.
-->
<launch>
  <!-- AMRISim robot model: p3dx (Pioneer 3-DX), p2de (the paper's Pioneer 2), p3at, ... -->
  <arg name="model" default="p3dx"/>
  <!-- TCP port of the emulated firmware; one per AMRISim on a machine. -->
  <arg name="port" default="8101"/>
  <!-- AMRISim's odometry error: none | random_init | random_each_update | constant -->
  <arg name="odometry_error" default="none"/>
  <arg name="ns" default="/"/>
  <arg name="urdf" default="$(find nasmc)/urdf/pioneer2dx.urdf"/>
  <arg name="trajectory" default="pentagon"/>
  <!-- [m/s^2] corner blending, as in nasmc.launch; 0 = sharp, empty = the files'. -->
  <arg name="corner_accel" default=""/>
  <!-- odometry (as nasmc.launch) | timer -->
  <arg name="trigger" default="odometry"/>
  <arg name="config" default="$(find nasmc)/config/nasmc.yaml"/>
  <arg name="overrides" default="$(find nasmc)/config/node.yaml"/>
  <arg name="read_driver_limits" default="true"/>
  <arg name="telemetry" default="false"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="log_dir" default=""/>
  <arg name="log_prefix" default="nasmc"/>
  <arg name="rviz" default="false"/>
  <arg name="output" default="screen"/>
  <!-- false: the launch leaves nasmc_node out (a test or a bench starts its own). -->
  <arg name="controller" default="true"/>
  <arg name="frame_prefix" default="$(eval '' if ns == '/' else ns.strip('/') + '/')"/>

  <group ns="$(arg ns)">
    <param name="robot_description" textfile="$(arg urdf)"/>

    <node pkg="nasmc" type="nasmc-amrisim" name="amrisim" output="$(arg output)"
          required="true"
          args="--model $(arg model) --port $(arg port) --odometry-error $(arg odometry_error)"/>

    <!-- RosAria exits when the firmware's port is not open yet (or when the
         connection drops): respawned, it connects once AMRISim is up. -->
    <node pkg="rosaria" type="RosAria" name="RosAria" output="$(arg output)"
          respawn="true" respawn_delay="1">
      <param name="port" value="localhost:$(arg port)"/>
      <param name="odom_frame" value="$(arg frame_prefix)odom"/>
      <param name="base_link_frame" value="$(arg frame_prefix)base_link"/>
      <param name="bumpers_frame" value="$(arg frame_prefix)bumpers"/>
      <param name="sonar_frame" value="$(arg frame_prefix)sonar"/>
    </node>

    <node pkg="robot_state_publisher" type="robot_state_publisher"
          name="robot_state_publisher">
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
    <arg name="output" value="$(arg output)"/>
    <arg name="telemetry" value="$(arg telemetry)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="log_dir" value="$(arg log_dir)"/>
    <arg name="log_prefix" value="$(arg log_prefix)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find nasmc)/rviz/nasmc.rviz"/>
</launch>
