# LCM telemetry: message types generated from lcmtypes/*.lcm at build time
# (C for the node and the simulator, a Java jar for lcm-spy, Python for the
# tools), the publishing library, the soak and counting tools, and tests.
# Nothing generated is committed: it is generated in the build tree, copied
# into the devel space (where nasmc-spy, nasmc-plot and the tests find the
# jar and the Python types) and installed from the build tree.
# Included by the top-level CMakeLists.txt after the core targets and after
# PkgConfig::PC_LCM and Threads are found.

find_program(LCM_GEN_EXECUTABLE lcm-gen)
if(NOT LCM_GEN_EXECUTABLE)
  message(FATAL_ERROR "lcm-gen not found: install liblcm-bin")
endif()

file(GLOB NASMC_LCM_TYPES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
set(NASMC_LCM_C_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/c)
set(NASMC_LCM_JAVA_SRC_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/java)
set(NASMC_LCM_JAVA_CLASS_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/classes)
set(NASMC_LCM_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/python)
set(NASMC_LCM_JAR_BUILT ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes/nasmc_lcmtypes.jar)
# The devel-space copies.
set(NASMC_LCM_SHARE_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION})
set(NASMC_LCM_PYTHON_DIR ${NASMC_LCM_SHARE_DIR}/lcmtypes/python)
set(NASMC_LCM_JAR ${NASMC_LCM_SHARE_DIR}/java/nasmc_lcmtypes.jar)
set(NASMC_LCM_JAVA_CLASSPATH /usr/share/java/lcm.jar)

