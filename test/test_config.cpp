// Settings and scenario files: defaults agree with the core, errors name
// the key.
#include <gtest/gtest.h>

#include <glob.h>
#include <unistd.h>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include "nasmc/config.hpp"

namespace {

std::string config_file(const std::string& rel) { return nasmc::default_config_dir() + "/" + rel; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const nasmc::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string write_temp(const std::string& text) {
  char name[] = "/tmp/nasmc_test_XXXXXX.yaml";
  const int fd = mkstemps(name, 5);
  EXPECT_GE(fd, 0);
  ::close(fd);
  std::ofstream(name) << text;
  return name;
}

TEST(Config, ShippedYamlEqualsTheCoreDefaults) {
  const nasmc_settings from_file = nasmc::load_controller_settings(config_file("nasmc.yaml"));
  nasmc_settings defaults;
  nasmc_settings_default(&defaults);
  for (const auto& key : nasmc::controller_setting_keys()) {
    const auto a = nasmc::get_controller_setting(from_file, key.key);
    const auto b = nasmc::get_controller_setting(defaults, key.key);
    ASSERT_EQ(a.size(), b.size()) << key.key;
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(a[i], b[i], 1e-6 * (1 + std::fabs(b[i]))) << key.key << "[" << i << "]";
  }
  EXPECT_EQ(from_file.type, defaults.type);
  EXPECT_EQ(from_file.f_structure, defaults.f_structure);
  EXPECT_EQ(from_file.adaptation_law, defaults.adaptation_law);
  EXPECT_EQ(from_file.adaptation_signal, defaults.adaptation_signal);
}

TEST(Config, EveryShippedScenarioLoads) {
  glob_t g;
  ASSERT_EQ(glob(config_file("scenarios/*.yaml").c_str(), 0, nullptr, &g), 0);
  EXPECT_GE(g.gl_pathc, 3u);
  for (std::size_t i = 0; i < g.gl_pathc; ++i)
    EXPECT_EQ(error_of([&] { nasmc::load_scenario(g.gl_pathv[i]); }), "") << g.gl_pathv[i];
  globfree(&g);
}

// The firmware-like scenarios (limits, delay) live apart from the matrix
// that test_closed_loop holds to its ratios.
TEST(Config, EveryFirmwareScenarioLoads) {
  glob_t g;
  ASSERT_EQ(glob(config_file("scenarios/firmware/*.yaml").c_str(), 0, nullptr, &g), 0);
  EXPECT_GE(g.gl_pathc, 6u);
  for (std::size_t i = 0; i < g.gl_pathc; ++i)
    EXPECT_EQ(error_of([&] { nasmc::load_scenario(g.gl_pathv[i]); }), "") << g.gl_pathv[i];
  globfree(&g);
}

TEST(Config, UnknownControllerKeyIsNamed) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  const std::string err = error_of(
      [&] { nasmc::apply_controller_yaml(YAML::Load("sliding: {lamda: 2}"), &s, "file.yaml"); });
  EXPECT_NE(err.find("sliding.lamda"), std::string::npos) << err;
  EXPECT_NE(err.find("file.yaml"), std::string::npos) << err;
}

TEST(Config, WrongCountAndNonNumbersAreNamed) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  EXPECT_NE(error_of([&] {
              nasmc::set_controller_setting(&s, "oracle.theta", {1, 2});
            }).find("oracle.theta"),
            std::string::npos);
  const std::string err = error_of(
      [&] { nasmc::apply_controller_yaml(YAML::Load("sliding: {alpha: fast}"), &s, "f"); });
  EXPECT_NE(err.find("sliding.alpha"), std::string::npos) << err;
  const std::string nan = error_of(
      [&] { nasmc::apply_controller_yaml(YAML::Load("adaptation: {gamma_f: .nan}"), &s, "f"); });
  EXPECT_NE(nan.find("adaptation.gamma_f"), std::string::npos) << nan;
}

