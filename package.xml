<?xml version="1.0"?>
<package format="3">
  <name>nasmc</name>
  <version>0.1.0</version>
  <description>
    Discrete-time neuro-adaptive sliding-mode trajectory tracking for
    Pioneer-class differential-drive robots: a C99 real-time core, a roscpp
    node for RosAria and p2os, a simulated Pioneer, and LCM telemetry.
  </description>
  <maintainer email="nasmc@example.org">nasmc maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>lcm</depend>
  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>pkg-config</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>python3-dynamic-reconfigure</test_depend>
  <test_depend>gtest</test_depend>
</package>
