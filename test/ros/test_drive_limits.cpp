// Limits from several sources: the tighter wins, 0 means "not known", a
// channel's deceleration bounds it like its acceleration; RosAria's
// dflt / parameter_updates semantics; p2os's parameter conventions.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "drive_limits.hpp"

namespace {

using nasmc_node::combine_limits;
using nasmc_node::DriverLimits;
using nasmc_node::LimitSet;
using nasmc_node::p2os_limits;
using nasmc_node::RosAriaLimitReader;

const double kOwnSpeed[2] = {0.75, 1.745};
const double kOwnAccel[2] = {1.0, 5.0};
const double kNoUrdf[2] = {0, 0};
const char* const kDescriptions = "/RosAria/parameter_descriptions";
const char* const kUpdates = "/RosAria/parameter_updates";

dynamic_reconfigure::DoubleParameter param(const char* name, double value) {
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  return p;
}

// What RosAria publishes for a robot whose flash holds these values.
dynamic_reconfigure::ConfigDescription description(double trans_accel, double trans_decel,
                                                   double rot_accel, double rot_decel) {
  dynamic_reconfigure::ConfigDescription d;
  d.dflt.doubles = {param("trans_accel", trans_accel), param("trans_decel", trans_decel),
                    param("lat_accel", 0.0),           param("lat_decel", 0.0),
                    param("rot_accel", rot_accel),     param("rot_decel", rot_decel)};
  d.max.doubles = {param("trans_accel", 2.0), param("rot_accel", 6.98)};
  return d;
}

dynamic_reconfigure::Config update(double trans_accel, double trans_decel, double rot_accel,
                                   double rot_decel) {
  dynamic_reconfigure::Config c;
  c.doubles = {param("trans_accel", trans_accel), param("trans_decel", trans_decel),
               param("rot_accel", rot_accel), param("rot_decel", rot_decel)};
  return c;
}

}  // namespace

TEST(CombineLimits, NothingKnownKeepsTheOwnSettings) {
  const LimitSet l = combine_limits(kOwnSpeed, kOwnAccel, kNoUrdf, "URDF", DriverLimits());
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(kOwnSpeed[i], l.max_speed[i].value);
    EXPECT_EQ(kOwnAccel[i], l.max_accel[i].value);
    EXPECT_EQ("own setting", l.max_speed[i].source);
    EXPECT_EQ("own setting", l.max_accel[i].source);
  }
}

TEST(CombineLimits, TighterSourceWinsPerChannelAndIsNamed) {
  DriverLimits d;
  d.accel[0] = {0.3, "/RosAria/parameter_descriptions dflt trans_accel"};
  d.accel[1] = {7.0, "/RosAria/parameter_descriptions dflt rot_accel"};  // looser
  const double urdf[2] = {0.6, 3.0};  // linear tighter, angular looser
  const LimitSet l = combine_limits(kOwnSpeed, kOwnAccel, urdf, "URDF /robot_description", d);
  EXPECT_EQ(0.6, l.max_speed[0].value);
  EXPECT_EQ("URDF /robot_description", l.max_speed[0].source);
  EXPECT_EQ(1.745, l.max_speed[1].value);
  EXPECT_EQ("own setting", l.max_speed[1].source);
  EXPECT_EQ(0.3, l.max_accel[0].value);
  EXPECT_EQ("/RosAria/parameter_descriptions dflt trans_accel", l.max_accel[0].source);
  EXPECT_EQ(5.0, l.max_accel[1].value);
  EXPECT_EQ("own setting", l.max_accel[1].source);
}

TEST(CombineLimits, DecelerationBoundsTheChannelLikeAcceleration) {
  DriverLimits d;
  d.accel[0] = {0.5, "accel"};
  d.decel[0] = {0.4, "decel"};  // tighter than accel: the core has one rate
  d.accel[1] = {1.745, "rot accel"};
  d.decel[1] = {3.0, "rot decel"};
  const LimitSet l = combine_limits(kOwnSpeed, kOwnAccel, kNoUrdf, "URDF", d);
  EXPECT_EQ(0.4, l.max_accel[0].value);
  EXPECT_EQ("decel", l.max_accel[0].source);
  EXPECT_EQ(1.745, l.max_accel[1].value);
  EXPECT_EQ("rot accel", l.max_accel[1].source);
}

