// The simulated firmware's acceleration and deceleration rates.
#include <cmath>

#include <gtest/gtest.h>

#include "sim_firmware.hpp"

namespace {

nasmc_plant plant_with_delay(int delay) {
  nasmc_plant_settings s;
  nasmc_plant_settings_default(&s);
  s.delay_steps = delay;
  nasmc_plant p;
  char message[128];
  EXPECT_EQ(0, nasmc_plant_init(&p, &s, message, sizeof message)) << message;
  return p;
}

}  // namespace

TEST(SimFirmware, SpeedingUpUsesAccelSlowingDownOrReversingUsesDecel) {
  using nasmc_node::firmware_rate;
  EXPECT_EQ(0.3, firmware_rate(0.0, 0.2, 0.3, 0.6));
  EXPECT_EQ(0.3, firmware_rate(-0.1, -0.2, 0.3, 0.6));
  EXPECT_EQ(0.6, firmware_rate(0.2, 0.1, 0.3, 0.6));
  EXPECT_EQ(0.6, firmware_rate(0.2, 0.0, 0.3, 0.6));
  EXPECT_EQ(0.6, firmware_rate(0.2, -0.2, 0.3, 0.6));
  EXPECT_EQ(0.3, firmware_rate(0.2, 0.2, 0.3, 0.6));  // holding: either
}

TEST(SimFirmware, CommandLeavingTheDelayLineIsTheOneTheFirmwareClamps) {
  for (int delay : {0, 1, 3}) {
    SCOPED_TRACE(delay);
    nasmc_plant p = plant_with_delay(delay);
    // Commands k = 1, 2, ...: the one leaving at sample k is k - delay.
    for (int k = 1; k <= 8; ++k) {
      const double command[2] = {0.01 * k, -0.01 * k};
      double leaving[2];
      nasmc_node::plant_command_leaving(p, command, leaving);
      const double expected = k > delay ? 0.01 * (k - delay) : 0.0;
      EXPECT_NEAR(expected, leaving[0], 1e-15) << k;
      EXPECT_NEAR(-expected, leaving[1], 1e-15) << k;
      nasmc_plant_step(&p, command);
      // Small steps: inside every rate limit, so applied = what left.
      EXPECT_NEAR(expected, p.applied[0], 1e-15) << k;
    }
  }
}

TEST(SimFirmware, RampsUpAtAccelAndDownAtDecel) {
  nasmc_plant p = plant_with_delay(0);
  nasmc_node::FirmwareLimits limits;
  limits.accel[0] = 0.3;
  limits.decel[0] = 0.6;
  const double t0 = p.settings.t0;
  const double go[2] = {0.3, 0.0}, stop[2] = {0.0, 0.0};
  nasmc_node::apply_firmware_rates(limits, go, &p);
  nasmc_plant_step(&p, go);
  EXPECT_NEAR(0.3 * t0, p.applied[0], 1e-12);
  for (int k = 0; k < 20; ++k) {
    nasmc_node::apply_firmware_rates(limits, go, &p);
    nasmc_plant_step(&p, go);
  }
  EXPECT_NEAR(0.3, p.applied[0], 1e-12);
  nasmc_node::apply_firmware_rates(limits, stop, &p);
  nasmc_plant_step(&p, stop);
  EXPECT_NEAR(0.3 - 0.6 * t0, p.applied[0], 1e-12);
}

TEST(SimFirmware, CommandsReachTheFirmwareInWholeMillimetresAndDegreesPerSecond) {
  const double quantum[2] = {0.001, M_PI / 180};
  double c[2] = {0.2004, 0.2};  // 0.2 rad/s = 11.46 deg/s
  nasmc_node::quantize_command(quantum, c);
  EXPECT_NEAR(0.200, c[0], 1e-12);
  EXPECT_NEAR(11 * M_PI / 180, c[1], 1e-12);
  const double coarse[2] = {0.25, 0.5};  // exact halves: away from zero
  double halves[2] = {-0.625, 1.25};
  nasmc_node::quantize_command(coarse, halves);
  EXPECT_EQ(-0.75, halves[0]);
  EXPECT_EQ(1.5, halves[1]);
  const double off[2] = {0, 0};
  double kept[2] = {0.12345, -0.6789};
  nasmc_node::quantize_command(off, kept);
  EXPECT_EQ(0.12345, kept[0]);
  EXPECT_EQ(-0.6789, kept[1]);
}

TEST(SimFirmware, AStuckWheelLeavesTheOtherWheelsShare) {
  const double b = 0.4;
  double left_stuck[2] = {0.3, 0.5};  // wheels: left 0.2, right 0.4 m/s
  nasmc_node::stuck_wheel_command(-1, b, left_stuck);
  EXPECT_NEAR(0.2, left_stuck[0], 1e-12);  // (0.4 + 0) / 2
  EXPECT_NEAR(1.0, left_stuck[1], 1e-12);  // (0.4 - 0) / b
  double right_stuck[2] = {0.3, 0.5};
  nasmc_node::stuck_wheel_command(+1, b, right_stuck);
  EXPECT_NEAR(0.1, right_stuck[0], 1e-12);   // (0 + 0.2) / 2
  EXPECT_NEAR(-0.5, right_stuck[1], 1e-12);  // (0 - 0.2) / b
  double free[2] = {0.3, 0.5};
  nasmc_node::stuck_wheel_command(0, b, free);
  EXPECT_EQ(0.3, free[0]);
  EXPECT_EQ(0.5, free[1]);
}