TEST(Config, AdaptationLawWordIsReadAndCheckedByName) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  EXPECT_EQ(s.adaptation_law, NASMC_LAW_RLS);
  nasmc::apply_controller_yaml(YAML::Load("adaptation: {law: gradient}"), &s, "f");
  EXPECT_EQ(s.adaptation_law, NASMC_LAW_GRADIENT);
  nasmc::apply_controller_yaml(YAML::Load("adaptation: {law: rls}"), &s, "f");
  EXPECT_EQ(s.adaptation_law, NASMC_LAW_RLS);
  const std::string err = error_of(
      [&] { nasmc::apply_controller_yaml(YAML::Load("adaptation: {law: kalman}"), &s, "f"); });
  EXPECT_NE(err.find("adaptation.law"), std::string::npos) << err;
  EXPECT_NE(err.find("kalman"), std::string::npos) << err;
}

TEST(Config, OutOfRangeValueFailsValidationByName) {
  const std::string path = write_temp("sample_time: 0\n");
  const std::string err = error_of([&] { nasmc::load_controller_settings(path); });
  EXPECT_NE(err.find("sample_time"), std::string::npos) << err;
  const std::string path2 =
      write_temp("projection: {g_min: 0.5, g_max: 0.2}\nadaptation: {g_init: 0.3}\n");
  const std::string err2 = error_of([&] { nasmc::load_controller_settings(path2); });
  EXPECT_NE(err2.find("g_max"), std::string::npos) << err2;
}

TEST(Config, ScalarAppliesToBothChannels) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  nasmc::apply_controller_yaml(YAML::Load("sliding: {eta: 0.5}"), &s, "f");
  EXPECT_EQ(s.eta[0], 0.5);
  EXPECT_EQ(s.eta[1], 0.5);
}

TEST(Scenario, UnknownKeysAndBadValuesAreNamed) {
  const auto err_of_text = [](const std::string& text) {
    return error_of([&] { nasmc::parse_scenario(YAML::Load(text), "sc.yaml"); });
  };
  EXPECT_NE(err_of_text("durations: 3").find("durations"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {slip: 0.1}").find("plant.slip"), std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: hexagon}").find("trajectory.type"), std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: circle, radius: -1}").find("radius"),
            std::string::npos);
  EXPECT_NE(err_of_text("plant: {theta: [1, 2, 3]}").find("plant.theta"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {delay_steps: 2.5}").find("plant.delay_steps"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {pose_update: sideways}").find("plant.pose_update"),
            std::string::npos);
  EXPECT_NE(err_of_text("duration: .nan").find("duration"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {load_changes: [{time: 5}]}").find("load_changes"),
            std::string::npos);
  EXPECT_NE(err_of_text("controller: {sliding: {alpha: -1}}").find("sliding.alpha"),
            std::string::npos);
  EXPECT_NE(err_of_text("controller: {slidng: {}}").find("slidng"), std::string::npos);
  EXPECT_NE(err_of_text("metrics: {settle_time: 500}").find("metrics.settle_time"),
            std::string::npos);
}

