// Settings at the edges: zero or negative gains, a sample time of 0 or
// huge, NaN and inf in YAML, a g_hat that would start at zero or below
// g_min. Each is refused by nasmc_settings_validate, by
// nasmc_controller_init and by nasmc::load_controller_settings from a YAML
// file, and every refusal names the setting. Values just inside the limits
// are accepted, so the refusals are not a blanket "no".
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "nasmc/config.hpp"

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct EdgeCase {
  std::string name;
  std::function<void(nasmc_settings*)> edit;  // the same edit on the C struct
  std::string yaml;                           // ... and as a settings file
  std::string names;                          // the key the errors must name
};

std::vector<EdgeCase> refused_cases() {
  return {
      {"gain_zero", [](nasmc_settings* s) { s->kinematic.gain[0] = 0.0; },
       "kinematic: {gain: [0, 0.2]}", "kinematic.gain"},
      {"gain_negative", [](nasmc_settings* s) { s->kinematic.gain[1] = -0.2; },
       "kinematic: {gain: [0.2, -0.2]}", "kinematic.gain"},
      {"saturation_zero", [](nasmc_settings* s) { s->kinematic.saturation[0] = 0.0; },
       "kinematic: {saturation: 0}", "kinematic.saturation"},
      {"lambda_negative", [](nasmc_settings* s) { s->lambda[0] = -1.0; },
       "sliding: {lambda: [-1, 1]}", "sliding.lambda"},
      {"alpha_zero", [](nasmc_settings* s) { s->alpha[0] = s->alpha[1] = 0.0; },
       "sliding: {alpha: 0}", "sliding.alpha"},
      {"alpha_negative", [](nasmc_settings* s) { s->alpha[1] = -2.0; }, "sliding: {alpha: [2, -2]}",
       "sliding.alpha"},
      {"eta_negative", [](nasmc_settings* s) { s->eta[0] = -0.01; },
       "sliding: {eta: [-0.01, 0.01]}", "sliding.eta"},
      {"boundary_layer_negative", [](nasmc_settings* s) { s->boundary_layer[1] = -0.1; },
       "sliding: {boundary_layer: [0, -0.1]}", "sliding.boundary_layer"},
      {"gamma_f_negative", [](nasmc_settings* s) { s->gamma_f = -0.2; },
       "adaptation: {gamma_f: -0.2}", "adaptation.gamma_f"},
      {"gamma_g_negative", [](nasmc_settings* s) { s->gamma_g = -0.5; },
       "adaptation: {gamma_g: -0.5}", "adaptation.gamma_g"},
      {"gamma_delta_negative", [](nasmc_settings* s) { s->gamma_delta = -0.1; },
       "adaptation: {gamma_delta: -0.1}", "adaptation.gamma_delta"},
      {"bound_f_zero", [](nasmc_settings* s) { s->bound_f = 0.0; }, "projection: {bound_f: 0}",
       "projection.bound_f"},
      {"bound_delta_negative", [](nasmc_settings* s) { s->bound_delta = -1.0; },
       "projection: {bound_delta: -1}", "projection.bound_delta"},
      {"robust_max_zero", [](nasmc_settings* s) { s->robust_max[0] = 0.0; },
       "robust: {max: [0, 0.05]}", "robust.max"},
      {"robust_alpha0_negative", [](nasmc_settings* s) { s->robust_alpha0 = -0.001; },
       "robust: {alpha0: -0.001}", "robust.alpha0"},
      {"bound_f_subnormal_square", [](nasmc_settings* s) { s->bound_f = 1e-159; },
       "projection: {bound_f: 1.0e-159}", "projection.bound_f"},
      {"leakage_negative", [](nasmc_settings* s) { s->leakage = -1e-5; },
       "adaptation: {leakage: -1.0e-5}", "adaptation.leakage"},
      {"leakage_above_limit", [](nasmc_settings* s) { s->leakage = 0.5; },
       "adaptation: {leakage: 0.5}", "adaptation.leakage"},
      {"robust_gain_zero", [](nasmc_settings* s) { s->robust_gain = 0.0; }, "robust: {gain: 0}",
       "robust.gain"},
      {"robust_gain_above_one", [](nasmc_settings* s) { s->robust_gain = 1.5; },
       "robust: {gain: 1.5}", "robust.gain"},
      {"rls_forgetting_zero", [](nasmc_settings* s) { s->rls_forgetting = 0.0; },
       "adaptation: {rls_forgetting: 0}", "adaptation.rls_forgetting"},
      {"rls_forgetting_above_one", [](nasmc_settings* s) { s->rls_forgetting = 1.01; },
       "adaptation: {rls_forgetting: 1.01}", "adaptation.rls_forgetting"},
      {"rls_covariance_negative", [](nasmc_settings* s) { s->rls_initial_covariance = -1.0; },
       "adaptation: {rls_initial_covariance: -1}", "adaptation.rls_initial_covariance"},
      {"rls_trace_below_start", [](nasmc_settings* s) { s->rls_max_trace = 1.0; },
       "adaptation: {rls_max_trace: 1}", "adaptation.rls_max_trace"},
      {"max_speed_zero", [](nasmc_settings* s) { s->max_speed[0] = 0.0; },
       "limits: {max_speed: [0, 1.745]}", "limits.max_speed"},
      {"max_accel_negative", [](nasmc_settings* s) { s->max_accel[1] = -5.0; },
       "limits: {max_accel: [1, -5]}", "limits.max_accel"},
      {"pid_kp_negative", [](nasmc_settings* s) { s->pid_kp[0] = -1.0; }, "pid: {kp: [-1, 0.92]}",
       "pid.kp"},
      {"adaptive_k_zero", [](nasmc_settings* s) { s->adaptive_k[0] = 0.0; },
       "adaptive: {k: [0, 4]}", "adaptive.k"},
      {"rbf_width_zero", [](nasmc_settings* s) { s->rbf_f.width[2] = 0.0; },
       "rbf_f: {width: [2, 2, 0, 2, 2]}", "rbf_f.width"},
      {"rbf_scale_negative", [](nasmc_settings* s) { s->rbf_delta.scale[0] = -0.1; },
       "rbf_delta: {scale: [-0.1, 0.3, 0.1, 0.3, 0.75, 1.745, 0.75, 1.745]}", "rbf_delta.scale"},
      {"offset_zero", [](nasmc_settings* s) { s->a = 0.0; }, "control_point_offset: 0",
       "control_point_offset"},
      // The sample time.
      {"t0_zero", [](nasmc_settings* s) { s->t0 = 0.0; }, "sample_time: 0", "sample_time"},
      {"t0_negative", [](nasmc_settings* s) { s->t0 = -0.1; }, "sample_time: -0.1", "sample_time"},
      {"t0_too_small", [](nasmc_settings* s) { s->t0 = 5e-5; }, "sample_time: 5.0e-5",
       "sample_time"},
      {"t0_huge", [](nasmc_settings* s) { s->t0 = 1e6; }, "sample_time: 1.0e6", "sample_time"},
      {"t0_enormous", [](nasmc_settings* s) { s->t0 = 1e300; }, "sample_time: 1.0e300",
       "sample_time"},
      // A long T0 inside [1e-4, 10] s breaks lambda T0 <= 1 first: the
      // error names the product's other factor and says so.
      {"t0_long_for_lambda", [](nasmc_settings* s) { s->t0 = 5.0; }, "sample_time: 5",
       "sliding.lambda"},
      // g_hat must start inside [g_min, g_max] with g_min > 0.
      {"g_init_zero", [](nasmc_settings* s) { s->g_init[0] = s->g_init[1] = 0.0; },
       "adaptation: {g_init: 0}", "adaptation.g_init"},
      {"g_init_negative", [](nasmc_settings* s) { s->g_init[1] = -1.0; },
       "adaptation: {g_init: [1, -1]}", "adaptation.g_init"},
      {"g_init_below_g_min", [](nasmc_settings* s) { s->g_init[0] = 0.04; },
       "adaptation: {g_init: [0.04, 1]}", "adaptation.g_init"},
      {"g_init_above_g_max", [](nasmc_settings* s) { s->g_init[0] = 3.0; },
       "adaptation: {g_init: [3, 1]}", "adaptation.g_init"},
      {"g_min_zero",
       [](nasmc_settings* s) {
         s->g_min = 0.0;
         s->g_init[0] = s->g_init[1] = 0.0;
       },
       "projection: {g_min: 0}\nadaptation: {g_init: 0}", "g_min"},
      {"g_min_negative", [](nasmc_settings* s) { s->g_min = -0.1; }, "projection: {g_min: -0.1}",
       "projection.g_min"},
      // An empty [g_min, g_max] is reported as such, before g_init.
      {"g_max_below_g_min", [](nasmc_settings* s) { s->g_max = 0.05; }, "projection: {g_max: 0.05}",
       "projection.g_max"},
  };
}

