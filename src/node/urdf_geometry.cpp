#include "urdf_geometry.hpp"

#include <cmath>
#include <sstream>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

namespace nasmc_node {
namespace {

struct Frame {
  urdf::Vector3 position;
  urdf::Rotation rotation;
};

// origin of `link_name` expressed in `base_frame`, walking up the tree.
Frame link_in_base(const urdf::ModelInterface& model, const std::string& link_name,
                   const std::string& base_frame) {
  Frame f;  // identity
  f.rotation.setFromRPY(0, 0, 0);
  std::string current = link_name;
  for (int depth = 0; current != base_frame; ++depth) {
    urdf::LinkConstSharedPtr link = model.getLink(current);
    if (!link || !link->parent_joint || depth > 64)
      throw GeometryError("URDF: link '" + link_name + "' is not below the base frame '" +
                          base_frame + "'");
    const urdf::Pose& o = link->parent_joint->parent_to_joint_origin_transform;
    // f is in the child's frame; bring it into the parent's frame.
    urdf::Vector3 rotated = o.rotation * f.position;
    f.position =
        urdf::Vector3(rotated.x + o.position.x, rotated.y + o.position.y, rotated.z + o.position.z);
    f.rotation = o.rotation * f.rotation;
    current = link->parent_joint->parent_link_name;
  }
  return f;
}

double cylinder_radius(const urdf::Link& link) {
  auto from = [](const urdf::GeometrySharedPtr& g) -> double {
    if (g && g->type == urdf::Geometry::CYLINDER)
      return static_cast<const urdf::Cylinder&>(*g).radius;
    return 0;
  };
  // Collision geometry is what touches the floor; visual as a second choice.
  for (const auto& c : link.collision_array)
    if (c && from(c->geometry) > 0) return from(c->geometry);
  if (link.collision && from(link.collision->geometry) > 0) return from(link.collision->geometry);
  for (const auto& v : link.visual_array)
    if (v && from(v->geometry) > 0) return from(v->geometry);
  if (link.visual && from(link.visual->geometry) > 0) return from(link.visual->geometry);
  return 0;
}

struct Wheel {
  double radius;
  urdf::Vector3 centre;  // in the base frame
  double max_speed;      // [rad/s], 0 = none given
};

Wheel measure_wheel(const urdf::ModelInterface& model, const std::string& joint_name,
                    const std::string& base_frame, std::vector<std::string>* warnings) {
  urdf::JointConstSharedPtr joint = model.getJoint(joint_name);
  if (!joint)
    throw GeometryError("URDF: no joint named '" + joint_name +
                        "' (set ~left_wheel_joint / ~right_wheel_joint)");
  if (joint->type != urdf::Joint::CONTINUOUS && joint->type != urdf::Joint::REVOLUTE)
    throw GeometryError("URDF: wheel joint '" + joint_name +
                        "' is neither continuous nor revolute");
  urdf::LinkConstSharedPtr link = model.getLink(joint->child_link_name);
  if (!link) throw GeometryError("URDF: wheel joint '" + joint_name + "' has no child link");
  Wheel w;
  w.radius = cylinder_radius(*link);
  if (!(w.radius > 0) || !std::isfinite(w.radius))
    throw GeometryError("URDF: wheel link '" + link->name +
                        "' has no cylinder collision or visual geometry "
                        "with a positive radius");
  w.centre = link_in_base(model, link->name, base_frame).position;
  w.max_speed = 0;
  if (joint->limits && joint->limits->velocity > 0 && std::isfinite(joint->limits->velocity))
    w.max_speed = joint->limits->velocity;
  else
    warnings->push_back("URDF: wheel joint '" + joint_name +
                        "' has no velocity limit; the configured speed "
                        "limits are used as they are");
  return w;
}

void derive_limits(DriveGeometry* g) {
  if (g->wheel_max_speed > 0) {
    g->max_linear_speed = g->wheel_radius * g->wheel_max_speed;
    g->max_angular_speed = 2.0 * g->wheel_radius * g->wheel_max_speed / g->track_width;
  } else {
    g->max_linear_speed = 0;
    g->max_angular_speed = 0;
  }
}

}  // namespace

DriveGeometry drive_geometry_from_urdf(const std::string& urdf_xml,
                                       const std::string& left_wheel_joint,
                                       const std::string& right_wheel_joint,
                                       const std::string& base_frame) {
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    throw GeometryError(std::string("URDF: cannot parse robot_description: ") + e.what());
  }
  if (!model)
    throw GeometryError(
        "URDF: cannot parse robot_description (malformed XML or an "
        "inconsistent link/joint tree; check it with check_urdf)");
  if (!model->getLink(base_frame))
    throw GeometryError("URDF: no link named '" + base_frame + "' (set ~base_frame)");

  DriveGeometry g;
  const Wheel left = measure_wheel(*model, left_wheel_joint, base_frame, &g.warnings);
  const Wheel right = measure_wheel(*model, right_wheel_joint, base_frame, &g.warnings);
  if (std::fabs(left.radius - right.radius) > 0.02 * std::max(left.radius, right.radius)) {
    std::ostringstream m;
    m << "URDF: wheel radii differ by more than 2%: " << left.radius << " m and " << right.radius
      << " m";
    throw GeometryError(m.str());
  }
  g.wheel_radius = 0.5 * (left.radius + right.radius);
  const double dx = left.centre.x - right.centre.x;
  const double dy = left.centre.y - right.centre.y;
  g.track_width = std::sqrt(dx * dx + dy * dy);
  if (!(g.track_width > 1e-3))
    throw GeometryError("URDF: the wheel joints '" + left_wheel_joint + "' and '" +
                        right_wheel_joint + "' are at the same place: no track width");
  if (std::fabs(dx) > 0.05 * g.track_width)
    g.warnings.push_back(
        "URDF: the wheels are not side by side in the base frame; the axle "
        "is taken as their midpoint");
  g.axle_offset[0] = 0.5 * (left.centre.x + right.centre.x);
  g.axle_offset[1] = 0.5 * (left.centre.y + right.centre.y);
  // The slower wheel bounds the robot.
  if (left.max_speed > 0 && right.max_speed > 0)
    g.wheel_max_speed = std::min(left.max_speed, right.max_speed);
  else g.wheel_max_speed = std::max(left.max_speed, right.max_speed);
  derive_limits(&g);
  return g;
}

DriveGeometry drive_geometry_from_values(double wheel_radius, double track_width,
                                         double wheel_max_speed) {
  if (!(wheel_radius > 0) || !std::isfinite(wheel_radius))
    throw GeometryError("~wheel_radius must be a positive number of metres");
  if (!(track_width > 0) || !std::isfinite(track_width))
    throw GeometryError("~track_width must be a positive number of metres");
  if (!(wheel_max_speed >= 0) || !std::isfinite(wheel_max_speed))
    throw GeometryError("~wheel_max_speed must be >= 0 rad/s (0: no limit)");
  DriveGeometry g;
  g.wheel_radius = wheel_radius;
  g.track_width = track_width;
  g.wheel_max_speed = wheel_max_speed;
  derive_limits(&g);
  return g;
}

}  // namespace nasmc_node
