cmake_minimum_required(VERSION 3.13)
project(nasmc_install_check CXX)
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Only what nasmc exports: its include directory, its libraries and their
# dependencies (yaml-cpp, LCM, the ROS packages).
find_package(catkin REQUIRED COMPONENTS nasmc)
catkin_package()
message(STATUS "nasmc_install_check: nasmc_DIR=${nasmc_DIR}")

add_executable(step_controller src/step_controller.cpp)
target_include_directories(step_controller PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(step_controller ${catkin_LIBRARIES})