// NaN and inf: the C struct refuses them in validate; in YAML the loader
// refuses them before validation, naming the key.
std::vector<EdgeCase> non_finite_cases() {
  std::string zeros;  // 39 of the 40 centre coordinates
  for (int i = 0; i < NASMC_NEURONS * NASMC_RBF_INPUTS - 1; ++i) zeros += "0, ";
  return {
      {"t0_nan", [](nasmc_settings* s) { s->t0 = kNaN; }, "sample_time: .nan", "sample_time"},
      {"t0_inf", [](nasmc_settings* s) { s->t0 = kInf; }, "sample_time: .inf", "sample_time"},
      {"alpha_nan", [](nasmc_settings* s) { s->alpha[0] = kNaN; }, "sliding: {alpha: [.nan, 2]}",
       "sliding.alpha"},
      {"gain_nan", [](nasmc_settings* s) { s->kinematic.gain[1] = kNaN; },
       "kinematic:\n  gain: [0.2, .NaN]", "kinematic.gain"},
      {"gamma_g_minus_inf", [](nasmc_settings* s) { s->gamma_g = -kInf; },
       "adaptation: {gamma_g: -.inf}", "adaptation.gamma_g"},
      {"bound_f_nan", [](nasmc_settings* s) { s->bound_f = kNaN; }, "projection: {bound_f: .nan}",
       "projection.bound_f"},
      {"g_init_nan", [](nasmc_settings* s) { s->g_init[0] = kNaN; },
       "adaptation: {g_init: [.nan, 1]}", "adaptation.g_init"},
      {"g_max_inf", [](nasmc_settings* s) { s->g_max = kInf; }, "projection: {g_max: .inf}",
       "projection.g_max"},
      {"rls_forgetting_nan", [](nasmc_settings* s) { s->rls_forgetting = kNaN; },
       "adaptation: {rls_forgetting: .nan}", "adaptation.rls_forgetting"},
      {"robust_gain_inf", [](nasmc_settings* s) { s->robust_gain = kInf; }, "robust: {gain: .inf}",
       "robust.gain"},
      {"rbf_centre_nan", [](nasmc_settings* s) { s->rbf_f.centre[4][7] = kNaN; },
       "rbf_f:\n  centres: [" + zeros + ".nan]", "rbf_f.centres"},
      {"oracle_theta_inf", [](nasmc_settings* s) { s->oracle_theta.theta[2] = kInf; },
       "oracle: {theta: [0.3, 0.28, .inf, 0.98, 0.004, 1.07]}", "oracle.theta"},
  };
}

