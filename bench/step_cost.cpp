// Cost of one controller step: wall time per step (median, p99, max over
// at least 10^6 steps) for every controller, and the same NA-SMC step in
// the plain Eigen implementation of the tests, in one run, interleaved in
// rounds so that load from other tenants falls on every subject alike.
//   step_cost [--steps N] [--json FILE]
//   step_cost --callgrind CONTROLLER --steps N   (for instruction counts)
//   step_cost --list                             (the controller names)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "nasmc/closed_loop.hpp"
#include "reference_eigen.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Inputs recorded from a closed loop on the disturbed pentagon, so the
// timed steps see realistic values (corners, saturation, noise).
std::vector<nasmc_input> record_inputs(std::size_t count) {
  nasmc::Scenario sc =
      nasmc::load_scenario(nasmc::default_config_dir() + "/scenarios/pentagon_disturbed.yaml");
  sc.duration = count * sc.sample_time;
  const nasmc_settings s = nasmc::settings_for_scenario(sc, "", NASMC_NASMC);
  struct Rec : nasmc::StepObserver {
    std::vector<nasmc_input> in;
    void on_step(const nasmc::StepRecord& r) override { in.push_back(r.input); }
  } rec;
  nasmc::run_closed_loop(sc, s, &rec);
  return rec.in;
}

struct Stats {
  double median_ns, p99_ns, max_ns, mean_ns;
};

Stats summarize(std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  double sum = 0;
  for (double v : ns) sum += v;
  return {ns[ns.size() / 2], ns[static_cast<std::size_t>(0.99 * (ns.size() - 1))], ns.back(),
          sum / ns.size()};
}

