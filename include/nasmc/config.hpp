// nasmc/config.hpp - controller settings and scenarios from YAML (and from
// any key/value source, such as rosparam), validated with errors that name
// the key. Not real-time: used at start-up by the simulator and the node.
#ifndef NASMC_CONFIG_HPP
#define NASMC_CONFIG_HPP

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

namespace nasmc {

// Every configuration problem: the message names the key and the file.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One controller setting: its YAML key (dotted path, as in
// config/nasmc.yaml), how many numbers it takes, and its meaning.
struct SettingInfo {
  std::string key;
  int count;  // 1 or 2 (per channel), or more for matrices
  std::string unit;
  std::string help;
};

// All numeric controller settings, in config/nasmc.yaml order.
const std::vector<SettingInfo>& controller_setting_keys();

// Sets one numeric setting by key; one number given for a vector setting
// applies to every entry. Throws ConfigError on an unknown key, a wrong count or a
// non-finite value. Range checks are nasmc_settings_validate's.
void set_controller_setting(nasmc_settings* s, const std::string& key,
                            const std::vector<double>& values);
// Reads one numeric setting back (for logging and dynamic_reconfigure).
std::vector<double> get_controller_setting(const nasmc_settings& s, const std::string& key);

// Non-numeric settings go through this one: "controller" (a
// nasmc_controller_type_name), "adaptation.f_structure" ("increment" |
// "plain" | "relative"), "adaptation.signal" ("surface" | "prediction"),
// "adaptation.law" ("rls" | "gradient"), and "nominal.robot",
// "oracle.robot", "adaptive.robot" (a nasmc_robot_name).
void set_controller_word(nasmc_settings* s, const std::string& key, const std::string& value);

// Applies a YAML mapping (the whole of config/nasmc.yaml, or a scenario's
// `controller:` section) on top of *s. `where` names the source in errors.
void apply_controller_yaml(const YAML::Node& node, nasmc_settings* s, const std::string& where);

// Defaults, then the file; validates. Throws ConfigError.
nasmc_settings load_controller_settings(const std::string& path);
// Throws ConfigError with nasmc_settings_validate's message.
void validate_or_throw(const nasmc_settings& s, const std::string& where);

// Numbers of a YAML scalar or (nested) sequence, all finite; ConfigError
// names key and where otherwise.
std::vector<double> yaml_numbers(const YAML::Node& node, const std::string& key,
                                 const std::string& where);
// The text of a scalar node (a key or a value); ConfigError naming `key`
// when it is a list, a mapping or missing.
std::string yaml_word(const YAML::Node& node, const std::string& key, const std::string& where);
// theta of an identified robot by its nasmc_robot_name; nullptr if unknown.
const nasmc_theta* theta_by_robot_name(const std::string& name);

// The package's config directory, for default paths: $NASMC_CONFIG_DIR when
// set and not empty; else share/nasmc/config of the install space the
// library was loaded from; else the source tree's config/ (devel space).
std::string default_config_dir();

// A simulation scenario (config/scenarios/*.yaml).
struct Scenario {
  std::string name;  // file stem
  std::string path;
  double duration = 150.0;   // [s]
  double sample_time = 0.1;  // [s]
  unsigned long long seed = 1;
  double settle_time = 50.0;  // metrics.settle_time [s]
  nasmc_plant_settings plant{};
  nasmc_trajectory trajectory{};
  YAML::Node controller;  // optional overrides of config/nasmc.yaml
};

// Parses and validates a scenario; unknown keys and bad values throw
// ConfigError naming the key.
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const YAML::Node& root, const std::string& where);

// Reads a trajectory mapping (the scenario's `trajectory:`), also used by
// the node's parameters. Keys of other types are ignored here (the node
// merges its defaults with a launch argument's type); scenarios refuse them
// with check_trajectory_keys.
nasmc_trajectory parse_trajectory(const YAML::Node& node, const std::string& where);

// Refuses, like a misspelt key, a trajectory key that the mapping's type
// does not use (`center` on a square, `radius` on a pentagon, both `speed`
// and `period` on a lemniscate); the error names the key and lists the
// type's keys. Throws ConfigError.
void check_trajectory_keys(const YAML::Node& node, const std::string& where);

// Why the robot cannot follow the trajectory within max_speed
// [m/s, rad/s], or "" when it can: a path speed (polygon, circle, a
// waypoint segment, the lemniscate's peak) above max_speed[0], or the
// heading rate of a circle or lemniscate above max_speed[1]. Polygon
// corners turn in no time at any speed and are not counted. The message
// names the value and the limit.
std::string trajectory_speed_problem(const nasmc_trajectory& trajectory, const double max_speed[2]);

// The scenario as YAML that load_scenario reads back to the same numbers
// (shortest decimal that parses back exactly); `description` goes in as
// the description. Robots known by name are written by name.
std::string scenario_to_yaml(const Scenario& scenario, const std::string& description);

}  // namespace nasmc

#endif  // NASMC_CONFIG_HPP