// Values just inside the limits: accepted by every path.
std::vector<EdgeCase> accepted_cases() {
  return {
      {"gain_one", [](nasmc_settings* s) { s->kinematic.gain[0] = s->kinematic.gain[1] = 1.0; },
       "kinematic: {gain: 1}", ""},
      {"t0_smallest", [](nasmc_settings* s) { s->t0 = 1e-4; }, "sample_time: 1.0e-4", ""},
      {"alpha_t0_one", [](nasmc_settings* s) { s->alpha[0] = s->alpha[1] = 10.0; },
       "sliding: {alpha: 10}", ""},
      {"g_init_at_g_min", [](nasmc_settings* s) { s->g_init[0] = s->g_min; },
       "adaptation: {g_init: [0.1, 1]}", ""},
      {"gammas_zero", [](nasmc_settings* s) { s->gamma_f = s->gamma_g = s->gamma_delta = 0.0; },
       "adaptation: {gamma_f: 0, gamma_g: 0, gamma_delta: 0}", ""},
      {"eta_zero", [](nasmc_settings* s) { s->eta[0] = s->eta[1] = 0.0; }, "sliding: {eta: 0}", ""},
      {"rls_no_forgetting", [](nasmc_settings* s) { s->rls_forgetting = 1.0; },
       "adaptation: {rls_forgetting: 1}", ""},
      {"robust_gain_as_printed", [](nasmc_settings* s) { s->robust_gain = 1.0; },
       "robust: {gain: 1}", ""},
  };
}

