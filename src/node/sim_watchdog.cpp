#include "sim_watchdog.hpp"

#include <cmath>

namespace nasmc_node {

void watchdog_command(const double last_command[2], double last_command_time, double now,
                      double timeout, bool motors_enabled, double out[2]) {
  const bool fresh = now - last_command_time <= timeout;
  const bool finite = std::isfinite(last_command[0]) && std::isfinite(last_command[1]);
  for (int i = 0; i < 2; ++i) out[i] = (motors_enabled && fresh && finite) ? last_command[i] : 0.0;
}

}  // namespace nasmc_node