TEST(Scenario, ParsesEveryDocumentedKey) {
  const nasmc::Scenario sc = nasmc::parse_scenario(YAML::Load(R"(
duration: 20
sample_time: 0.05
seed: 9
initial_pose: [1, 2, 0.5]
trajectory: {type: waypoints, points: [[0, 0, 0], [10, 1, 1]]}
plant:
  theta: [0.3, 0.3, 0, 1, 0, 1]
  a: 0.15
  max_speed: [0.5, 1.0]
  max_accel: [0.5, 2.0]
  delay_steps: 2
  pose_update: new_speed
  slip_std: 0.001
  speed_noise_std: 0.002
  speed_bias: [0.01, -0.01]
  odometry_noise_std: 0.003
  load_changes: [{time: 5, theta_scale: [2, 2, 1, 1, 1, 1]}]
metrics: {settle_time: 5}
)"),
                                                   "sc.yaml");
  EXPECT_EQ(sc.duration, 20);
  EXPECT_EQ(sc.plant.t0, 0.05);
  EXPECT_EQ(sc.plant.seed, 9u);
  EXPECT_EQ(sc.plant.initial_pose[2], 0.5);
  EXPECT_EQ(sc.trajectory.type, NASMC_TRAJ_WAYPOINTS);
  EXPECT_EQ(sc.trajectory.waypoint_count, 2);
  EXPECT_EQ(sc.plant.a, 0.15);
  EXPECT_EQ(sc.plant.max_accel[1], 2.0);
  EXPECT_EQ(sc.plant.delay_steps, 2);
  EXPECT_EQ(sc.plant.pose_from_new_speed, 1);
  EXPECT_EQ(sc.plant.speed_noise_std[1], 0.002);
  EXPECT_EQ(sc.plant.speed_bias[1], -0.01);
  EXPECT_EQ(sc.plant.odometry_noise_std[0], 0.003);
  EXPECT_EQ(sc.plant.load_change_count, 1);
  EXPECT_EQ(sc.plant.load_changes[0].theta_scale[0], 2);
  EXPECT_EQ(sc.settle_time, 5);
}

TEST(Scenario, TrajectoryKeyOfAnotherTypeIsRefusedByName) {
  const auto err_of_text = [](const std::string& text) {
    return error_of([&] { nasmc::parse_scenario(YAML::Load(text), "sc.yaml"); });
  };
  const std::string center = err_of_text("trajectory: {type: square, center: [1, 1]}");
  EXPECT_NE(center.find("trajectory.center"), std::string::npos) << center;
  EXPECT_NE(center.find("square"), std::string::npos) << center;
  EXPECT_NE(center.find("sc.yaml"), std::string::npos) << center;
  // the default type is the pentagon
  EXPECT_NE(err_of_text("trajectory: {radius: 2}").find("trajectory.radius"), std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: circle, size: 2}").find("trajectory.size"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: waypoints, speed: 0.2, points: [[0, 0, 0]]}")
                .find("trajectory.speed"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: lemniscate, heading: 1}").find("trajectory.heading"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: lemniscate, speed: 0.2, period: 60}").find("period"),
            std::string::npos);
  // a misspelt key is still named as unknown
  EXPECT_NE(err_of_text("trajectory: {type: circle, radus: 2}").find("trajectory.radus"),
            std::string::npos);
  // every key a type uses is accepted
  EXPECT_EQ(err_of_text("trajectory: {type: square, size: 1, speed: 0.2, start: [0, 0], "
                        "heading: 0}"),
            "");
  EXPECT_EQ(err_of_text("trajectory: {type: circle, radius: 1, speed: 0.2, center: [0, 1]}"), "");
  EXPECT_EQ(err_of_text("trajectory: {type: lemniscate, size: 1, period: 60, center: [0, 0]}"), "");
}

