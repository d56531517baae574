cmake_minimum_required(VERSION 3.13)  # add_link_options, target_link_options
project(nasmc C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(NASMC_BUILD_NODE "Build the ROS node, the simulated robot and the rostests" ON)
option(NASMC_TEST_REAL_DRIVER "Rostests against RosAria and AMRISim (scripts/install-pioneer-stack)" ON)
option(NASMC_BUILD_TELEMETRY "Build the LCM telemetry" ON)
option(NASMC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(NASMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs geometry_msgs nav_msgs sensor_msgs rosgraph_msgs std_srvs
  message_generation dynamic_reconfigure tf2_ros diagnostic_updater diagnostic_msgs)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# catkin_package() exports the libraries of its DEPENDS into nasmcConfig.cmake
# as they are: pkg-config and yaml-cpp's config give bare names or a target,
# which a dependent package could not resolve. Full paths instead.
pkg_check_modules(PC_LCM REQUIRED IMPORTED_TARGET lcm)
find_path(LCM_INCLUDE_DIR lcm/lcm.h HINTS ${PC_LCM_INCLUDE_DIRS})
find_library(LCM_LIBRARY NAMES lcm HINTS ${PC_LCM_LIBRARY_DIRS})
if(NOT LCM_INCLUDE_DIR OR NOT LCM_LIBRARY)
  message(FATAL_ERROR "lcm/lcm.h or liblcm not found: install liblcm-dev")
endif()
set(LCM_INCLUDE_DIRS ${LCM_INCLUDE_DIR})
set(LCM_LIBRARIES ${LCM_LIBRARY})
find_library(YAML_CPP_LIBRARY NAMES yaml-cpp HINTS ${YAML_CPP_CMAKE_DIR}/../..)
if(NOT YAML_CPP_LIBRARY)
  message(FATAL_ERROR "libyaml-cpp not found: install libyaml-cpp-dev")
endif()
set(yaml-cpp_INCLUDE_DIRS ${YAML_CPP_INCLUDE_DIR})
set(yaml-cpp_LIBRARIES ${YAML_CPP_LIBRARY})

# The Python programs of scripts/ are installed with catkin_install_python to
# an absolute destination, and then this is called for each. The workspace
# .ws lies inside the package, where rosrun of the devel space looks for
# programs too: it must find only scripts/NAME there. catkin makes no
# devel-space relay for an absolute destination; its copy for the install
# space, in the build tree, is made not executable here (install(PROGRAMS)
# sets the installed file's mode).
function(nasmc_python_program_installed script)
  get_filename_component(name ${script} NAME)
  set(copy ${CMAKE_CURRENT_BINARY_DIR}/catkin_generated/installspace/${name})
  if(EXISTS ${copy})
    execute_process(COMMAND chmod a-x ${copy})
  endif()
endfunction()

# ROS interfaces (messages, services, dynamic_reconfigure): before catkin_package.
if(NASMC_BUILD_NODE)
  include(${PROJECT_SOURCE_DIR}/cmake/ros_interfaces.cmake OPTIONAL)
endif()

# Every library behind a header of include/nasmc: controller.h and the rest of
# the C API (nasmc_core), config.hpp (nasmc_config, yaml-cpp), closed_loop.hpp
# (nasmc_simlib), sweep.hpp (nasmc_sweeplib), telemetry.hpp (nasmc_telemetry,
# LCM).
set(NASMC_EXPORTED_LIBRARIES nasmc_core nasmc_config nasmc_simlib nasmc_sweeplib)
if(NASMC_BUILD_TELEMETRY)
  list(APPEND NASMC_EXPORTED_LIBRARIES nasmc_telemetry)
endif()
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${NASMC_EXPORTED_LIBRARIES}
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs nav_msgs sensor_msgs
                 rosgraph_msgs std_srvs message_runtime dynamic_reconfigure tf2_ros
                 diagnostic_updater diagnostic_msgs
  DEPENDS yaml-cpp LCM)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

# ---------------------------------------------------------------------------
# C real-time core: C99, no ROS, no clock, no I/O, no allocation.
add_library(nasmc_core
  src/core/model.c
  src/core/kinematic.c
  src/core/rbf.c
  src/core/controller.c
  src/core/sliding.c
  src/core/baselines.c
  src/core/firmware.c
  src/core/swing_guard.c
  src/core/settings.c
  src/core/plant.c
  src/core/trajectory.c)
target_include_directories(nasmc_core PUBLIC include)
target_compile_options(nasmc_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion)
# The step calls its own helpers (RBF, kinematic law, clamp) many times;
# without this, -fPIC routes every such call through the PLT and forbids
# inlining. No symbol of the core is meant to be interposed.
include(CheckCCompilerFlag)
check_c_compiler_flag(-fno-semantic-interposition NASMC_HAVE_NO_INTERPOSITION)
if(NASMC_HAVE_NO_INTERPOSITION)
  target_compile_options(nasmc_core PRIVATE -fno-semantic-interposition)
endif()
# errno is never read: sqrt and friends may be inlined.
check_c_compiler_flag(-fno-math-errno NASMC_HAVE_NO_MATH_ERRNO)
if(NASMC_HAVE_NO_MATH_ERRNO)
  target_compile_options(nasmc_core PRIVATE -fno-math-errno)
endif()
target_link_libraries(nasmc_core m)

# Settings <-> YAML / key-value table, shared by the simulator and the node.
add_library(nasmc_config
  src/config/settings_table.cpp
  src/config/scenario.cpp)
target_include_directories(nasmc_config PUBLIC include ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(nasmc_config nasmc_core yaml-cpp)
# The config folder: the source tree's for the devel space; an installed
# library finds share/nasmc/config from its own location (installed_config_dir).
target_compile_definitions(nasmc_config PUBLIC
  NASMC_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
file(RELATIVE_PATH NASMC_CONFIG_FROM_LIB_DIR /${CATKIN_PACKAGE_LIB_DESTINATION}
  /${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
target_compile_definitions(nasmc_config PRIVATE
  NASMC_CONFIG_FROM_LIB_DIR="${NASMC_CONFIG_FROM_LIB_DIR}")
target_link_libraries(nasmc_config ${CMAKE_DL_LIBS})

# Closed-loop simulator.
add_library(nasmc_simlib src/sim/closed_loop.cpp src/sim/metrics.cpp)
target_include_directories(nasmc_simlib PUBLIC include)
target_link_libraries(nasmc_simlib nasmc_config nasmc_core)

add_executable(nasmc_sim src/sim/nasmc_sim_main.cpp)
target_link_libraries(nasmc_sim nasmc_simlib)
set_target_properties(nasmc_sim PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# Sweep of random scenarios, every controller in one process (bench/sweep).
add_library(nasmc_sweeplib src/sim/sweep.cpp)
target_link_libraries(nasmc_sweeplib nasmc_simlib)
add_executable(nasmc_sweep src/sim/sweep_main.cpp)
target_link_libraries(nasmc_sweep nasmc_sweeplib Threads::Threads)
set_target_properties(nasmc_sweep PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS nasmc_core nasmc_config nasmc_simlib nasmc_sweeplib
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS nasmc_sim nasmc_sweep RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/nasmc/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch urdf cfg DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Every program the package runs or offers at run time is installed (here and
# in cmake/*.cmake). The other executables of scripts/ and bench/ are
# developer tools that work on the source tree (build, format, fuzz, install
# the build's dependencies, benchmark into bench/results): they have no
# meaning in an install space, which catkin_lint cannot tell.
#catkin_lint: ignore uninstalled_script

# LCM telemetry (types, publisher thread, tools).
if(NASMC_BUILD_TELEMETRY)
  include(${PROJECT_SOURCE_DIR}/cmake/telemetry.cmake OPTIONAL)
endif()
if(TARGET nasmc_telemetry)
  target_compile_definitions(nasmc_sim PRIVATE NASMC_HAVE_TELEMETRY)
  target_link_libraries(nasmc_sim nasmc_telemetry)
endif()
# ROS node, simulated robot, rostests.
if(NASMC_BUILD_NODE)
  include(${PROJECT_SOURCE_DIR}/cmake/node.cmake OPTIONAL)
  # nasmc_identify and its rostest (it reads bags of the node's state).
  include(${PROJECT_SOURCE_DIR}/cmake/identify.cmake)
endif()

# The Eigen transcription of the paper's equations (test/reference_eigen.cpp):
# compiled once for test_core and the step-cost benchmark, the slowest file
# of the package to compile.
add_library(nasmc_reference_eigen STATIC EXCLUDE_FROM_ALL test/reference_eigen.cpp)
target_include_directories(nasmc_reference_eigen PUBLIC test ${EIGEN3_INCLUDE_DIR})
target_link_libraries(nasmc_reference_eigen nasmc_core)

option(NASMC_BUILD_BENCH "Build the benchmarks of bench/" ON)
if(NASMC_BUILD_BENCH)
  include(${PROJECT_SOURCE_DIR}/cmake/bench.cmake)
  if(NASMC_BUILD_NODE)
    include(${PROJECT_SOURCE_DIR}/cmake/bench_ros.cmake OPTIONAL)
  endif()
endif()

# libFuzzer harnesses (clang only); scripts/fuzz builds them on its own.
option(NASMC_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only)" OFF)
if(NASMC_FUZZ)
  # A developer build with clang's sanitizers, never installed: catkin_lint
  # would ask to install the harnesses.
  #catkin_lint: skip
  include(${PROJECT_SOURCE_DIR}/cmake/fuzz.cmake OPTIONAL)
endif()

# ---------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_core
    test/test_model.cpp
    test/test_kinematic.cpp
    test/test_controller_reference.cpp
    test/test_controller_laws.cpp
    test/test_controller_validation.cpp
    test/test_controller_initial_state.cpp
    test/test_controller_inputs.cpp
    test/test_controller_stability.cpp
    test/test_rbf.cpp
    test/test_controller_api.cpp
    test/test_plant_trajectory.cpp
    test/test_corner_blend.cpp)
  target_link_libraries(test_core nasmc_reference_eigen nasmc_core gtest_main)

  # The core's codes as the message and the telemetry type declare them.
  catkin_add_gtest(test_interface_codes test/test_interface_codes.cpp)
  target_link_libraries(test_interface_codes nasmc_core gtest_main)
  target_compile_definitions(test_interface_codes PRIVATE
    NASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(test_firmware test/test_firmware.cpp)
  target_link_libraries(test_firmware nasmc_core gtest_main)

  catkin_add_gtest(test_closed_loop test/test_closed_loop.cpp)
  target_link_libraries(test_closed_loop nasmc_simlib gtest_main)

  # Replaces malloc to count allocations: not with a sanitizer's allocator.
  if(NOT NASMC_SANITIZE)
    catkin_add_gtest(test_allocation test/test_allocation.cpp)
    target_link_libraries(test_allocation nasmc_core gtest_main)
  endif()

  # Sweep cases of every class for the NA-SMC, told and not told (about a second).
  catkin_add_gtest(test_sweep test/test_sweep.cpp)
  target_link_libraries(test_sweep nasmc_sweeplib gtest_main)

  catkin_add_gtest(test_swing_guard test/test_swing_guard.cpp)
  target_link_libraries(test_swing_guard nasmc_sweeplib gtest_main)

  catkin_add_gtest(test_config test/test_config.cpp)
  target_link_libraries(test_config nasmc_config gtest_main)

  catkin_add_gtest(test_edge_settings test/test_edge_settings.cpp)
  target_link_libraries(test_edge_settings nasmc_config gtest_main)

  # 10^7 NA-SMC steps with load changes: ~8 s in Release.
  catkin_add_gtest(test_soak test/test_soak.cpp)
  target_link_libraries(test_soak nasmc_core gtest_main)
endif()
