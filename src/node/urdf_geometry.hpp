// Drive geometry of a differential-drive robot from its URDF (urdfdom):
// wheel radius, track width, axle position and the speed limits that the
// wheel joints' velocity limits allow. Pure: takes the XML text.
#ifndef NASMC_NODE_URDF_GEOMETRY_HPP
#define NASMC_NODE_URDF_GEOMETRY_HPP

#include <stdexcept>
#include <string>
#include <vector>

namespace nasmc_node {

struct GeometryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DriveGeometry {
  double wheel_radius = 0;         // [m]
  double track_width = 0;          // distance between the wheel centres [m]
  double axle_offset[2] = {0, 0};  // axle midpoint in the base frame [m]
  double wheel_max_speed = 0;      // [rad/s]; 0 = the joints give no limit
  // Derived: v_max = r w_max, w_max = 2 r w_max / track. 0 = no limit.
  double max_linear_speed = 0;        // [m/s]
  double max_angular_speed = 0;       // [rad/s]
  std::vector<std::string> warnings;  // things worth a ROS_WARN
};

// Parses the URDF and measures the drive. Throws GeometryError naming the
// problem: malformed XML, a missing joint or base frame, a wheel link with
// no cylinder, a wheel joint that is not revolute/continuous, a zero track.
DriveGeometry drive_geometry_from_urdf(const std::string& urdf_xml,
                                       const std::string& left_wheel_joint,
                                       const std::string& right_wheel_joint,
                                       const std::string& base_frame);

// The same numbers from plain values (the fallback without a URDF).
// Throws GeometryError for a non-positive radius or track.
DriveGeometry drive_geometry_from_values(double wheel_radius, double track_width,
                                         double wheel_max_speed);

}  // namespace nasmc_node

#endif
