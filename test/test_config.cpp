// Settings and scenario files: defaults agree with the core, errors name
// the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <glob.h>
#include <unistd.h>

#include "nasmc/config.hpp"

namespace {

std::string config_file(const std::string& rel) {
  return nasmc::default_config_dir() + "/" + rel;
}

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

TEST(Config, UnknownControllerKeyIsNamed) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  const std::string err = error_of([&] {
    nasmc::apply_controller_yaml(YAML::Load("sliding: {lamda: 2}"), &s, "file.yaml");
  });
  EXPECT_NE(err.find("sliding.lamda"), std::string::npos) << err;
  EXPECT_NE(err.find("file.yaml"), std::string::npos) << err;
}

TEST(Config, WrongCountAndNonNumbersAreNamed) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  EXPECT_NE(error_of([&] { nasmc::set_controller_setting(&s, "oracle.theta", {1, 2}); })
                .find("oracle.theta"),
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
  const std::string path2 = write_temp("projection: {g_min: 0.5, g_max: 0.2}\nadaptation: {g_init: 0.3}\n");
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
  EXPECT_NE(err_of_text("trajectory: {type: circle, radius: -1}").find("radius"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {theta: [1, 2, 3]}").find("plant.theta"), std::string::npos);
  EXPECT_NE(err_of_text("plant: {delay_steps: 2.5}").find("plant.delay_steps"), std::string::npos);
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
  EXPECT_EQ(sc.plant.speed_noise_std[1], 0.002);
  EXPECT_EQ(sc.plant.speed_bias[1], -0.01);
  EXPECT_EQ(sc.plant.odometry_noise_std[0], 0.003);
  EXPECT_EQ(sc.plant.load_change_count, 1);
  EXPECT_EQ(sc.plant.load_changes[0].theta_scale[0], 2);
  EXPECT_EQ(sc.settle_time, 5);
}

}  // namespace