TEST(CombineLimits, ZeroNegativeAndNonFiniteMeanNotKnown) {
  DriverLimits d;
  d.accel[0] = {0.0, "zero"};
  d.decel[0] = {-0.2, "negative"};
  d.accel[1] = {std::numeric_limits<double>::quiet_NaN(), "nan"};
  d.decel[1] = {-std::numeric_limits<double>::infinity(), "-inf"};
  d.max_speed[0] = {0.0, "zero speed"};
  const double urdf[2] = {0.0, std::numeric_limits<double>::quiet_NaN()};
  const LimitSet l = combine_limits(kOwnSpeed, kOwnAccel, urdf, "URDF", d);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(kOwnSpeed[i], l.max_speed[i].value);
    EXPECT_EQ(kOwnAccel[i], l.max_accel[i].value);
    EXPECT_EQ("own setting", l.max_accel[i].source);
  }
  EXPECT_FALSE(d.any_known());
}

TEST(CombineLimits, TieKeepsTheSourceNamedFirst) {
  DriverLimits d;
  d.accel[0] = {1.0, "driver"};
  d.max_speed[0] = {0.75, "driver"};
  const double urdf[2] = {0.75, 0};
  const LimitSet l = combine_limits(kOwnSpeed, kOwnAccel, urdf, "URDF", d);
  EXPECT_EQ("own setting", l.max_accel[0].source);
  EXPECT_EQ("own setting", l.max_speed[0].source);
}

TEST(CombineLimits, DescriptionNamesValuesUnitsAndSources) {
  DriverLimits d;
  d.accel[0] = {0.3, "/RosAria/parameter_descriptions dflt trans_accel"};
  const std::string text =
      nasmc_node::describe_limits(combine_limits(kOwnSpeed, kOwnAccel, kNoUrdf, "URDF", d));
  EXPECT_NE(std::string::npos,
            text.find("0.3 m/s^2 (/RosAria/parameter_descriptions dflt trans_accel)"))
      << text;
  EXPECT_NE(std::string::npos, text.find("1.745 rad/s (own setting)")) << text;
}

TEST(RosAriaLimits, FlashValuesComeFromTheDescriptionDefaults) {
  RosAriaLimitReader r(kDescriptions, kUpdates);
  EXPECT_FALSE(r.limits().any_known());
  // The .cfg's own description first (dflt 0: nothing known), then ARIA's.
  EXPECT_FALSE(r.on_description(description(0, 0, 0, 0)));
  EXPECT_FALSE(r.limits().any_known());
  EXPECT_TRUE(r.on_description(description(0.3, 0.3, 1.745, 1.745)));
  const DriverLimits l = r.limits();
  EXPECT_EQ(0.3, l.accel[0].value);
  EXPECT_EQ(0.3, l.decel[0].value);
  EXPECT_EQ(1.745, l.accel[1].value);
  EXPECT_EQ(1.745, l.decel[1].value);
  EXPECT_EQ(0, l.max_speed[0].value);
  EXPECT_EQ("/RosAria/parameter_descriptions dflt trans_accel", l.accel[0].source);
  EXPECT_EQ("/RosAria/parameter_descriptions dflt rot_decel", l.decel[1].source);
  EXPECT_FALSE(r.on_description(description(0.3, 0.3, 1.745, 1.745)));
}

TEST(RosAriaLimits, ZeroInUpdatesMeansTheRobotsOwn) {
  RosAriaLimitReader r(kDescriptions, kUpdates);
  r.on_description(description(0.3, 0.4, 1.745, 1.745));
  // RosAria's start-up config: every value 0 ("rosparam get" says 0.0).
  EXPECT_FALSE(r.on_update(update(0, 0, 0, 0)));
  EXPECT_EQ(0.3, r.limits().accel[0].value);
  EXPECT_EQ(0.4, r.limits().decel[0].value);
}