// The identification path's keys: read, refused on other types, the
// others refused on it, checked against the robot's limits, written back.
TEST(Scenario, IdentificationTrajectoryKeys) {
  const auto err_of_text = [](const std::string& text) {
    return error_of([&] { nasmc::parse_scenario(YAML::Load(text), "sc.yaml"); });
  };
  const nasmc::Scenario sc = nasmc::parse_scenario(
      YAML::Load("trajectory: {type: identification, size: 3, center: [1, 2], speed: 0.4, "
                 "accel: 0.25, turn_rate: 1.2, turn_accel: 1.5}"),
      "sc.yaml");
  EXPECT_EQ(sc.trajectory.type, NASMC_TRAJ_IDENTIFICATION);
  EXPECT_EQ(sc.trajectory.size, 3.0);
  EXPECT_EQ(sc.trajectory.center[1], 2.0);
  EXPECT_EQ(sc.trajectory.speed, 0.4);
  EXPECT_EQ(sc.trajectory.accel, 0.25);
  EXPECT_EQ(sc.trajectory.turn_rate, 1.2);
  EXPECT_EQ(sc.trajectory.turn_accel, 1.5);
  const nasmc::Scenario back =
      nasmc::parse_scenario(YAML::Load(nasmc::scenario_to_yaml(sc, "")), "written");
  EXPECT_EQ(std::memcmp(&back.trajectory, &sc.trajectory, sizeof(sc.trajectory)), 0);
  EXPECT_NE(err_of_text("trajectory: {type: identification, radius: 1}").find("trajectory.radius"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: pentagon, accel: 1}").find("trajectory.accel"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: identification, turn_accel: -1}")
                .find("trajectory.turn_accel"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: identification, turn_rate: 3}").find("3 rad/s"),
            std::string::npos);
  EXPECT_NE(err_of_text("trajectory: {type: identification, speed: 2}").find("2 m/s"),
            std::string::npos);
  EXPECT_EQ(error_of([] {
              nasmc::load_scenario(config_file("scenarios/identification/identification.yaml"));
            }),
            "");
}

TEST(Scenario, PathFasterThanTheLimitsIsRefusedWithValueAndLimit) {
  const auto err_of_text = [](const std::string& text) {
    return error_of([&] { nasmc::parse_scenario(YAML::Load(text), "sc.yaml"); });
  };
  const std::string fast = err_of_text("trajectory: {type: pentagon, speed: 5}");
  EXPECT_NE(fast.find("trajectory.speed 5 m/s"), std::string::npos) << fast;
  EXPECT_NE(fast.find("0.75 m/s"), std::string::npos) << fast;
  EXPECT_NE(fast.find("plant.max_speed"), std::string::npos) << fast;
  // the plant's own limit
  const std::string plant =
      err_of_text("trajectory: {type: square, speed: 0.4}\nplant: {max_speed: [0.3, 1.745]}");
  EXPECT_NE(plant.find("0.3 m/s"), std::string::npos) << plant;
  // the controller's limit
  const std::string controller = err_of_text(
      "trajectory: {type: square, speed: 0.4}\ncontroller: {limits: {max_speed: [0.35, 1.745]}}");
  EXPECT_NE(controller.find("limits.max_speed"), std::string::npos) << controller;
  EXPECT_NE(controller.find("0.35 m/s"), std::string::npos) << controller;
  // a tight circle turns too fast: 0.5 m/s on 0.25 m is 2 rad/s
  const std::string circle = err_of_text("trajectory: {type: circle, radius: 0.25, speed: 0.5}");
  EXPECT_NE(circle.find("2 rad/s"), std::string::npos) << circle;
  EXPECT_NE(circle.find("1.745 rad/s"), std::string::npos) << circle;
  // a quick figure eight: peak sqrt(2) size w = 1.41 * 2 * 2 pi / 10 = 1.78 m/s
  const std::string eight = err_of_text("trajectory: {type: lemniscate, size: 2, period: 10}");
  EXPECT_NE(eight.find("peak path speed 1.777 m/s"), std::string::npos) << eight;
  // a waypoint leg of 1 m in 1 s
  const std::string leg =
      err_of_text("trajectory: {type: waypoints, points: [[0, 0, 0], [10, 1, 0], [11, 2, 0]]}");
  EXPECT_NE(leg.find("trajectory.points[2]"), std::string::npos) << leg;
  EXPECT_NE(leg.find("1 m/s"), std::string::npos) << leg;
}

