// Drive geometry from URDF: the shipped Pioneer 2DX and broken variants.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "urdf_geometry.hpp"

using nasmc_node::drive_geometry_from_urdf;
using nasmc_node::DriveGeometry;
using nasmc_node::GeometryError;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A minimal robot: base_link -> (body) -> wheels, so that the joint chain
// has to be composed. The wheels are offset by `axle_x` in the body.
std::string robot(double radius_left, double radius_right, double axle_x,
                  const std::string& limit = "<limit effort=\"1\" velocity=\"10\"/>",
                  const std::string& geometry = "cylinder") {
  auto wheel = [&](const char* side, double y, double r) {
    std::ostringstream s;
    s << "<joint name=\"" << side << "_joint\" type=\"continuous\">"
      << "<parent link=\"body\"/><child link=\"" << side << "\"/>"
      << "<origin xyz=\"" << axle_x << " " << y << " 0.05\"/>"
      << "<axis xyz=\"0 1 0\"/>" << limit << "</joint>"
      << "<link name=\"" << side << "\"><collision><geometry>";
    if (geometry == "cylinder") s << "<cylinder radius=\"" << r << "\" length=\"0.03\"/>";
    else s << "<box size=\"0.1 0.1 0.1\"/>";
    s << "</geometry></collision></link>";
    return s.str();
  };
  std::ostringstream s;
  s << "<robot name=\"test\"><link name=\"base_link\"/>"
    << "<joint name=\"body_joint\" type=\"fixed\"><parent link=\"base_link\"/>"
    << "<child link=\"body\"/><origin xyz=\"0.1 0 0.02\" rpy=\"0 0 0\"/></joint>"
    << "<link name=\"body\"/>" << wheel("left", 0.2, radius_left)
    << wheel("right", -0.2, radius_right) << "</robot>";
  return s.str();
}

void expect_geometry_error(const std::string& xml, const std::string& word) {
  try {
    drive_geometry_from_urdf(xml, "left_joint", "right_joint", "base_link");
    FAIL() << "accepted a URDF that should fail with: " << word;
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find(word)) << e.what();
  }
}

}  // namespace

TEST(UrdfGeometry, ShippedPioneer2dx) {
  const std::string xml = read_file(NASMC_URDF_DIR "/pioneer2dx.urdf");
  ASSERT_FALSE(xml.empty());
  const DriveGeometry g =
      drive_geometry_from_urdf(xml, "left_wheel_joint", "right_wheel_joint", "base_link");
  EXPECT_DOUBLE_EQ(0.0825, g.wheel_radius);
  EXPECT_NEAR(0.33, g.track_width, 1e-12);
  EXPECT_NEAR(0.0, g.axle_offset[0], 1e-12);
  EXPECT_NEAR(0.0, g.axle_offset[1], 1e-12);
  EXPECT_DOUBLE_EQ(19.39, g.wheel_max_speed);
  EXPECT_NEAR(0.0825 * 19.39, g.max_linear_speed, 1e-12);
  EXPECT_NEAR(2 * 0.0825 * 19.39 / 0.33, g.max_angular_speed, 1e-12);
  EXPECT_TRUE(g.warnings.empty());
}

TEST(UrdfGeometry, ComposesTheJointChainToTheBaseFrame) {
  const DriveGeometry g =
      drive_geometry_from_urdf(robot(0.1, 0.1, -0.05), "left_joint", "right_joint", "base_link");
  EXPECT_NEAR(0.4, g.track_width, 1e-12);
  EXPECT_NEAR(0.05, g.axle_offset[0], 1e-12);  // 0.1 body - 0.05 wheel
  EXPECT_NEAR(0.0, g.axle_offset[1], 1e-12);
  EXPECT_NEAR(1.0, g.max_linear_speed, 1e-12);  // 0.1 m * 10 rad/s
  EXPECT_NEAR(5.0, g.max_angular_speed, 1e-12);
}

TEST(UrdfGeometry, MissingVelocityLimitIsAWarningNotALimit) {
  const DriveGeometry g =
      drive_geometry_from_urdf(robot(0.1, 0.1, 0, ""), "left_joint", "right_joint", "base_link");
  EXPECT_EQ(0.0, g.max_linear_speed);
  EXPECT_EQ(0.0, g.max_angular_speed);
  EXPECT_FALSE(g.warnings.empty());
}

TEST(UrdfGeometry, ClearErrors) {
  expect_geometry_error("<robot name=\"x\"><link name=", "cannot parse");
  expect_geometry_error("not xml at all", "cannot parse");
  expect_geometry_error(robot(0.1, 0.1, 0, "<limit effort=\"1\" velocity=\"10\"/>", "box"),
                        "no cylinder");
  expect_geometry_error(robot(0.1, 0.2, 0), "radii differ");
  try {
    drive_geometry_from_urdf(robot(0.1, 0.1, 0), "left_joint", "nope", "base_link");
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("'nope'"));
  }
  try {
    drive_geometry_from_urdf(robot(0.1, 0.1, 0), "left_joint", "right_joint", "chassis");
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("'chassis'"));
  }
  try {
    drive_geometry_from_urdf(robot(0.1, 0.1, 0), "left_joint", "left_joint", "base_link");
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("same place"));
  }
}

TEST(UrdfGeometry, FallbackValues) {
  const DriveGeometry g = nasmc_node::drive_geometry_from_values(0.0825, 0.33, 0);
  EXPECT_EQ(0.0, g.max_linear_speed);
  EXPECT_THROW(nasmc_node::drive_geometry_from_values(0, 0.33, 0), GeometryError);
  EXPECT_THROW(nasmc_node::drive_geometry_from_values(0.08, -1, 0), GeometryError);
}
