// libFuzzer harness: arbitrary text through nasmc_node::parse_weights.
// The parser promises a WeightsError for every bad file; any other
// exception, or a crash, is a failure. An accepted file must hold finite
// numbers and survive a format_weights -> parse_weights round trip bit for
// bit. parse_weights knows no settings, so the projection bounds are
// checked where the node checks them (ControllerNode::load_initial_weights,
// repeated below); weights that pass go into a default NA-SMC controller
// for 200 steps, which must keep its commands and weights in their limits.
//
// Every input is parsed twice: as it is, and with its checksum line
// rewritten to match its body, so that mutations get past the FNV-1a check
// into the line parser.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_common.h"
#include "weights_file.hpp"

namespace {

using nasmc_node::Weights;
using nasmc_node::WeightsError;

[[noreturn]] void escaped(const char* where, const std::exception* e) {
  std::fprintf(stderr, "%s let an exception other than WeightsError out: %s: %s\n", where,
               e ? typeid(*e).name() : "(not a std::exception)", e ? e->what() : "");
  __builtin_trap();
}

bool parse(const std::string& text, const char* where, Weights* w) {
  try {
    *w = nasmc_node::parse_weights(text, "fuzz input");
    return true;
  } catch (const WeightsError& e) {
    FZ_CHECK(e.what()[0] != '\0', "%s threw an empty WeightsError", where);
    return false;
  } catch (const std::exception& e) {
    escaped(where, &e);
  } catch (...) {
    escaped(where, nullptr);
  }
}

// The same text with a checksum line that matches its body.
std::string resigned(const std::string& text) {
  const std::size_t tag = text.rfind("\nfnv1a64 ");
  std::string body = tag == std::string::npos ? text : text.substr(0, tag + 1);
  if (body.empty() || body.back() != '\n') body += '\n';
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx",
                static_cast<unsigned long long>(nasmc_node::fnv1a64(body)));
  return body + "fnv1a64 " + sum + "\n";
}

const double* flat(const Weights& w, int* n) {
  *n = static_cast<int>(sizeof w / sizeof(double));
  return &w.w_f[0][0];
}

// What ControllerNode::load_initial_weights refuses after a good parse.
bool within_settings(const nasmc_settings& s, const Weights& w) {
  for (int i = 0; i < 2; ++i)
    if (w.w_g[i] < nasmc_settings_g_min(&s) || w.w_g[i] > s.g_max) return false;
  const double bounds[2] = {s.bound_f, s.bound_delta};
  for (int m = 0; m < 2; ++m)
    for (int i = 0; i < 2; ++i) {
      const double* row = m == 0 ? w.w_f[i] : w.w_delta[i];
      double norm2 = 0;
      for (int j = 0; j < NASMC_NEURONS; ++j) norm2 += row[j] * row[j];
      if (std::sqrt(norm2) > bounds[m] * (1 + 1e-12)) return false;
    }
  return true;
}

void check_accepted(const Weights& w, const char* where) {
  int n;
  const double* v = flat(w, &n);
  static_assert(sizeof(Weights) == (4 * NASMC_NEURONS + 2) * sizeof(double),
                "Weights holds doubles only");
  for (int i = 0; i < n; ++i)
    FZ_CHECK(std::isfinite(v[i]), "%s: accepted value %d = %g", where, i, v[i]);

  const std::string text = nasmc_node::format_weights(w);
  Weights back;
  FZ_CHECK(parse(text, "round trip", &back), "%s: format_weights output refused:\n%s", where,
           text.c_str());
  const double* b = flat(back, &n);
  for (int i = 0; i < n; ++i)
    FZ_CHECK(std::memcmp(&v[i], &b[i], sizeof(double)) == 0,
             "%s: value %d %.17g came back as %.17g", where, i, v[i], b[i]);
  FZ_CHECK(nasmc_node::format_weights(back) == text,
           "%s: format_weights is not stable over a round trip", where);

  nasmc_settings settings;
  nasmc_settings_default(&settings);
  static nasmc_controller c;
  nasmc_error_info info;
  FZ_CHECK(nasmc_controller_init(&c, &settings, &info) == NASMC_OK, "default settings refused: %s",
           info.message);
  if (!within_settings(c.settings, w)) return;  // the node refuses these
  nasmc_node::apply_weights(w, &c.state);
  fz_check_weights(&c);
  fz_monitor m;
  std::memset(&m, 0, sizeof m);
  fz_check_recovery(&c, &m);  // 200 clean steps, every command checked
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Weights w;
  if (parse(text, "parse_weights", &w)) check_accepted(w, "as given");
  const std::string fixed = resigned(text);
  if (fixed != text && parse(fixed, "parse_weights (resigned)", &w)) check_accepted(w, "resigned");
  return 0;
}
