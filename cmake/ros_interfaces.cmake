# ROS interfaces of nasmc_node: its state and limits messages, the
# dynamic_reconfigure gains and the simulated robot's firmware limits.
# Included by the top-level CMakeLists.txt before catkin_package().
add_message_files(DIRECTORY msg FILES ControllerState.msg DriveLimits.msg)
generate_messages(DEPENDENCIES std_msgs)
generate_dynamic_reconfigure_options(cfg/NasmcGains.cfg cfg/PioneerSim.cfg)
