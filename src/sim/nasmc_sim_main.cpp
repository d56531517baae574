// nasmc_sim: runs controllers on a scenario and prints their metrics.
//   nasmc_sim --scenario FILE.yaml [--controller NAME|all] [--config FILE]
//             [--csv OUT.csv] [--json] [--lcm [URL]] [--lcm-channel NAME]
//             [--oracle-keeps-theta]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "nasmc/closed_loop.hpp"
#ifdef NASMC_HAVE_TELEMETRY
#include "nasmc/telemetry.hpp"
#endif

namespace {

// A controller as the simulator names it: a type plus, for the NA-SMC, the
// form of f_hat ("nasmc_plain" is (17) as printed) or the learning law
// ("nasmc_gradient" is (28)-(30) as printed, with gamma_3 = 0.1 in place
// of the least squares law's 1e-4, g_hat multiplying u as in (18):
// f_structure increment, g_hat in [g_min, 2]).
struct Variant {
  std::string label;
  nasmc_controller_type type;
  bool plain_f;
  bool gradient = false;
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {{"nasmc", NASMC_NASMC, false},
                                         {"nasmc_plain", NASMC_NASMC, true},
                                         {"nasmc_gradient", NASMC_NASMC, false, true},
                                         {"smc", NASMC_SMC, false},
                                         {"pid", NASMC_PID, false},
                                         {"kinematic", NASMC_KINEMATIC, false},
                                         {"adaptive", NASMC_ADAPTIVE, false},
                                         {"oracle", NASMC_ORACLE, false}};
  return v;
}

void usage(std::ostream& os) {
  os << "usage: nasmc_sim --scenario FILE.yaml [--controller NAME|all] [--config FILE]\n"
        "                 [--csv OUT.csv] [--json] [--lcm [URL]] [--lcm-channel NAME]\n"
        "                 [--oracle-keeps-theta]\n"
        "  NAME:";
  for (const Variant& v : variants()) os << " " << v.label << ",";
  os << " or all\n"
        "  --config   controller settings (default: "
     << nasmc::default_config_dir()
     << "/nasmc.yaml)\n"
        "  --csv      every step of every controller run, one row per step\n"
        "  --json     one JSON object with the metrics instead of the table\n"
        "  --lcm      publish telemetry (default URL udpm://239.255.76.67:7667?ttl=0)\n"
        "  --oracle-keeps-theta  the oracle uses the settings' oracle.theta (an identified\n"
        "             robot) instead of being told the plant's true theta at every step\n";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

// Several observers behind one.
class FanOut : public nasmc::StepObserver {
 public:
  void add(nasmc::StepObserver* o) {
    if (o) observers_.push_back(o);
  }
  void on_step(const nasmc::StepRecord& r) override {
    for (auto* o : observers_) o->on_step(r);
  }
  bool empty() const { return observers_.empty(); }

 private:
  std::vector<nasmc::StepObserver*> observers_;
};

class CsvWriter : public nasmc::StepObserver {
 public:
  explicit CsvWriter(const std::string& path) : out_(path) {
    if (!out_) throw nasmc::ConfigError("--csv: cannot write '" + path + "'");
    out_ << "controller,step,time,x,y,psi,point_x,point_y,ref_x,ref_y,"
            "speed_lin,speed_ang,x_ref_lin,x_ref_ang,u_lin,u_ang,s_lin,s_ang,"
            "e_lin,e_ang,position_error,f_hat_lin,f_hat_ang,g_hat_lin,g_hat_ang,"
            "delta_hat_lin,delta_hat_ang,u_delta_lin,u_delta_ang,"
            "weight_norm_f,weight_norm_g,weight_norm_delta,status,"
            "accel_limit_lin,accel_limit_ang,delay_steps\n";
    out_.precision(9);
  }
  void set_label(const std::string& label) { label_ = label; }
  void on_step(const nasmc::StepRecord& r) override {
    const nasmc_output& o = r.output;
    out_ << label_ << ',' << r.step << ',' << r.time << ',' << r.input.pose[0] << ','
         << r.input.pose[1] << ',' << r.input.pose[2] << ',' << r.true_point[0] << ','
         << r.true_point[1] << ',' << r.input.ref[0][0] << ',' << r.input.ref[0][1] << ','
         << r.input.speed[0] << ',' << r.input.speed[1] << ',' << o.x_ref[0] << ',' << o.x_ref[1]
         << ',' << o.u[0] << ',' << o.u[1] << ',' << o.s[0] << ',' << o.s[1] << ',' << o.e[0] << ','
         << o.e[1] << ',' << r.position_error << ',' << o.f_hat[0] << ',' << o.f_hat[1] << ','
         << o.g_hat[0] << ',' << o.g_hat[1] << ',' << o.delta_hat[0] << ',' << o.delta_hat[1] << ','
         << o.u_delta[0] << ',' << o.u_delta[1] << ',' << o.weight_norm_f << ',' << o.weight_norm_g
         << ',' << o.weight_norm_delta << ',' << o.status << ',' << o.accel_limit[0] << ','
         << o.accel_limit[1] << ',' << o.delay_steps << '\n';
  }

 private:
  std::ofstream out_;
  std::string label_;
};

#ifdef NASMC_HAVE_TELEMETRY
// Publishes every step; paced so that a fast simulation does not overrun
// the queue or the receivers' socket buffers.
class LcmObserver : public nasmc::StepObserver {
 public:
  LcmObserver(const nasmc::TelemetryOptions& options, double max_rate_hz)
      : publisher_(options), period_(1.0 / max_rate_hz) {
    if (!publisher_.ok())
      std::cerr << "nasmc_sim: warning: telemetry off: " << publisher_.error() << "\n";
  }
  void on_step(const nasmc::StepRecord& r) override {
    if (!publisher_.ok()) return;
    const auto start = std::chrono::steady_clock::now();
    publisher_.publish(static_cast<int64_t>(std::llround(r.time * 1e6)), *r.controller, r.input,
                       r.output, r.step_time_s);
    while (publisher_.queued() > publisher_.sent() + publisher_.dropped() + 64)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::this_thread::sleep_until(start + std::chrono::duration<double>(period_));
  }
  const nasmc::TelemetryPublisher& publisher() const { return publisher_; }

 private:
  nasmc::TelemetryPublisher publisher_;
  double period_;
};
#endif

struct Options {
  std::string scenario_path, config_path, csv_path, controller = "all";
  std::string lcm_url, lcm_channel = "NASMC_TELEMETRY";
  bool json = false, lcm = false, oracle_keeps_theta = false;
};

// Fills `o` from the command line; returns -1 to go on, else the exit status.
int parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "nasmc_sim: " << name << " needs a value\n";
        usage(std::cerr);
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--scenario") o.scenario_path = value("--scenario");
    else if (arg == "--controller") o.controller = value("--controller");
    else if (arg == "--config") o.config_path = value("--config");
    else if (arg == "--csv") o.csv_path = value("--csv");
    else if (arg == "--json") o.json = true;
    else if (arg == "--oracle-keeps-theta") o.oracle_keeps_theta = true;
    else if (arg == "--lcm") {
      o.lcm = true;
      if (i + 1 < argc && std::strncmp(argv[i + 1], "--", 2) != 0) o.lcm_url = argv[++i];
    } else if (arg == "--lcm-channel") o.lcm_channel = value("--lcm-channel");
    else if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    } else {
      std::cerr << "nasmc_sim: unknown option '" << arg << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (o.scenario_path.empty()) {
    std::cerr << "nasmc_sim: --scenario is required\n";
    usage(std::cerr);
    return 2;
  }
  return -1;
}

// The settings a variant runs with on the scenario.
nasmc_settings variant_settings(const Variant& v, const nasmc::Scenario& scenario,
                                const std::string& config_path) {
  nasmc_settings s = nasmc::settings_for_scenario(scenario, config_path, v.type);
  if (v.plain_f) s.f_structure = NASMC_F_PLAIN;
  if (v.gradient) {
    s.adaptation_law = NASMC_LAW_GRADIENT;
    s.gamma_delta = 0.1;
    s.f_structure = NASMC_F_INCREMENT;
    s.g_max = 2.0;
    s.g_init[0] = s.g_init[1] = 1.0;
  }
  return s;
}

using Results = std::vector<std::pair<std::string, nasmc::Metrics>>;

void print_json(const nasmc::Scenario& scenario, const Results& results) {
  std::ostringstream os;
  os << "{\"scenario\": \"" << scenario.name
     << "\", \"duration_s\": " << json_number(scenario.duration)
     << ", \"sample_time_s\": " << json_number(scenario.sample_time)
     << ", \"settle_time_s\": " << json_number(scenario.settle_time) << ", \"controllers\": {";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const nasmc::Metrics& m = results[i].second;
    os << (i ? ", " : "") << "\"" << results[i].first << "\": {"
       << "\"rms_position_error_m\": " << json_number(m.rms_position_error_m)
       << ", \"rms_position_error_after_settle_m\": "
       << json_number(m.rms_position_error_after_settle_m)
       << ", \"max_position_error_m\": " << json_number(m.max_position_error_m)
       << ", \"max_position_error_after_settle_m\": "
       << json_number(m.max_position_error_after_settle_m)
       << ", \"final_position_error_m\": " << json_number(m.final_position_error_m)
       << ", \"iae_m_s\": " << json_number(m.iae_m_s)
       << ", \"control_total_variation\": " << json_number(m.control_total_variation)
       << ", \"control_effort\": " << json_number(m.control_effort)
       << ", \"rms_speed_error_after_settle\": " << json_number(m.rms_speed_error)
       << ", \"nonfinite_outputs\": " << m.nonfinite_outputs
       << ", \"limit_violations\": " << m.limit_violations
       << ", \"rejected_inputs\": " << m.rejected_inputs << ", \"steps\": " << m.steps << "}";
  }
  os << "}}";
  std::cout << os.str() << std::endl;
}

