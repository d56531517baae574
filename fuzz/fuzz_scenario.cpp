// libFuzzer harness: arbitrary text through the YAML loaders of
// src/config: load_scenario (from a file), parse_scenario,
// apply_controller_yaml and load_controller_settings. The loaders promise
// ConfigError for every bad input; any other exception, or a crash, is a
// failure. What a loader accepts must be usable: a scenario's plant and
// trajectory initialise, accepted controller settings validate, and a
// short closed loop with them keeps its commands safe.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_common.h"
#include "nasmc/config.hpp"
#include "nasmc/trajectory.h"

namespace {

[[noreturn]] void escaped(const char* where, const std::exception* e) {
  std::fprintf(stderr, "%s let an exception other than ConfigError out: %s: %s\n", where,
               e ? typeid(*e).name() : "(not a std::exception)", e ? e->what() : "");
  __builtin_trap();
}

// Runs f; ConfigError is the documented outcome, anything else traps.
template <typename F>
bool only_config_error(const char* where, F f) {
  try {
    f();
    return true;
  } catch (const nasmc::ConfigError& e) {
    FZ_CHECK(e.what()[0] != '\0', "%s threw an empty ConfigError", where);
    return false;
  } catch (const YAML::Exception& e) {
    // NASMC_FUZZ_SKIP_KNOWN: yaml-cpp conversions the loaders do not wrap yet
    if (fz_skip_known()) return false;
    escaped(where, &e);
  } catch (const std::exception& e) {
    escaped(where, &e);
  } catch (...) {
    escaped(where, nullptr);
  }
}

const std::string& temp_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/nasmc-fuzz-" + std::to_string(getpid()) +
           ".yaml";
  }();
  return path;
}

void write_file(const std::string& path, const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  FZ_CHECK(f != nullptr, "cannot write %s", path.c_str());
  if (size) FZ_CHECK(std::fwrite(data, 1, size, f) == size, "short write");
  std::fclose(f);
}

// A few closed-loop steps with what the scenario loader accepted.
void run_accepted(const nasmc::Scenario& sc, const nasmc_settings& settings) {
  nasmc_plant plant;
  char message[160];
  FZ_CHECK(nasmc_plant_init(&plant, &sc.plant, message, sizeof(message)) == 0,
           "accepted scenario's plant refused: %s", message);
  FZ_CHECK(nasmc_trajectory_validate(&sc.trajectory, message, sizeof(message)) == 0,
           "accepted scenario's trajectory refused: %s", message);
  nasmc_controller c;
  nasmc_error_info info;
  FZ_CHECK(nasmc_controller_init(&c, &settings, &info) == NASMC_OK,
           "accepted controller settings refused: %s", info.message);
  fz_monitor m{};
  nasmc_output out{};
  const double t0 = settings.t0;
  for (int k = 0; k < 50; ++k) {
    nasmc_odometry odom;
    nasmc_plant_measure(&plant, &odom);
    nasmc_input in;
    nasmc_input_fill(&in, odom.pose, odom.speed, &sc.trajectory, k * t0, t0);
    fz_step_checked(&c, &m, &in, &out);
    nasmc_plant_step(&plant, out.u);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // NASMC_FUZZ_SKIP_KNOWN: an alias can make a cyclic node, which the
  // loaders recurse into without end (reported, see fuzz/regressions/).
  if (fz_skip_known() && text.find('*') != std::string::npos) return 0;
  const std::string& path = temp_path();
  write_file(path, data, size);

  // The file path, as the simulator and the node use it.
  nasmc::Scenario from_file;
  const bool file_ok =
      only_config_error("load_scenario", [&] { from_file = nasmc::load_scenario(path); });

  // The same text parsed here: yaml-cpp's own parse errors are not the
  // loader's to wrap, every later step is.
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    FZ_CHECK(!file_ok, "load_scenario accepted text that YAML::Load rejects");
    only_config_error("load_controller_settings", [&] { nasmc::load_controller_settings(path); });
    return 0;
  }
  nasmc::Scenario sc;
  const bool parsed =
      only_config_error("parse_scenario", [&] { sc = nasmc::parse_scenario(root, "fuzz"); });
  FZ_CHECK(parsed == file_ok, "parse_scenario %d but load_scenario %d", parsed, file_ok);

  nasmc_settings direct;
  nasmc_settings_default(&direct);
  if (only_config_error("apply_controller_yaml",
                        [&] { nasmc::apply_controller_yaml(root, &direct, "fuzz"); })) {
    nasmc_error_info info;
    const bool valid = nasmc_settings_validate(&direct, &info) == NASMC_OK;
    nasmc_settings loaded;
    const bool loaded_ok = only_config_error(
        "load_controller_settings", [&] { loaded = nasmc::load_controller_settings(path); });
    FZ_CHECK(valid == loaded_ok, "validate %d but load_controller_settings %d", valid, loaded_ok);
  } else {
    FZ_CHECK(!only_config_error("load_controller_settings",
                                [&] { nasmc::load_controller_settings(path); }),
             "load_controller_settings accepted what apply_controller_yaml refused");
  }

  if (parsed) {
    // What the simulator does: defaults, then the scenario's overrides.
    nasmc_settings settings;
    nasmc_settings_default(&settings);
    const bool ok = only_config_error("apply_controller_yaml(scenario.controller)", [&] {
      nasmc::apply_controller_yaml(sc.controller, &settings, "fuzz (controller)");
      nasmc::validate_or_throw(settings, "fuzz (controller)");
    });
    FZ_CHECK(ok, "parse_scenario accepted a controller section that does not apply");
    settings.t0 = sc.sample_time;
    nasmc_error_info info;
    if (nasmc_settings_validate(&settings, &info) == NASMC_OK) run_accepted(sc, settings);
  }
  return 0;
}