TEST(RosAriaLimits, RequestedValueOverridesTheFlashAndStaysUntilReplaced) {
  RosAriaLimitReader r(kDescriptions, kUpdates);
  r.on_description(description(0.3, 0.3, 1.745, 1.745));
  EXPECT_TRUE(r.on_update(update(0.5, 0, 0, 0)));
  DriverLimits l = r.limits();
  EXPECT_EQ(0.5, l.accel[0].value);
  EXPECT_EQ("/RosAria/parameter_updates trans_accel", l.accel[0].source);
  EXPECT_EQ(0.3, l.decel[0].value);  // still the flash value
  // Back to 0: RosAria sends nothing, the robot keeps 0.5.
  EXPECT_FALSE(r.on_update(update(0, 0, 0, 0)));
  EXPECT_EQ(0.5, r.limits().accel[0].value);
  EXPECT_TRUE(r.on_update(update(0.2, 0, 0, 0)));
  EXPECT_EQ(0.2, r.limits().accel[0].value);
  // Through the combination: decel 0.3 is now looser than accel 0.2.
  const LimitSet c = combine_limits(kOwnSpeed, kOwnAccel, kNoUrdf, "URDF", r.limits());
  EXPECT_EQ(0.2, c.max_accel[0].value);
}

TEST(RosAriaLimits, UpdateBeforeAnyDescriptionIsUsedAlone) {
  RosAriaLimitReader r(kDescriptions, kUpdates);
  EXPECT_TRUE(r.on_update(update(0, 0, 1.0, 0)));
  const DriverLimits l = r.limits();
  EXPECT_EQ(1.0, l.accel[1].value);
  EXPECT_EQ(0, l.accel[0].value);
  EXPECT_TRUE(l.any_known());
}

TEST(RosAriaLimits, OtherParametersAreIgnored) {
  RosAriaLimitReader r(kDescriptions, kUpdates);
  dynamic_reconfigure::Config c;
  c.doubles = {param("lat_accel", 0.1), param("TicksMM", 128)};
  EXPECT_FALSE(r.on_update(c));
  EXPECT_FALSE(r.limits().any_known());
}

TEST(P2osLimits, PositiveSpeedsAndAccelerationsNegativeDecelerations) {
  const DriverLimits l = p2os_limits({{"max_xspeed", 0.5},
                                      {"max_yawspeed", 1.745},
                                      {"max_xaccel", 0.3},
                                      {"max_yawaccel", 1.745},
                                      {"max_xdecel", -0.25},
                                      {"max_yawdecel", 2.0}},  // positive: not sent
                                     "/p2os");
  EXPECT_EQ(0.5, l.max_speed[0].value);
  EXPECT_EQ("/p2os/max_xspeed", l.max_speed[0].source);
  EXPECT_EQ(1.745, l.max_speed[1].value);
  EXPECT_EQ(0.3, l.accel[0].value);
  EXPECT_EQ(1.745, l.accel[1].value);
  EXPECT_EQ(0.25, l.decel[0].value);
  EXPECT_EQ("/p2os/max_xdecel", l.decel[0].source);
  EXPECT_EQ(0, l.decel[1].value);
  const LimitSet c = combine_limits(kOwnSpeed, kOwnAccel, kNoUrdf, "URDF", l);
  EXPECT_EQ(0.5, c.max_speed[0].value);
  EXPECT_EQ(0.25, c.max_accel[0].value);
  EXPECT_EQ(1.745, c.max_accel[1].value);
}

TEST(P2osLimits, ZeroAndAbsentMeanTheFirmwaresOwn) {
  const DriverLimits l = p2os_limits({{"max_xaccel", 0.0}, {"max_yawaccel", -1.0}}, "/p2os");
  EXPECT_FALSE(l.any_known());
  EXPECT_FALSE(p2os_limits({}, "/p2os").any_known());
  int count = 0;
  nasmc_node::p2os_limit_parameter_names(&count);
  EXPECT_EQ(6, count);
}
