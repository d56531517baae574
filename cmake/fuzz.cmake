# libFuzzer harnesses of fuzz/ (clang only). Each harness is built with
# -fsanitize=fuzzer,address,undefined against its own copy of the core and
# config sources compiled with the same flags: nasmc_core itself is built
# without sanitizers and would hide faults inside the core.
#
# Included by the package's CMakeLists.txt (option NASMC_FUZZ) and by the
# standalone project fuzz/CMakeLists.txt that scripts/fuzz builds. Needs
# yaml-cpp found already; NASMC_FUZZ_ROOT is the package root.
if(NOT DEFINED NASMC_FUZZ_ROOT)
  set(NASMC_FUZZ_ROOT ${PROJECT_SOURCE_DIR})
endif()
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "fuzz harnesses need clang; skipped")
  return()
endif()

set(NASMC_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O2)
set(NASMC_FUZZ_CORE_SOURCES
  ${NASMC_FUZZ_ROOT}/src/core/model.c
  ${NASMC_FUZZ_ROOT}/src/core/kinematic.c
  ${NASMC_FUZZ_ROOT}/src/core/rbf.c
  ${NASMC_FUZZ_ROOT}/src/core/controller.c
  ${NASMC_FUZZ_ROOT}/src/core/sliding.c
  ${NASMC_FUZZ_ROOT}/src/core/firmware.c
  ${NASMC_FUZZ_ROOT}/src/core/swing_guard.c
  ${NASMC_FUZZ_ROOT}/src/core/baselines.c
  ${NASMC_FUZZ_ROOT}/src/core/settings.c
  ${NASMC_FUZZ_ROOT}/src/core/plant.c
  ${NASMC_FUZZ_ROOT}/src/core/trajectory.c)
set(NASMC_FUZZ_CONFIG_SOURCES
  ${NASMC_FUZZ_ROOT}/src/config/settings_table.cpp
  ${NASMC_FUZZ_ROOT}/src/config/scenario.cpp)

# fuzz-instrumented copies: fuzzer-no-link so the library has no main
add_library(nasmc_fuzz_core STATIC ${NASMC_FUZZ_CORE_SOURCES})
target_include_directories(nasmc_fuzz_core PUBLIC ${NASMC_FUZZ_ROOT}/include)
target_compile_options(nasmc_fuzz_core PRIVATE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O2)
target_link_libraries(nasmc_fuzz_core PUBLIC m)
set_target_properties(nasmc_fuzz_core PROPERTIES C_STANDARD 99)

add_library(nasmc_fuzz_config STATIC ${NASMC_FUZZ_CONFIG_SOURCES})
target_include_directories(nasmc_fuzz_config PUBLIC
  ${NASMC_FUZZ_ROOT}/include ${YAML_CPP_INCLUDE_DIR})
target_compile_options(nasmc_fuzz_config PRIVATE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O2)
target_compile_definitions(nasmc_fuzz_config PUBLIC
  NASMC_CONFIG_DIR="${NASMC_FUZZ_ROOT}/config")
target_link_libraries(nasmc_fuzz_config PUBLIC nasmc_fuzz_core yaml-cpp)

set(NASMC_FUZZ_HARNESSES fuzz_step fuzz_plant fuzz_scenario)
foreach(h fuzz_step fuzz_plant)
  add_executable(${h} ${NASMC_FUZZ_ROOT}/fuzz/${h}.c)
  target_link_libraries(${h} nasmc_fuzz_core)
endforeach()
add_executable(fuzz_scenario ${NASMC_FUZZ_ROOT}/fuzz/fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario nasmc_fuzz_config)
foreach(h ${NASMC_FUZZ_HARNESSES})
  target_include_directories(${h} PRIVATE ${NASMC_FUZZ_ROOT}/fuzz)
  target_compile_options(${h} PRIVATE ${NASMC_FUZZ_FLAGS})
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
