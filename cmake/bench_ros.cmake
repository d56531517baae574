# ROS benchmark (bench/node_latency): a latency probe and a do-nothing relay
# to compare nasmc_node with. Included from CMakeLists.txt when both the
# benchmarks and the node are built; bench/node_latency/run drives them.
add_executable(nasmc_bench_latency_probe bench/node_latency/probe.cpp)
target_include_directories(nasmc_bench_latency_probe PRIVATE include
  ${catkin_INCLUDE_DIRS})
target_link_libraries(nasmc_bench_latency_probe nasmc_core ${catkin_LIBRARIES})
target_compile_options(nasmc_bench_latency_probe PRIVATE -Wall -Wextra -Wshadow)
# The probe reads nasmc_node's ~state (nasmc/ControllerState).
add_dependencies(nasmc_bench_latency_probe ${PROJECT_NAME}_generate_messages_cpp)

add_executable(nasmc_bench_latency_relay bench/node_latency/relay.cpp)
target_include_directories(nasmc_bench_latency_relay PRIVATE
  ${catkin_INCLUDE_DIRS})
target_link_libraries(nasmc_bench_latency_relay ${catkin_LIBRARIES})
target_compile_options(nasmc_bench_latency_relay PRIVATE -Wall -Wextra -Wshadow)
# Installed like the other benchmarks (cmake/bench.cmake).
install(TARGETS nasmc_bench_latency_probe nasmc_bench_latency_relay
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