// Median cost of reading the clock twice, subtracted from every sample.
double timer_overhead_ns() {
  std::vector<double> ns(200000);
  for (double& v : ns) {
    const auto a = Clock::now();
    const auto b = Clock::now();
    v = std::chrono::duration<double, std::nano>(b - a).count();
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

// Times `steps` calls of step(input), appending the samples to ns.
template <typename Step>
void time_steps(const std::vector<nasmc_input>& inputs, std::size_t first, std::size_t steps,
                double overhead, Step step, std::vector<double>* ns) {
  for (std::size_t k = first; k < first + steps; ++k) {
    const nasmc_input& in = inputs[k % inputs.size()];
    const auto a = Clock::now();
    step(in);
    const auto b = Clock::now();
    ns->push_back(
        std::max(0.0, std::chrono::duration<double, std::nano>(b - a).count() - overhead));
  }
}

nasmc_settings settings_of(nasmc_controller_type type) {
  nasmc_settings s = nasmc::load_controller_settings(nasmc::default_config_dir() + "/nasmc.yaml");
  s.type = type;
  return s;
}

volatile double g_sink;  // keeps the optimiser from dropping the steps

}  // namespace

int main(int argc, char** argv) {
  std::size_t steps = 1000000;
  std::string json_path, callgrind;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--steps" && i + 1 < argc) steps = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--callgrind" && i + 1 < argc) callgrind = argv[++i];
    else if (a == "--list") {
      for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t)
        std::printf("%s\n", nasmc_controller_type_name(static_cast<nasmc_controller_type>(t)));
      return 0;
    } else {
      std::fprintf(stderr,
                   "usage: step_cost [--steps N] [--json FILE] [--callgrind CONTROLLER] "
                   "[--list]\n");
      return 2;
    }
  }
  const std::vector<nasmc_input> inputs = record_inputs(20000);

  if (!callgrind.empty()) {
    // Only the steps: callgrind's count divided by N after subtracting a
    // run with a different N gives instructions per step.
    const nasmc_controller_type type = nasmc_controller_type_from_name(callgrind.c_str());
    if (type == NASMC_CONTROLLER_TYPE_COUNT) {
      std::fprintf(stderr, "unknown controller %s\n", callgrind.c_str());
      return 2;
    }
    const nasmc_settings s = settings_of(type);
    nasmc_controller c;
    nasmc_controller_init(&c, &s, nullptr);
    nasmc_output out;
    double sink = 0;
    for (std::size_t k = 0; k < steps; ++k) {
      nasmc_controller_step(&c, &inputs[k % inputs.size()], &out);
      sink += out.u[0];
    }
    g_sink = sink;
    return 0;
  }

  const double overhead = timer_overhead_ns();
  std::printf("timer overhead %.1f ns (subtracted)\n", overhead);
  std::printf("%-12s %10s %10s %10s %10s %12s\n", "controller", "median_ns", "p99_ns", "max_ns",
              "mean_ns", "p99/median");
  std::string json = "{\"steps\": " + std::to_string(steps) +
                     ", \"timer_overhead_ns\": " + std::to_string(overhead) +
                     ", \"controllers\": {";
  // Every subject runs in each of kRounds rounds, in turn, so that a burst
  // of load from the shared machine falls on all of them alike and the
  // ratios of medians stay meaningful.
  constexpr std::size_t kRounds = 20;
  const std::size_t eigen_steps = std::min<std::size_t>(steps, 200000);
  std::vector<nasmc_controller> ctl(NASMC_CONTROLLER_TYPE_COUNT);
  std::vector<std::vector<double>> samples(NASMC_CONTROLLER_TYPE_COUNT + 1);
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    const nasmc_settings s = settings_of(static_cast<nasmc_controller_type>(t));
    nasmc_controller_init(&ctl[t], &s, nullptr);
    samples[t].reserve(steps);
  }
  // The plain Eigen NA-SMC of the tests: dynamic-size matrices, same law.
  const nasmc_settings s_eigen = settings_of(NASMC_NASMC);
  nasmc_ref::NasmcReference ref(s_eigen, nasmc_ref::NasmcReference::initial_state(s_eigen));
  samples[NASMC_CONTROLLER_TYPE_COUNT].reserve(eigen_steps);
  nasmc_output out;
  for (std::size_t r = 0; r < kRounds; ++r) {
    const std::size_t n = steps / kRounds, first = r * n;
    for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t)
      time_steps(
          inputs, first, n, overhead,
          [&](const nasmc_input& in) {
            nasmc_controller_step(&ctl[t], &in, &out);
            g_sink = out.u[0];
          },
          &samples[t]);
    time_steps(
        inputs, r * (eigen_steps / kRounds), eigen_steps / kRounds, overhead,
        [&](const nasmc_input& in) { g_sink = ref.step(in).u[0]; },
        &samples[NASMC_CONTROLLER_TYPE_COUNT]);
  }
  Stats nasmc_stats{};
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    const auto type = static_cast<nasmc_controller_type>(t);
    const Stats st = summarize(samples[t]);
    if (type == NASMC_NASMC) nasmc_stats = st;
    std::printf("%-12s %10.1f %10.1f %10.1f %10.1f %12.2f\n", nasmc_controller_type_name(type),
                st.median_ns, st.p99_ns, st.max_ns, st.mean_ns, st.p99_ns / st.median_ns);
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "%s\"%s\": {\"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, "
                  "\"mean_ns\": %.1f}",
                  t ? ", " : "", nasmc_controller_type_name(type), st.median_ns, st.p99_ns,
                  st.max_ns, st.mean_ns);
    json += buf;
  }
  const Stats eg = summarize(samples[NASMC_CONTROLLER_TYPE_COUNT]);
  std::printf("%-12s %10.1f %10.1f %10.1f %10.1f %12.2f   (%zu steps)\n", "nasmc_eigen",
              eg.median_ns, eg.p99_ns, eg.max_ns, eg.mean_ns, eg.p99_ns / eg.median_ns,
              eigen_steps);
  const double ratio = eg.median_ns / nasmc_stats.median_ns;
  std::printf("Eigen / C median ratio: %.2f\n", ratio);
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "}, \"nasmc_eigen\": {\"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, "
                "\"mean_ns\": %.1f, \"steps\": %zu}, \"eigen_over_c_median\": %.3f}",
                eg.median_ns, eg.p99_ns, eg.max_ns, eg.mean_ns, eigen_steps, ratio);
  json += buf;
  if (!json_path.empty()) {
    FILE* f = std::fopen(json_path.c_str(), "w");
    if (!f) {
      std::perror(json_path.c_str());
      return 1;
    }
    std::fprintf(f, "%s\n", json.c_str());
    std::fclose(f);
  }
  return 0;
}
