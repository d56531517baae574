// The robot's speed and acceleration limits as each source states them
// (the node's own settings, the URDF, the driver), and the tighter of them.
// Pure: no ROS runtime; the driver's messages are plain structs here.
//
// The core has one acceleration limit per channel, applied to speeding up
// and slowing down alike, so a channel's limit is the smallest of the own
// setting, the driver's acceleration and the driver's deceleration.
// A value of 0 anywhere means "not known" and takes no part.
#ifndef NASMC_NODE_DRIVE_LIMITS_HPP
#define NASMC_NODE_DRIVE_LIMITS_HPP

#include <map>
#include <string>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>

namespace nasmc_node {

// One number and where it came from; value 0 = not known.
struct SourcedLimit {
  double value = 0;
  std::string source;
};

// What the driver says, per channel [linear, angular].
struct DriverLimits {
  SourcedLimit max_speed[2];  // [m/s, rad/s]
  SourcedLimit accel[2];      // speeding up [m/s^2, rad/s^2]
  SourcedLimit decel[2];      // slowing down
  bool any_known() const;
  bool same_values(const DriverLimits& other) const;
};

// The limits to apply, each with its origin.
struct LimitSet {
  SourcedLimit max_speed[2];
  SourcedLimit max_accel[2];
  bool same_values(const LimitSet& other) const;
};

extern const char* const kOwnSettingSource;  // "own setting"

// Per channel: the smallest known of own, urdf (speed only) and the
// driver's values. own_* must be > 0 (validated settings); urdf_speed and
// the driver's values count only when finite and > 0. On a tie the source
// named first keeps it: own setting, then URDF, then driver.
LimitSet combine_limits(const double own_speed[2], const double own_accel[2],
                        const double urdf_speed[2], const std::string& urdf_source,
                        const DriverLimits& driver);

// "max_speed [0.75 m/s (own setting), 1.745 rad/s (own setting)],
// max_accel [0.3 m/s^2 (/RosAria/parameter_descriptions dflt trans_accel), ...]"
std::string describe_limits(const LimitSet& limits);

// RosAria's acceleration limits from its dynamic_reconfigure server.
// parameter_descriptions carries, as dflt, what ARIA read from the robot's
// flash; parameter_updates carries what was requested since. RosAria sends
// a requested value only when it is > 0 and otherwise leaves the robot
// alone, so the robot runs at the last positive request, or at the dflt
// when there has been none.
class RosAriaLimitReader {
 public:
  // Topic names as resolved, for naming the source.
  RosAriaLimitReader(std::string descriptions_topic, std::string updates_topic);

  // Each returns true when the limits it implies changed.
  bool on_description(const dynamic_reconfigure::ConfigDescription& message);
  bool on_update(const dynamic_reconfigure::Config& message);

  DriverLimits limits() const;
  bool heard_description() const { return heard_description_; }
  bool heard_update() const { return heard_update_; }

 private:
  struct Field {
    const char* name;      // RosAria.cfg parameter
    bool decel;            // deceleration rather than acceleration
    int channel;           // 0 linear, 1 angular
    double flash = 0;      // dflt of the description
    double requested = 0;  // last positive value of parameter_updates
  };
  Field fields_[4];
  std::string descriptions_topic_, updates_topic_;
  bool heard_description_ = false, heard_update_ = false;
};

// p2os_driver's private parameters, by name as on the parameter server
// (absent ones missing from the map). p2os sends max_xaccel / max_yawaccel
// only when > 0 and max_xdecel / max_yawdecel only when < 0 (their
// magnitude); anything else leaves the firmware's own, which is not known
// here. max_xspeed / max_yawspeed count when > 0. namespace_prefix names
// the source ("/p2os" -> "/p2os/max_xaccel").
DriverLimits p2os_limits(const std::map<std::string, double>& parameters,
                         const std::string& namespace_prefix);

// The p2os parameter names p2os_limits reads.
const char* const* p2os_limit_parameter_names(int* count);

}  // namespace nasmc_node

#endif