# One type per file, named like its struct: lcmtypes/foo_t.lcm holds
# `struct foo_t` of package nasmc.
set(NASMC_LCM_C_SOURCES)
set(NASMC_LCM_C_HEADERS)
set(NASMC_LCM_JAVA_SOURCES)
set(NASMC_LCM_PYTHON_SOURCES ${NASMC_LCM_PYTHON_BUILD_DIR}/nasmc/__init__.py)
set(NASMC_LCM_PYTHON_COPIES ${NASMC_LCM_PYTHON_DIR}/nasmc/__init__.py)
foreach(lcm_file ${NASMC_LCM_TYPES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND NASMC_LCM_C_SOURCES ${NASMC_LCM_C_DIR}/nasmc_${type_name}.c)
  list(APPEND NASMC_LCM_C_HEADERS ${NASMC_LCM_C_DIR}/nasmc_${type_name}.h)
  list(APPEND NASMC_LCM_JAVA_SOURCES ${NASMC_LCM_JAVA_SRC_DIR}/nasmc/${type_name}.java)
  list(APPEND NASMC_LCM_PYTHON_SOURCES ${NASMC_LCM_PYTHON_BUILD_DIR}/nasmc/${type_name}.py)
  list(APPEND NASMC_LCM_PYTHON_COPIES ${NASMC_LCM_PYTHON_DIR}/nasmc/${type_name}.py)
endforeach()

add_custom_command(
  OUTPUT ${NASMC_LCM_C_SOURCES} ${NASMC_LCM_C_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${NASMC_LCM_C_DIR}
  COMMAND ${LCM_GEN_EXECUTABLE} --c --c-cpath ${NASMC_LCM_C_DIR}
          --c-hpath ${NASMC_LCM_C_DIR} ${NASMC_LCM_TYPES}
  DEPENDS ${NASMC_LCM_TYPES}
  COMMENT "lcm-gen: C telemetry types"
  VERBATIM)

add_custom_command(
  OUTPUT ${NASMC_LCM_PYTHON_SOURCES} ${NASMC_LCM_PYTHON_COPIES}
  COMMAND ${CMAKE_COMMAND} -E remove_directory ${NASMC_LCM_PYTHON_BUILD_DIR}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${NASMC_LCM_PYTHON_BUILD_DIR}
  COMMAND ${LCM_GEN_EXECUTABLE} --python --ppath ${NASMC_LCM_PYTHON_BUILD_DIR}
          ${NASMC_LCM_TYPES}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${NASMC_LCM_PYTHON_BUILD_DIR}
          ${NASMC_LCM_PYTHON_DIR}
  DEPENDS ${NASMC_LCM_TYPES}
  COMMENT "lcm-gen: Python telemetry types"
  VERBATIM)
add_custom_target(nasmc_lcmtypes_python ALL DEPENDS ${NASMC_LCM_PYTHON_COPIES})

find_package(Java COMPONENTS Development)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE
   AND EXISTS ${NASMC_LCM_JAVA_CLASSPATH})
  add_custom_command(
    OUTPUT ${NASMC_LCM_JAR_BUILT} ${NASMC_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${NASMC_LCM_JAVA_SRC_DIR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${NASMC_LCM_JAVA_CLASS_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${NASMC_LCM_JAVA_SRC_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${NASMC_LCM_JAVA_CLASS_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${NASMC_LCM_SHARE_DIR}/java
    COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${NASMC_LCM_JAVA_SRC_DIR}
            ${NASMC_LCM_TYPES}
    # --release 8: classes that load in any JVM lcm-spy may run on.
    COMMAND ${Java_JAVAC_EXECUTABLE} --release 8 -nowarn -encoding UTF-8
            -cp ${NASMC_LCM_JAVA_CLASSPATH} -d ${NASMC_LCM_JAVA_CLASS_DIR}
            ${NASMC_LCM_JAVA_SOURCES}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${NASMC_LCM_JAR_BUILT}
            -C ${NASMC_LCM_JAVA_CLASS_DIR} .
    COMMAND ${CMAKE_COMMAND} -E copy ${NASMC_LCM_JAR_BUILT} ${NASMC_LCM_JAR}
    DEPENDS ${NASMC_LCM_TYPES}
    COMMENT "lcm-gen + javac: ${NASMC_LCM_JAR}"
    VERBATIM)
  add_custom_target(nasmc_lcmtypes_java ALL DEPENDS ${NASMC_LCM_JAR})
  install(FILES ${NASMC_LCM_JAR_BUILT}
    DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/java)
else()
  message(WARNING "javac, jar or ${NASMC_LCM_JAVA_CLASSPATH} missing: no "
                  "telemetry jar, lcm-spy will not decode nasmc types "
                  "(install default-jdk-headless liblcm-java)")
endif()

# Generated C types plus the publisher. Consumers (node, simulator) link
# this and include nasmc_telemetry_t.h through its include directories.
add_library(nasmc_telemetry
  ${NASMC_LCM_C_SOURCES}
  src/telemetry/telemetry_message.cpp
  src/telemetry/telemetry_publisher.cpp)
target_include_directories(nasmc_telemetry PUBLIC include)
# lcm-gen creates this folder at build time, for the package's own targets:
# catkin_lint knows generated files but not their folders, and takes every
# non-source PUBLIC path for an exported one. No target is exported
# (catkin exports include/, where these headers are installed).
#catkin_lint: ignore_once missing_directory external_interface_path
target_include_directories(nasmc_telemetry PUBLIC ${NASMC_LCM_C_DIR})
# LCM's include directory reaches the users of the generated headers
# through its imported target.
target_link_libraries(nasmc_telemetry PkgConfig::PC_LCM Threads::Threads)
target_compile_options(nasmc_telemetry PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow>)

set(NASMC_TELEMETRY_BIN_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
add_executable(nasmc_telemetry_soak src/telemetry/telemetry_soak_main.cpp)
target_link_libraries(nasmc_telemetry_soak nasmc_telemetry nasmc_core)
add_executable(nasmc_telemetry_count src/telemetry/telemetry_count_main.cpp)
target_link_libraries(nasmc_telemetry_count nasmc_telemetry)
set_target_properties(nasmc_telemetry_soak nasmc_telemetry_count PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${NASMC_TELEMETRY_BIN_DIR})

install(TARGETS nasmc_telemetry
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS nasmc_telemetry_soak nasmc_telemetry_count
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES ${NASMC_LCM_C_HEADERS}
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES ${NASMC_LCM_TYPES}
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/lcmtypes)
install(FILES ${NASMC_LCM_PYTHON_SOURCES}
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/lcmtypes/python/nasmc)
catkin_install_python(PROGRAMS scripts/nasmc-plot
  DESTINATION ${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
nasmc_python_program_installed(scripts/nasmc-plot)  # see CMakeLists.txt
install(PROGRAMS scripts/nasmc-spy scripts/nasmc-lcm-logger
  scripts/nasmc-telemetry-soak scripts/nasmc-bag-recorder
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# nasmc-plot imports the first from its own directory, the loggers source
# the second from theirs.
install(FILES scripts/nasmc_telemetry_log.py scripts/nasmc_log_file.sh
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_telemetry
    test/telemetry/test_spsc_queue.cpp
    test/telemetry/test_telemetry_publisher.cpp
    test/telemetry/test_telemetry_closed_loop.cpp)
  target_include_directories(test_telemetry PRIVATE src/telemetry)
  target_link_libraries(test_telemetry nasmc_telemetry nasmc_core gtest_main)

  catkin_add_gtest(test_telemetry_tools test/telemetry/test_telemetry_tools.cpp)
  target_link_libraries(test_telemetry_tools nasmc_telemetry nasmc_core gtest_main)
  target_compile_definitions(test_telemetry_tools PRIVATE
    NASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NASMC_LCM_JAR="${NASMC_LCM_JAR}"
    NASMC_LCM_PYTHON_DIR="${NASMC_LCM_PYTHON_DIR}"
    NASMC_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_telemetry_tools_work")
  # launch/telemetry.launch under rostest: lcm-logger into a dated file.
  add_rostest_gtest(test_telemetry_logging
    test/telemetry/telemetry_logging.test
    test/telemetry/test_telemetry_logging.cpp)
  target_link_libraries(test_telemetry_logging nasmc_telemetry nasmc_core)

  if(TARGET nasmc_sim)
    target_compile_definitions(test_telemetry_tools PRIVATE
      NASMC_SIM_EXECUTABLE="$<TARGET_FILE:nasmc_sim>")
    add_dependencies(test_telemetry_tools nasmc_sim)
  endif()
  if(TARGET nasmc_lcmtypes_java)
    add_dependencies(test_telemetry_tools nasmc_lcmtypes_java nasmc_lcmtypes_python)
  endif()
endif()
