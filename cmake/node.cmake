# ROS side: nasmc_node (the controller), pioneer_sim_node (a RosAria-
# compatible simulated Pioneer), their pure-function tests and the rostests.
# Included by the top-level CMakeLists.txt after the core targets.

set(NASMC_NODE_WARNINGS -Wall -Wextra -Wshadow)

# Pure conversions: no ROS runtime, unit-tested without a roscore.
add_library(nasmc_node_support
  src/node/odometry_input.cpp
  src/node/odometry_reset.cpp
  src/node/urdf_geometry.cpp
  src/node/weights_file.cpp
  src/node/param_conversion.cpp
  src/node/reference_path.cpp
  src/node/sim_watchdog.cpp
  src/node/sim_firmware.cpp
  src/node/gain_reconfigure.cpp
  src/node/drive_limits.cpp
  src/node/reference_clock.cpp
  src/node/tracking_supervisor.cpp
  src/node/node_diagnostics.cpp)
# Its headers include ROS and urdfdom headers: each user adds those include
# directories itself (an exported external path would be fixed in the target).
set(NASMC_NODE_SUPPORT_DEP_INCLUDE_DIRS ${catkin_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})
target_include_directories(nasmc_node_support PUBLIC src/node include)
target_include_directories(nasmc_node_support PRIVATE
  ${NASMC_NODE_SUPPORT_DEP_INCLUDE_DIRS})
target_link_libraries(nasmc_node_support nasmc_config nasmc_core
  ${urdfdom_LIBRARIES} ${catkin_LIBRARIES} yaml-cpp)
# gain_reconfigure.cpp includes the generated NasmcGainsConfig.h.
add_dependencies(nasmc_node_support ${PROJECT_NAME}_gencfg)
target_compile_options(nasmc_node_support PRIVATE ${NASMC_NODE_WARNINGS})

add_executable(nasmc_node
  src/node/nasmc_node_main.cpp
  src/node/controller_node.cpp
  src/node/ros_settings.cpp)
target_include_directories(nasmc_node PRIVATE ${NASMC_NODE_SUPPORT_DEP_INCLUDE_DIRS})
target_link_libraries(nasmc_node nasmc_node_support nasmc_config
  ${catkin_LIBRARIES})
target_compile_options(nasmc_node PRIVATE ${NASMC_NODE_WARNINGS})
add_dependencies(nasmc_node ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)
if(TARGET nasmc_telemetry)
  target_link_libraries(nasmc_node nasmc_telemetry)
  target_compile_definitions(nasmc_node PRIVATE NASMC_HAVE_TELEMETRY=1)
endif()

add_executable(pioneer_sim_node
  src/node/pioneer_sim_main.cpp
  src/node/pioneer_sim.cpp)
target_include_directories(pioneer_sim_node PRIVATE
  ${NASMC_NODE_SUPPORT_DEP_INCLUDE_DIRS})
target_link_libraries(pioneer_sim_node nasmc_node_support nasmc_config
  nasmc_core ${catkin_LIBRARIES})
target_compile_options(pioneer_sim_node PRIVATE ${NASMC_NODE_WARNINGS})
# pioneer_sim.hpp includes the generated PioneerSimConfig.h.
add_dependencies(pioneer_sim_node ${PROJECT_NAME}_gencfg)