TEST(Scenario, TrajectorySpeedProblemIsEmptyWithinTheLimits) {
  const double limits[2] = {0.75, 1.745};
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  EXPECT_EQ(nasmc::trajectory_speed_problem(t, limits), "");
  t.speed = 0.75;  // exactly at the limit
  EXPECT_EQ(nasmc::trajectory_speed_problem(t, limits), "");
  t.speed = 0.76;
  EXPECT_NE(nasmc::trajectory_speed_problem(t, limits), "");
  t.type = NASMC_TRAJ_LEMNISCATE;
  t.size = 1.5;
  t.period = 60;
  EXPECT_EQ(nasmc::trajectory_speed_problem(t, limits), "");
  // the heading rate of the lemniscate peaks at about 3 w at the lobes'
  // sides: w = 0.6 rad/s passes the speed test (size 0.1 m) but not this one
  t.size = 0.1;
  t.period = 2 * M_PI / 0.6;
  EXPECT_NE(nasmc::trajectory_speed_problem(t, limits).find("heading rate"), std::string::npos)
      << nasmc::trajectory_speed_problem(t, limits);
}

TEST(Scenario, WrittenScenarioReadsBackTheSameNumbers) {
  const nasmc::Scenario sc = nasmc::load_scenario(config_file("scenarios/pentagon_disturbed.yaml"));
  const std::string text = nasmc::scenario_to_yaml(sc, "a \"quoted\" description");
  const nasmc::Scenario back = nasmc::parse_scenario(YAML::Load(text), "written");
  EXPECT_EQ(nasmc::scenario_to_yaml(back, "a \"quoted\" description"), text);
  EXPECT_EQ(back.plant.load_changes[0].theta_scale[0], 1.5);
  EXPECT_EQ(back.plant.slip_std, sc.plant.slip_std);
  EXPECT_EQ(back.seed, sc.seed);
  EXPECT_EQ(std::memcmp(&back.trajectory, &sc.trajectory, sizeof(sc.trajectory)), 0);
  // a lemniscate given by its speed is written by its period
  const nasmc::Scenario eight = nasmc::load_scenario(config_file("scenarios/lemniscate.yaml"));
  const nasmc::Scenario eight_back =
      nasmc::parse_scenario(YAML::Load(nasmc::scenario_to_yaml(eight, "")), "written");
  EXPECT_EQ(eight_back.trajectory.period, eight.trajectory.period);
}

TEST(Scenario, CornerBlendIsReadForPolygonsAndWaypointsOnly) {
  const auto err_of_text = [](const std::string& text) {
    return error_of([&] { nasmc::parse_scenario(YAML::Load(text), "sc.yaml"); });
  };
  for (const char* text :
       {"trajectory: {type: square, size: 1.5, speed: 0.3, corner_accel: 0.15}",
        "trajectory: {type: waypoints, points: [[0, 0, 0], [5, 1, 0], [9, 1, 1]], "
        "corner_accel: 0.15}"}) {
    const nasmc::Scenario sc = nasmc::parse_scenario(YAML::Load(text), "sc.yaml");
    EXPECT_EQ(sc.trajectory.corner_accel, 0.15) << text;
    const nasmc::Scenario back =
        nasmc::parse_scenario(YAML::Load(nasmc::scenario_to_yaml(sc, "")), "written");
    EXPECT_EQ(std::memcmp(&back.trajectory, &sc.trajectory, sizeof(sc.trajectory)), 0) << text;
  }
  // sharp corners by default, and not written then
  const nasmc::Scenario sharp =
      nasmc::load_scenario(config_file("scenarios/pentagon_nominal.yaml"));
  EXPECT_EQ(sharp.trajectory.corner_accel, 0.0);
  EXPECT_EQ(nasmc::scenario_to_yaml(sharp, "").find("corner_accel"), std::string::npos);
  // a circle has no corners: refused like a misspelt key
  const std::string circle = err_of_text("trajectory: {type: circle, corner_accel: 0.2}");
  EXPECT_NE(circle.find("trajectory.corner_accel"), std::string::npos) << circle;
  EXPECT_NE(circle.find("circle"), std::string::npos) << circle;
  const std::string negative = err_of_text("trajectory: {type: pentagon, corner_accel: -0.2}");
  EXPECT_NE(negative.find("trajectory.corner_accel must be >= 0"), std::string::npos) << negative;
}

}  // namespace