class TempYaml {
 public:
  explicit TempYaml(const std::string& text) {
    char name[] = "/tmp/nasmc_edge_XXXXXX.yaml";
    const int fd = mkstemps(name, 5);
    EXPECT_GE(fd, 0);
    if (fd >= 0) ::close(fd);
    path_ = name;
    std::ofstream(path_) << text << "\n";
  }
  ~TempYaml() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The ConfigError text of loading `yaml`, or "" if it loaded.
std::string load_error(const std::string& path) {
  try {
    nasmc::load_controller_settings(path);
  } catch (const nasmc::ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_refused(const EdgeCase& c) {
  SCOPED_TRACE(c.name);
  nasmc_settings s;
  nasmc_settings_default(&s);
  c.edit(&s);
  nasmc_error_info info;
  EXPECT_EQ(nasmc_settings_validate(&s, &info), NASMC_ERR_INVALID_SETTING);
  EXPECT_EQ(info.code, NASMC_ERR_INVALID_SETTING);
  EXPECT_NE(std::string(info.message).find(c.names), std::string::npos)
      << "validate's message '" << info.message << "' does not name " << c.names;

  nasmc_controller ctl;
  nasmc_error_info init_info;
  EXPECT_EQ(nasmc_controller_init(&ctl, &s, &init_info), NASMC_ERR_INVALID_SETTING);
  EXPECT_STREQ(init_info.message, info.message);

  TempYaml file(c.yaml);
  const std::string err = load_error(file.path());
  EXPECT_NE(err, "") << "load_controller_settings accepted:\n" << c.yaml;
  EXPECT_NE(err.find(c.names), std::string::npos)
      << "ConfigError '" << err << "' does not name " << c.names;
  EXPECT_NE(err.find(file.path()), std::string::npos)
      << "ConfigError '" << err << "' does not name the file";
}

TEST(EdgeSettings, DefaultsAreAccepted) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  nasmc_error_info info;
  EXPECT_EQ(nasmc_settings_validate(&s, &info), NASMC_OK) << info.message;
  TempYaml file("{}");
  EXPECT_EQ(load_error(file.path()), "");
}

TEST(EdgeSettings, ZeroNegativeAndOutOfRangeSettingsAreRefusedByName) {
  for (const EdgeCase& c : refused_cases()) expect_refused(c);
}

TEST(EdgeSettings, NonFiniteSettingsAreRefusedByName) {
  for (const EdgeCase& c : non_finite_cases()) expect_refused(c);
}

TEST(EdgeSettings, ValuesJustInsideTheLimitsAreAccepted) {
  for (const EdgeCase& c : accepted_cases()) {
    SCOPED_TRACE(c.name);
    nasmc_settings s;
    nasmc_settings_default(&s);
    c.edit(&s);
    nasmc_error_info info;
    EXPECT_EQ(nasmc_settings_validate(&s, &info), NASMC_OK) << info.message;
    nasmc_controller ctl;
    EXPECT_EQ(nasmc_controller_init(&ctl, &s, &info), NASMC_OK) << info.message;
    TempYaml file(c.yaml);
    EXPECT_EQ(load_error(file.path()), "") << c.yaml;
  }
}

// A refused init leaves nothing half-done: the same controller object
// then accepts valid settings and steps with finite commands.
TEST(EdgeSettings, RefusedInitThenValidInitSteps) {
  nasmc_settings bad, good;
  nasmc_settings_default(&good);
  bad = good;
  bad.t0 = 0.0;
  nasmc_controller ctl;
  nasmc_error_info info;
  ASSERT_EQ(nasmc_controller_init(&ctl, &bad, &info), NASMC_ERR_INVALID_SETTING);
  ASSERT_EQ(nasmc_controller_init(&ctl, &good, &info), NASMC_OK) << info.message;
  nasmc_input in{};
  for (int i = 0; i < 3; ++i) in.ref[i][0] = good.a + 0.02 * i;
  nasmc_output out;
  nasmc_controller_step(&ctl, &in, &out);
  EXPECT_TRUE(std::isfinite(out.u[0]) && std::isfinite(out.u[1]));
  EXPECT_GT(out.u[0], 0.0);
  EXPECT_LE(out.u[0], good.max_accel[0] * good.t0 + 1e-12);
}

}  // namespace