void print_table(const nasmc::Scenario& scenario, const Results& results) {
  std::printf("scenario %s: %.0f s at T0 = %.3f s, metrics after %.0f s\n", scenario.name.c_str(),
              scenario.duration, scenario.sample_time, scenario.settle_time);
  std::printf("%-15s %12s %12s %12s %12s %10s %10s %8s\n", "controller", "rms_all_mm",
              "rms_settl_mm", "max_settl_mm", "final_mm", "iae_m_s", "tv_u", "nonfin");
  for (const auto& r : results) {
    const nasmc::Metrics& m = r.second;
    std::printf("%-15s %12.2f %12.2f %12.2f %12.2f %10.4f %10.2f %8ld\n", r.first.c_str(),
                1e3 * m.rms_position_error_m, 1e3 * m.rms_position_error_after_settle_m,
                1e3 * m.max_position_error_after_settle_m, 1e3 * m.final_position_error_m,
                m.iae_m_s, m.control_total_variation, m.nonfinite_outputs);
  }
}

// Runs the chosen variants on the scenario with the observers the options
// ask for, and prints the metrics.
void run(const Options& o, const std::vector<Variant>& chosen) {
  const nasmc::Scenario scenario = nasmc::load_scenario(o.scenario_path);
  FanOut observers;
  std::unique_ptr<CsvWriter> csv;
  if (!o.csv_path.empty()) {
    csv.reset(new CsvWriter(o.csv_path));
    observers.add(csv.get());
  }
#ifdef NASMC_HAVE_TELEMETRY
  std::unique_ptr<LcmObserver> telemetry;
  if (o.lcm) {
    nasmc::TelemetryOptions options;
    if (!o.lcm_url.empty()) options.url = o.lcm_url;
    options.channel = o.lcm_channel;
    telemetry.reset(new LcmObserver(options, 1000.0));
    observers.add(telemetry.get());
  }
#else
  if (o.lcm) std::cerr << "nasmc_sim: warning: built without LCM telemetry; --lcm ignored\n";
#endif

  Results results;
  for (const Variant& v : chosen) {
    const nasmc_settings s = variant_settings(v, scenario, o.config_path);
    if (csv) csv->set_label(v.label);
    results.emplace_back(
        v.label, nasmc::run_closed_loop(scenario, s, observers.empty() ? nullptr : &observers,
                                        o.oracle_keeps_theta));
  }
  if (o.json) print_json(scenario, results);
  else print_table(scenario, results);
#ifdef NASMC_HAVE_TELEMETRY
  telemetry.reset();  // drains and joins
#endif
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int status = parse_options(argc, argv, o);
  if (status >= 0) return status;

  std::vector<Variant> chosen;
  for (const Variant& v : variants())
    if (o.controller == "all" || o.controller == v.label) chosen.push_back(v);
  if (chosen.empty()) {
    std::cerr << "nasmc_sim: unknown controller '" << o.controller << "'\n";
    usage(std::cerr);
    return 2;
  }

  try {
    run(o, chosen);
  } catch (const std::exception& e) {
    std::cerr << "nasmc_sim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
