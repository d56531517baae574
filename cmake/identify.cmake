# Robot identification: nasmc_identify (scripts/, beside the
# nasmc_telemetry_log.py it imports, installed by telemetry.cmake) and its
# rostest on simulated logs of the five identified robots.
catkin_install_python(PROGRAMS scripts/nasmc_identify
  DESTINATION ${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
nasmc_python_program_installed(scripts/nasmc_identify)  # see CMakeLists.txt

if(CATKIN_ENABLE_TESTING)
  add_rostest(test/identify/identify.test DEPENDENCIES nasmc_sim)
  # identify.launch sim:=true as a user runs it, on its own master.
  add_rostest(test/identify/identify_launch.test DEPENDENCIES nasmc_node
    pioneer_sim_node ${PROJECT_NAME}_generate_messages_py)
endif()
