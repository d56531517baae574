// The simulated robot's firmware acceleration limits. A Pioneer's firmware
// has one rate for speeding up and another for slowing down on each
// channel (RosAria's trans_accel / trans_decel, rot_accel / rot_decel); the
// plant (nasmc/plant.h) has one rate per channel, so before each sample the
// simulator picks the rate that fits the command about to reach the motors.
#ifndef NASMC_NODE_SIM_FIRMWARE_HPP
#define NASMC_NODE_SIM_FIRMWARE_HPP

#include "nasmc/plant.h"

namespace nasmc_node {

struct FirmwareLimits {
  double accel[2] = {1.0, 5.0};  // [m/s^2, rad/s^2], > 0
  double decel[2] = {1.0, 5.0};
};

// The rate that moves the speed from `applied` towards `target`: decel when
// the speed's magnitude shrinks or its sign flips, accel otherwise.
double firmware_rate(double applied, double target, double accel, double decel);

// The command nasmc_plant_step(p, command) takes out of its delay line this
// sample (command itself without delay; a non-finite one counts as 0, as
// the plant does).
void plant_command_leaving(const nasmc_plant& p, const double command[2], double out[2]);

// What reaches a Pioneer's firmware: ARIA sends VEL in whole mm/s and RVEL
// in whole deg/s (ArMath::roundShort: to the nearest, halves away from
// zero). quantum[i] <= 0 leaves channel i alone.
void quantize_command(const double quantum[2], double command[2]);

// Sets p's per-channel rate for the coming nasmc_plant_step(p, command).
void apply_firmware_rates(const FirmwareLimits& limits, const double command[2], nasmc_plant* p);

// A stuck drive wheel (fault injection): the wheel's speed is held at zero,
// so of the command (v, w) only the other wheel's share reaches the motors:
// v = v_other / 2, w = +-v_other / track_width. wheel: -1 left, +1 right,
// 0 none (command unchanged).
void stuck_wheel_command(int wheel, double track_width, double command[2]);

}  // namespace nasmc_node

#endif
