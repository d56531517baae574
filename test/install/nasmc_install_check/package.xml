<?xml version="1.0"?>
<package format="3">
  <name>nasmc_install_check</name>
  <version>0.1.0</version>
  <description>
    A package outside nasmc's workspace that builds against nasmc's install
    space (test/install/test_install_space.sh): it finds nasmc with
    find_package(catkin COMPONENTS nasmc) and steps its controller.
  </description>
  <maintainer email="nasmc@example.org">nasmc maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>nasmc</depend>
</package>
