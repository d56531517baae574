#include "sim_firmware.hpp"

#include <cmath>

namespace nasmc_node {

double firmware_rate(double applied, double target, double accel, double decel) {
  const bool slowing = applied * target < 0 || std::fabs(target) < std::fabs(applied);
  return slowing ? decel : accel;
}

void plant_command_leaving(const nasmc_plant& p, const double command[2], double out[2]) {
  const int n = p.settings.delay_steps + 1;
  for (int i = 0; i < 2; ++i) {
    // The plant writes the new command at queue_head and takes the slot
    // after it, the oldest; with no delay that is the new command.
    const double c = n == 1 ? command[i] : p.queue[(p.queue_head + 1) % n][i];
    out[i] = std::isfinite(c) ? c : 0.0;
  }
}

void quantize_command(const double quantum[2], double command[2]) {
  for (int i = 0; i < 2; ++i)
    if (quantum[i] > 0 && std::isfinite(command[i]))
      command[i] = quantum[i] * std::round(command[i] / quantum[i]);
}

void apply_firmware_rates(const FirmwareLimits& limits, const double command[2], nasmc_plant* p) {
  double leaving[2];
  plant_command_leaving(*p, command, leaving);
  for (int i = 0; i < 2; ++i)
    p->settings.max_accel[i] =
        firmware_rate(p->applied[i], leaving[i], limits.accel[i], limits.decel[i]);
}

void stuck_wheel_command(int wheel, double track_width, double command[2]) {
  if (wheel == 0) return;
  const double half = 0.5 * track_width * command[1];
  // The free wheel's speed: right = v + w b/2 with the left stuck, and so on.
  const double free_wheel = wheel < 0 ? command[0] + half : command[0] - half;
  command[0] = 0.5 * free_wheel;
  command[1] = (wheel < 0 ? 1.0 : -1.0) * free_wheel / track_width;
}

}  // namespace nasmc_node
