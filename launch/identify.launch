<?xml version="1.0"?>
<!--
  Identifies a Pioneer's dynamic model (2): nasmc_node drives the robot on
  the identification trajectory (a Lissajous path inside a square of side
  `size` about `center`, within `speed`, `accel`, `turn_rate` and
  `turn_accel`), nasmc_identify records nasmc_node/state into `bag` for
  `duration` seconds, fits theta1..theta6 and writes the YAML snippet
  (plant.theta, oracle.theta, adaptive.theta_init, IMC pid gains) to `out`;
  then the launch ends. To drive with it:
    roslaunch nasmc nasmc.launch overrides:=$HOME/.ros/nasmc_identify.yaml

    roslaunch nasmc identify.launch                          # RosAria robot
    roslaunch nasmc identify.launch driver:=p2os size:=3
    roslaunch nasmc identify.launch sim:=true real_time_factor:=20

  The reference starts at `center`, the control point of a robot at rest at
  the odometry origin facing +x; the square around it must be free. sim:=true runs pioneer_sim_node (scenario) on
  simulated time instead of a robot.
-->
<launch>
  <arg name="sim" default="false"/>
  <arg name="scenario" default="$(find nasmc)/config/scenarios/identification/identification.yaml"/>
  <arg name="real_time_factor" default="10.0"/>
  <!-- [wall s] sim only: the simulator waits this long at most for each
       command, so that a loaded machine does not turn into a varying delay -->
  <arg name="wait_for_command" default="0.5"/>
  <arg name="driver" default="rosaria"/>
  <arg name="ns" default="/"/>
  <arg name="config" default="$(find nasmc)/config/nasmc.yaml"/>
  <!-- [s] of ROS time recorded after the first control step -->
  <arg name="duration" default="240"/>
  <arg name="size" default="2.0"/>
  <!-- [m]: the control point (0.2 m ahead) of a robot at rest at the
       odometry origin facing +x, where the reference starts -->
  <arg name="center" default="[0.2, 0.0]"/>
  <arg name="speed" default="0.5"/>
  <arg name="accel" default="0.3"/>
  <arg name="turn_rate" default="1.745"/>
  <arg name="turn_accel" default="1.745"/>
  <arg name="bag" default="$(env HOME)/.ros/nasmc_identify.bag"/>
  <arg name="out" default="$(env HOME)/.ros/nasmc_identify.yaml"/>
  <!-- more nasmc_identify options (rosrun nasmc nasmc_identify help) -->
  <arg name="identify_args" default=""/>
  <arg name="output" default="screen"/>

  <include if="$(arg sim)" file="$(find nasmc)/launch/sim.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="fast" value="true"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="wait_for_command" value="$(arg wait_for_command)"/>
    <arg name="controller" value="false"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <include file="$(find nasmc)/launch/nasmc.launch">
    <arg name="driver" value="$(eval 'rosaria' if sim else driver)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="overrides" value="$(find nasmc)/config/identify.yaml"/>
    <arg name="trajectory" value="identification"/>
    <arg name="trigger" value="$(eval 'timer' if sim else 'odometry')"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <group ns="$(arg ns)">
    <!-- after the include: these replace config/identify.yaml's values -->
    <group ns="nasmc_node/trajectory">
      <param name="size" value="$(arg size)"/>
      <rosparam param="center" subst_value="true">$(arg center)</rosparam>
      <param name="speed" value="$(arg speed)"/>
      <param name="accel" value="$(arg accel)"/>
      <param name="turn_rate" value="$(arg turn_rate)"/>
      <param name="turn_accel" value="$(arg turn_accel)"/>
    </group>
    <node pkg="nasmc" type="nasmc_identify" name="nasmc_identify" output="$(arg output)"
          required="true"
          args="$(arg bag) --record $(arg duration) --topic nasmc_node/state --out $(arg out) $(arg identify_args)"/>
  </group>
</launch>