install(TARGETS nasmc_node_support
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS nasmc_node pioneer_sim_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# AMRISim headless, for launch/amrisim.launch.
catkin_install_python(PROGRAMS scripts/nasmc-amrisim
  DESTINATION ${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
nasmc_python_program_installed(scripts/nasmc-amrisim)  # see CMakeLists.txt

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_node_support
    test/ros/test_odometry_input.cpp
    test/ros/test_odometry_reset.cpp
    test/ros/test_urdf_geometry.cpp
    test/ros/test_weights_file.cpp
    test/ros/test_reference_path.cpp
    test/ros/test_param_conversion.cpp
    test/ros/test_gain_reconfigure.cpp
    test/ros/test_drive_limits.cpp
    test/ros/test_reference_clock.cpp
    test/ros/test_sim_firmware.cpp
    test/ros/test_tracking_supervisor.cpp
    test/ros/test_node_diagnostics.cpp
    test/ros/node_support_main.cpp)
  target_link_libraries(test_node_support nasmc_node_support)
  target_include_directories(test_node_support PRIVATE
    ${NASMC_NODE_SUPPORT_DEP_INCLUDE_DIRS})
  target_compile_definitions(test_node_support PRIVATE
    NASMC_URDF_DIR="${PROJECT_SOURCE_DIR}/urdf")

  # One gtest executable serves every closed-loop rostest (--gtest_filter).
  add_rostest_gtest(test_ros_tracking test/ros/tracking.test
    test/ros/test_ros_graph.cpp)
  target_link_libraries(test_ros_tracking ${catkin_LIBRARIES})
  target_include_directories(test_ros_tracking PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_ros_tracking nasmc_node pioneer_sim_node
    ${PROJECT_NAME}_generate_messages_cpp)
  foreach(rostest_file odometry_faults p2os_names two_robots)
    add_rostest(test/ros/${rostest_file}.test DEPENDENCIES test_ros_tracking)
  endforeach()
  add_rostest(test/ros/node_lifecycle.test DEPENDENCIES nasmc_node)
  # Limits read from the (simulated) driver, tracking under them, a live
  # change through the driver's dynamic_reconfigure server.
  add_rostest(test/ros/driver_limits.test DEPENDENCIES nasmc_node
    pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
  # Corner blending through the node (~trajectory/corner_accel).
  add_rostest(test/ros/corner_blend.test DEPENDENCIES nasmc_node
    pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
  add_rostest(test/ros/sim_firmware_limits.test DEPENDENCIES pioneer_sim_node)
  add_rostest(test/ros/sim_wait_for_command.test DEPENDENCIES pioneer_sim_node)
  add_rostest(test/ros/p2os_limits.test DEPENDENCIES nasmc_node
    ${PROJECT_NAME}_generate_messages_py)

  # Against the real driver stack (scripts/install-pioneer-stack): RosAria on
  # AMRISim's emulated Pioneer firmware, in real time. Without the stack they
  # fail, naming the script; -DNASMC_TEST_REAL_DRIVER=OFF leaves them out.
  if(NASMC_TEST_REAL_DRIVER)
    foreach(amrisim_test amrisim_driver amrisim_pentagon amrisim_circle)
      add_rostest(test/ros/amrisim/${amrisim_test}.test DEPENDENCIES nasmc_node
        ${PROJECT_NAME}_generate_messages_py)
    endforeach()
  else()
    message(STATUS "nasmc: rostests against RosAria and AMRISim left out (NASMC_TEST_REAL_DRIVER=OFF)")
  endif()

  # Fault injection and the LCM security test (test/ros/faults/): each test
  # starts, kills and restarts the nodes itself and owns or follows a fast
  # /clock, so each takes seconds.
  foreach(fault_test driver_restart clock_backwards odometry_half_rate
          odometry_double_rate lcm_bad_port lcm_no_multicast weights_refusals
          signal_telemetry lcm_inbound supervisor diagnostics)
    add_rostest(test/ros/faults/${fault_test}.test DEPENDENCIES nasmc_node
      pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
  endforeach()

  # sim.launch record:=true telemetry:=true: the bag and the LCM log of one
  # fast run give nasmc-plot the same figures' data.
  add_rostest(test/telemetry/bag_recording.test DEPENDENCIES nasmc_node
    pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
  # The loggers continue in new pieces past their split size.
  add_rostest(test/telemetry/log_pieces.test DEPENDENCIES nasmc_sim
    ${PROJECT_NAME}_generate_messages_py)
  # telemetry_t.step_time decoded from nasmc_node's and nasmc_sim's logs.
  add_rostest(test/telemetry/step_time_field.test DEPENDENCIES nasmc_node
    pioneer_sim_node nasmc_sim ${PROJECT_NAME}_generate_messages_py)

  # Two simulated hours (about 2 minutes at 60x): the node's memory stays
  # flat and tracking holds. Not in the sanitized build: the sanitizers'
  # allocator quarantine holds freed memory (the RSS would be theirs), and
  # its slowed robots would not reach 40x.
  if(NOT NASMC_SANITIZE)
    add_rostest(test/ros/long/long_run.test DEPENDENCIES nasmc_node
      pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
  endif()
endif()
