// The simulated robot's command watchdog, as RosAria's: the last cmd_vel
// holds until it is older than the timeout (0.6 s), then the robot stops.
#ifndef NASMC_NODE_SIM_WATCHDOG_HPP
#define NASMC_NODE_SIM_WATCHDOG_HPP

namespace nasmc_node {

// The command the robot obeys at time now: zero when the motors are off,
// the last command is older than timeout (or none came yet), or it is not
// finite.
void watchdog_command(const double last_command[2], double last_command_time, double now,
                      double timeout, bool motors_enabled, double out[2]);

}  // namespace nasmc_node

#endif
