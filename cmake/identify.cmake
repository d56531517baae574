# Robot identification: nasmc_identify (scripts/, beside the
# nasmc_telemetry_log.py it imports, installed by telemetry.cmake) and its
# rostest on simulated logs of the five identified robots.
install(PROGRAMS scripts/nasmc_identify
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/identify/identify.test DEPENDENCIES nasmc_sim)
endif()
