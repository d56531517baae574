// nasmc_sweep: draws random scenarios (sweep.hpp) and runs every controller
// on each, told and not told about the firmware, in this process; prints
// one JSON object with every number (bench/sweep turns it into a report).
//   nasmc_sweep [--seed S] [--count N] [--first I] [--jobs J] [--config FILE]
//               [--controllers a,b,..] [--modes M,..] [--json OUT]
//               [--write-scenarios DIR] [--no-run]
//   modes: told, not_told (the default), told_blended, not_told_blended
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "nasmc/sweep.hpp"

namespace {

void usage(std::ostream& os) {
  os << "usage: nasmc_sweep [--seed S] [--count N] [--first I] [--jobs J] [--config FILE]\n"
        "                   [--controllers a,b,..] [--modes M,..] [--json OUT]\n"
        "                   [--write-scenarios DIR] [--no-run]\n"
        "  cases I .. I+N-1 of seed S (default 1, 300, 0), every controller by default\n"
        "  --modes            told, not_told (default both), told_blended, not_told_blended\n"
        "                     (corners blended at 0.4 of the linear limit told or assumed)\n"
        "  --write-scenarios  each case in each mode as DIR/sweep_s<S>_<i>_<mode>.yaml,\n"
        "                     for nasmc_sim --scenario\n"
        "  --no-run           only write the scenarios\n"
        "  --json             where the results go (default: standard output)\n";
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string word;
  while (std::getline(ss, word, ','))
    if (!word.empty()) out.push_back(word);
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string list(const double* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + num(v[i]);
  return out + "]";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string trajectory_json(const nasmc_trajectory& t) {
  std::ostringstream os;
  os << "{\"type\": " << quoted(nasmc_trajectory_type_name(t.type));
  switch (t.type) {
    case NASMC_TRAJ_PENTAGON:
    case NASMC_TRAJ_SQUARE:
      os << ", \"size\": " << num(t.size) << ", \"speed\": " << num(t.speed)
         << ", \"heading\": " << num(t.heading);
      break;
    case NASMC_TRAJ_CIRCLE:
      os << ", \"radius\": " << num(t.radius) << ", \"speed\": " << num(t.speed);
      break;
    case NASMC_TRAJ_LEMNISCATE:
      os << ", \"size\": " << num(t.size) << ", \"period\": " << num(t.period);
      break;
    case NASMC_TRAJ_IDENTIFICATION:
      os << ", \"size\": " << num(t.size) << ", \"speed\": " << num(t.speed);
      break;
    default: os << ", \"points\": " << t.waypoint_count; break;
  }
  return os.str() + "}";
}

std::string case_header_json(const nasmc::SweepCase& c, const nasmc::ReachBound& b) {
  const nasmc_plant_settings& p = c.scenario.plant;
  std::ostringstream os;
  os << "{\"index\": " << c.index << ", \"class\": " << quoted(nasmc::sweep_class_name(c.klass))
     << ", \"robot\": " << quoted(c.robot) << ", \"path_speed\": " << num(c.path_speed)
     << ", \"summary\": " << quoted(c.summary)
     << ", \"trajectory\": " << trajectory_json(c.scenario.trajectory)
     << ", \"plant\": {\"max_accel\": " << list(p.max_accel, 2)
     << ", \"max_speed\": " << list(p.max_speed, 2) << ", \"delay_steps\": " << p.delay_steps
     << ", \"a\": " << num(p.a) << ", \"load_time\": " << num(p.load_changes[0].time)
     << ", \"load_scale\": " << list(p.load_changes[0].theta_scale, 2)
     << ", \"slip_std\": " << num(p.slip_std) << ", \"speed_bias\": " << list(p.speed_bias, 2)
     << ", \"speed_noise_std\": " << list(p.speed_noise_std, 2)
     << ", \"odometry_noise_std\": " << list(p.odometry_noise_std, 3) << "}"
     << ", \"bound\": {\"jumps\": " << b.jumps << ", \"worst_jump_m_s\": " << num(b.worst_jump)
     << ", \"worst_turn_rad\": " << num(b.worst_turn)
     << ", \"accel_envelope_m_s2\": " << num(b.accel_envelope) << ", \"lag_s\": " << num(b.lag)
     << ", \"peak_any_m\": " << num(b.peak_any) << ", \"peak_causal_m\": " << num(b.peak_causal)
     << ", \"rms_causal_m\": " << num(b.rms_causal)
     << ", \"share_within_max\": " << num(b.share_within_max)
     << ", \"worst_reaction_s\": " << num(b.worst_reaction)
     << ", \"worst_early_reach_m\": " << num(b.worst_early_reach) << ", \"worst_trace\": [";
  for (std::size_t i = 0; i < b.worst_trace.size(); ++i)
    os << (i ? ", " : "") << list(b.worst_trace[i].data(), 4);
  os << "]}";
  return os.str();
}

std::string run_json(const nasmc::SweepRun& r) {
  const nasmc::Metrics& m = r.metrics;
  std::ostringstream os;
  os << "{\"rms_after_settle_m\": " << num(m.rms_position_error_after_settle_m)
     << ", \"max_after_settle_m\": " << num(m.max_position_error_after_settle_m)
     << ", \"max_m\": " << num(m.max_position_error_m)
     << ", \"share_within\": " << num(r.share_within)
     << ", \"limit_cycle\": " << (r.limit_cycle ? "true" : "false")
     << ", \"nonfinite\": " << m.nonfinite_outputs
     << ", \"speed_violations\": " << m.limit_violations
     << ", \"limit_violations\": " << r.rate_violations
     << ", \"first_violation_step\": " << r.first_violation_step
     << ", \"first_violation_status\": " << r.first_violation_status
     << ", \"worst_violation\": " << num(r.worst_violation)
     << ", \"total_variation\": " << num(m.control_total_variation)
     << ", \"max_reference_lag_s\": " << num(r.max_reference_lag)
     << ", \"final_delay_steps\": " << r.final_delay_steps
     << ", \"final_accel_limit\": " << list(r.final_accel_limit, 2)
     << ", \"min_g_hat_ratio\": " << list(r.min_g_hat_ratio, 2)
     << ", \"g_hat_on_floor_s\": " << list(r.g_hat_on_floor_s, 2) << "}";
  return os.str();
}

struct Options {
  unsigned long long seed = 1;
  int count = 300, first = 0;
  int jobs = static_cast<int>(std::thread::hardware_concurrency());
  std::string config_path, json_path, write_dir;
  bool run = true;
  std::vector<std::string> controllers, modes = {"told", "not_told"};
};

// Fills `o` from the command line; returns -1 to go on, else the exit status.
int parse_options(int argc, char** argv, Options& o) {
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t)
    o.controllers.push_back(nasmc_controller_type_name(static_cast<nasmc_controller_type>(t)));
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "nasmc_sweep: " << arg << " needs a value\n";
        usage(std::cerr);
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--seed") o.seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (arg == "--count") o.count = std::atoi(value().c_str());
    else if (arg == "--first") o.first = std::atoi(value().c_str());
    else if (arg == "--jobs") o.jobs = std::atoi(value().c_str());
    else if (arg == "--config") o.config_path = value();
    else if (arg == "--controllers") o.controllers = split(value());
    else if (arg == "--modes") o.modes = split(value());
    else if (arg == "--json") o.json_path = value();
    else if (arg == "--write-scenarios") o.write_dir = value();
    else if (arg == "--no-run") o.run = false;
    else if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    } else {
      std::cerr << "nasmc_sweep: unknown option '" << arg << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (o.count < 0 || o.first < 0) {
    std::cerr << "nasmc_sweep: --count and --first must be >= 0\n";
    return 2;
  }
  return -1;
}

// The options with the controllers and modes looked up by name.
struct Plan {
  Options options;
  std::vector<nasmc_controller_type> types;
  std::vector<nasmc::SweepMode> modes;
};

// Looks up the names of `plan.options`; false (and a message) on an unknown one.
bool resolve_names(Plan& plan) {
  for (const auto& name : plan.options.controllers) {
    const nasmc_controller_type t = nasmc_controller_type_from_name(name.c_str());
    if (t == NASMC_CONTROLLER_TYPE_COUNT) {
      std::cerr << "nasmc_sweep: unknown controller '" << name << "'\n";
      return false;
    }
    plan.types.push_back(t);
  }
  for (const auto& name : plan.options.modes) {
    nasmc::SweepMode mode;
    if (nasmc::sweep_mode_from_name(name, &mode)) plan.modes.push_back(mode);
    else {
      std::cerr << "nasmc_sweep: unknown mode '" << name
                << "' (told, not_told, told_blended, not_told_blended)\n";
      return false;
    }
  }
  return true;
}

void write_case_scenarios(const Plan& plan, const nasmc::SweepCase& c, int index) {
  const std::string& dir = plan.options.write_dir;
  for (nasmc::SweepMode mode : plan.modes) {
    const nasmc::Scenario sc = nasmc::sweep_scenario(c, mode);
    std::ofstream out(dir + "/" + sc.name + ".yaml");
    out << nasmc::scenario_to_yaml(sc, "nasmc_sweep --seed " + std::to_string(plan.options.seed) +
                                           ", case " + std::to_string(index) + ", " +
                                           nasmc::sweep_mode_name(mode) + ": " + c.summary);
    if (!out) throw nasmc::ConfigError("cannot write " + dir + "/" + sc.name + ".yaml");
  }
}

// One case with every controller's run in every mode.
std::string case_json(const Plan& plan, const nasmc::SweepCase& c) {
  std::string json = case_header_json(c, nasmc::reach_bound(c.scenario)) + ", \"runs\": {";
  for (std::size_t m = 0; m < plan.modes.size(); ++m) {
    const nasmc::Scenario sc = nasmc::sweep_scenario(c, plan.modes[m]);
    json += std::string(m ? ", " : "") + quoted(nasmc::sweep_mode_name(plan.modes[m])) + ": {";
    for (std::size_t t = 0; t < plan.types.size(); ++t)
      json += std::string(t ? ", " : "") + quoted(nasmc_controller_type_name(plan.types[t])) +
              ": " + run_json(nasmc::run_sweep(sc, plan.types[t], plan.options.config_path));
    json += "}";
  }
  return json + "}}";
}

// Every case on `jobs` threads: the JSON of case n at n, the errors apart.
std::vector<std::string> run_cases(const Plan& plan, std::vector<std::string>& errors) {
  const Options& o = plan.options;
  std::vector<std::string> results(o.count);
  std::mutex errors_mutex;
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int n = next++; n < o.count; n = next++) {
      const int index = o.first + n;
      try {
        const nasmc::SweepCase c = nasmc::draw_sweep_case(o.seed, index);
        if (!o.write_dir.empty()) write_case_scenarios(plan, c, index);
        if (o.run) results[n] = case_json(plan, c);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(errors_mutex);
        errors.push_back("case " + std::to_string(index) + ": " + e.what());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, o.jobs); ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  return results;
}

std::string sweep_json(const Plan& plan, double seconds, const std::vector<std::string>& cases) {
  const Options& o = plan.options;
  std::ostringstream os;
  os << "{\"seed\": " << o.seed << ", \"first\": " << o.first << ", \"count\": " << o.count
     << ", \"duration_s\": " << num(nasmc::kSweepDuration)
     << ", \"settle_time_s\": " << num(nasmc::kSweepSettleTime)
     << ", \"within_m\": " << num(nasmc::kSweepWithinM)
     << ", \"limit_cycle_share\": " << num(nasmc::kSweepLimitCycleShare)
     << ", \"samples_ahead\": " << nasmc::kSweepSamplesAhead
     << ", \"wall_time_s\": " << num(seconds) << ", \"controllers\": [";
  for (std::size_t t = 0; t < plan.types.size(); ++t)
    os << (t ? ", " : "") << quoted(nasmc_controller_type_name(plan.types[t]));
  os << "], \"modes\": [";
  for (std::size_t m = 0; m < plan.modes.size(); ++m)
    os << (m ? ", " : "") << quoted(nasmc::sweep_mode_name(plan.modes[m]));
  os << "], \"cases\": [\n";
  for (int n = 0; n < o.count; ++n) os << (n ? ",\n" : "") << cases[n];
  os << "\n]}\n";
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  Plan plan;
  const int status = parse_options(argc, argv, plan.options);
  if (status >= 0) return status;
  if (!resolve_names(plan)) return 2;
  const Options& o = plan.options;

  const auto started = std::chrono::steady_clock::now();
  std::vector<std::string> errors;
  const std::vector<std::string> cases = run_cases(plan, errors);
  if (!errors.empty()) {
    for (const auto& e : errors) std::cerr << "nasmc_sweep: error: " << e << "\n";
    return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cerr << "nasmc_sweep: " << o.count << " cases x " << plan.modes.size() << " modes x "
            << plan.types.size() << " controllers in " << num(seconds) << " s\n";
  if (!o.run) return 0;

  const std::string json = sweep_json(plan, seconds, cases);
  if (o.json_path.empty()) {
    std::cout << json;
  } else {
    std::ofstream out(o.json_path);
    out << json;
    if (!out) {
      std::cerr << "nasmc_sweep: cannot write '" << o.json_path << "'\n";
      return 1;
    }
  }
  return 0;
}
