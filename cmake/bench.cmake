# Benchmarks (bench/): not tests; run by bench/run, results in bench/results.
add_executable(nasmc_bench_step_cost bench/step_cost.cpp)
target_link_libraries(nasmc_bench_step_cost nasmc_reference_eigen nasmc_simlib)
add_executable(nasmc_bench_fleet bench/fleet.cpp)
target_link_libraries(nasmc_bench_fleet nasmc_config nasmc_core)
# Installed, to measure on the robot's own computer from an install space.
install(TARGETS nasmc_bench_step_cost nasmc_bench_fleet
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
