// Controller settings by key: one table serves YAML files, rosparam and
// dynamic_reconfigure, so every source validates the same way.
#include <dlfcn.h>
#include <limits.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <sstream>

#include "nasmc/config.hpp"

namespace nasmc {
namespace {

enum class Kind { Real, Flag, Seed, Delay };

struct Entry {
  SettingInfo info;
  Kind kind;
  std::function<void*(nasmc_settings*)> field;
};

template <typename F>
Entry real(const std::string& key, int count, const std::string& unit, const std::string& help,
           F f) {
  return Entry{SettingInfo{key, count, unit, help}, Kind::Real,
               [f](nasmc_settings* s) -> void* { return f(s); }};
}

// th1..th6 of the velocity-input model of De La Cruz and Carelli (2008)
// and Martins et al. (2008), whose identified robots nasmc_robot_name lists.
const char kThetaUnits[] = "s, s, s m/rad^2, -, s/m, -";

// Sample time, control point, kinematic loop, limits, delay and governor.
std::vector<Entry> loop_entries() {
  return {
      real("sample_time", 1, "s", "T0 of eqs. (1)-(2)", [](nasmc_settings* s) { return &s->t0; }),
      real("design_sample_time", 1, "s",
           "the sample time of the per-sample settings; at another the core scales them",
           [](nasmc_settings* s) { return &s->design_sample_time; }),
      real("control_point_offset", 1, "m", "a: control point ahead of the axle",
           [](nasmc_settings* s) { return &s->a; }),
      real("kinematic.gain", 2, "-", "k_x, k_y of (3), per sample, (0, 1]",
           [](nasmc_settings* s) { return s->kinematic.gain; }),
      real("kinematic.saturation", 2, "m", "b_x, b_y of (3)",
           [](nasmc_settings* s) { return s->kinematic.saturation; }),
      real("kinematic.design_accel", 2, "m/s^2, rad/s^2",
           "accelerations the kinematic gains are for; lower limits scale them down",
           [](nasmc_settings* s) { return s->kinematic_design_accel; }),
      real("kinematic.design_gain", 1, "-",
           "speed-loop g = T0/theta1 the kinematic gains are for; a slower robot scales them down",
           [](nasmc_settings* s) { return &s->kinematic_design_gain; }),
      real("kinematic.preview_gain", 1, "-",
           "corner preview: (3) looks round(gain * velocity jump / step) samples further, step = "
           "min(accel limit T0, g (max_speed - |x|)); 0 = off",
           [](nasmc_settings* s) { return &s->kinematic_preview_gain; }),
      real("kinematic.swing_backoff", 1, "-",
           "swing guard: factor on the kinematic gains each time x_ref swings between its "
           "speed limits; 1 = off",
           [](nasmc_settings* s) { return &s->kinematic_swing_backoff; }),
      real("kinematic.swing_floor", 1, "-",
           "swing guard: the kinematic gains are never backed off below this share",
           [](nasmc_settings* s) { return &s->kinematic_swing_floor; }),
      real("limits.max_speed", 2, "m/s, rad/s", "command and x_ref limits",
           [](nasmc_settings* s) { return s->max_speed; }),
      real("limits.max_accel", 2, "m/s^2, rad/s^2", "command rate limits",
           [](nasmc_settings* s) { return s->max_accel; }),
      Entry{SettingInfo{"limits.detect", 1, "bool",
                        "lower max_accel in effect when the robot is seen slower"},
            Kind::Flag, [](nasmc_settings* s) -> void* { return &s->detect_limits; }},
      real("limits.detect_floor", 2, "m/s^2, rad/s^2",
           "the detector never lowers the limit below this (nor 0.185 max_accel)",
           [](nasmc_settings* s) { return s->detect_floor; }),
      Entry{SettingInfo{"delay_steps", 1, "samples", "command delay: auto (-1, estimated) or 0..4"},
            Kind::Delay, [](nasmc_settings* s) -> void* { return &s->delay_steps; }},
      Entry{SettingInfo{"governor.enabled", 1, "bool",
                        "slow the reference clock when the robot cannot keep up"},
            Kind::Flag, [](nasmc_settings* s) -> void* { return &s->governor_enabled; }},
      real("governor.min_rate", 1, "-", "slowest reference clock rate, [0.05, 1]",
           [](nasmc_settings* s) { return &s->governor_min_rate; }),
      real("governor.max_rate", 1, "-", "catch-up clock rate, [1, 4]",
           [](nasmc_settings* s) { return &s->governor_max_rate; }),
      real("governor.max_lag", 1, "s", "bound on the reference clock's lag",
           [](nasmc_settings* s) { return &s->governor_max_lag; }),
  };
}

// The sliding surface, the reaching law and the robust term.
std::vector<Entry> sliding_entries() {
  return {
      real("sliding.lambda", 2, "1/s", "lambda_i of (6)",
           [](nasmc_settings* s) { return s->lambda; }),
      real("sliding.alpha", 2, "1/s",
           "alpha_i of A in (11), alpha T0 <= 1 (the paper's |alpha| <= 1, relaxed)",
           [](nasmc_settings* s) { return s->alpha; }),
      real("sliding.alpha_near_gain", 2, "-", "alpha near S = 0 is this many times alpha; 1 = off",
           [](nasmc_settings* s) { return s->alpha_near_gain; }),
      real("sliding.alpha_near_width", 2, "m/s, rad/s",
           "|S| at which half of that extra reaching rate is left",
           [](nasmc_settings* s) { return s->alpha_near_width; }),
      real("sliding.far_g_floor", 2, "-",
           "far from S = 0 the command takes g_hat at least this (blended over far_width); 0 = off",
           [](nasmc_settings* s) { return s->far_g_floor; }),
      real("sliding.far_g_max_ratio", 2, "-",
           "that floor is at most this many times g_hat (0 or >= 1); 0 = no cap",
           [](nasmc_settings* s) { return s->far_g_max_ratio; }),
      real("sliding.far_width", 2, "m/s, rad/s", "|S| at which half of that floor is in effect",
           [](nasmc_settings* s) { return s->far_width; }),
      real("sliding.eta", 2, "m/s^2, rad/s^2", "eta_i of (11)",
           [](nasmc_settings* s) { return s->eta; }),
      real("sliding.boundary_layer", 2, "m/s, rad/s", "0: sign(S); > 0: S/phi saturated",
           [](nasmc_settings* s) { return s->boundary_layer; }),
      Entry{SettingInfo{"robust.enabled", 1, "bool", "u_Delta of (46) on/off"}, Kind::Flag,
            [](nasmc_settings* s) -> void* { return &s->robust_enabled; }},
      real("robust.alpha0", 1, "m/s", "alpha_0 of (41)",
           [](nasmc_settings* s) { return &s->robust_alpha0; }),
      real("robust.gain", 1, "-", "kappa_Delta: Delta of (46) scaled by it, (0, 1]",
           [](nasmc_settings* s) { return &s->robust_gain; }),
      real("robust.max", 2, "m/s, rad/s", "cap on Delta_i",
           [](nasmc_settings* s) { return s->robust_max; }),
  };
}

// The learning laws and the projection set.
std::vector<Entry> adaptation_entries() {
  return {
      real("adaptation.gamma_f", 1, "-", "gamma_1 of (28)",
           [](nasmc_settings* s) { return &s->gamma_f; }),
      real("adaptation.gamma_g", 1, "(m/s)^-2", "gamma_2 of (29)",
           [](nasmc_settings* s) { return &s->gamma_g; }),
      real("adaptation.gamma_delta", 1, "-", "gamma_3 of (30)",
           [](nasmc_settings* s) { return &s->gamma_delta; }),
      real("adaptation.g_init", 2, "-", "g_hat at start",
           [](nasmc_settings* s) { return s->g_init; }),
      real("adaptation.rls_forgetting", 1, "-", "forgetting factor mu of the least squares law",
           [](nasmc_settings* s) { return &s->rls_forgetting; }),
      real("adaptation.rls_initial_covariance", 1, "-", "P(0) = p0 I",
           [](nasmc_settings* s) { return &s->rls_initial_covariance; }),
      real("adaptation.rls_max_trace", 1, "-", "cap on trace(P)",
           [](nasmc_settings* s) { return &s->rls_max_trace; }),
      real("adaptation.rls_change_threshold", 2, "-",
           "a priori error above this many running spreads widens P along q; 0 = off",
           [](nasmc_settings* s) { return s->rls_change_threshold; }),
      real("adaptation.rls_change_covariance", 1, "-", "q^T P q after that widening",
           [](nasmc_settings* s) { return &s->rls_change_covariance; }),
      real("adaptation.rls_change_max_delay", 1, "samples",
           "no widening while an estimated delay is longer (a configured one is trusted)",
           [](nasmc_settings* s) { return &s->rls_change_max_delay; }),
      real("adaptation.leakage", 1, "-", "sigma: W_f, W_delta shrink by 1 - sigma per update",
           [](nasmc_settings* s) { return &s->leakage; }),
      real("adaptation.weight_init_std", 1, "m/s", "std of the random W_f, W_delta",
           [](nasmc_settings* s) { return &s->weight_init_std; }),
      Entry{SettingInfo{"adaptation.seed", 1, "-", "seed of the initial weights"}, Kind::Seed,
            [](nasmc_settings* s) -> void* { return &s->seed; }},
      real("projection.bound_f", 1, "m/s", "sigma_f: ||W_fi|| bound",
           [](nasmc_settings* s) { return &s->bound_f; }),
      real("projection.bound_delta", 1, "m/s", "sigma_delta: ||W_deltai|| bound",
           [](nasmc_settings* s) { return &s->bound_delta; }),
      real("projection.g_min", 1, "-", "lower bound of g_hat_i",
           [](nasmc_settings* s) { return &s->g_min; }),
      real("projection.g_max", 1, "-", "upper bound of g_hat_i",
           [](nasmc_settings* s) { return &s->g_max; }),
  };
}

// The two RBF layers.
std::vector<Entry> network_entries() {
  return {
      real("rbf_f.scale", NASMC_RBF_INPUTS, "input units", "range of each x_bar input",
           [](nasmc_settings* s) { return s->rbf_f.scale; }),
      real("rbf_f.centres", NASMC_NEURONS * NASMC_RBF_INPUTS, "scaled",
           "c_j of phi, one row of 8 per neuron",
           [](nasmc_settings* s) { return &s->rbf_f.centre[0][0]; }),
      real("rbf_f.width", NASMC_NEURONS, "scaled", "sigma_j of phi",
           [](nasmc_settings* s) { return s->rbf_f.width; }),
      real("rbf_delta.scale", NASMC_RBF_INPUTS, "input units", "range of each S_bar input",
           [](nasmc_settings* s) { return s->rbf_delta.scale; }),
      real("rbf_delta.centres", NASMC_NEURONS * NASMC_RBF_INPUTS, "scaled",
           "c_j of psi, one row of 8 per neuron",
           [](nasmc_settings* s) { return &s->rbf_delta.centre[0][0]; }),
      real("rbf_delta.width", NASMC_NEURONS, "scaled", "sigma_j of psi",
           [](nasmc_settings* s) { return s->rbf_delta.width; }),
  };
}

// The peers: PID, SMC's nominal robot, the oracle, adaptive compensation.
std::vector<Entry> peer_entries() {
  return {
      real("pid.kp", 2, "-", "proportional gains", [](nasmc_settings* s) { return s->pid_kp; }),
      real("pid.ki", 2, "1/s", "integral gains", [](nasmc_settings* s) { return s->pid_ki; }),
      real("pid.kd", 2, "s", "derivative gains", [](nasmc_settings* s) { return s->pid_kd; }),
      real("nominal.theta", 6, kThetaUnits, "the nominal robot's theta (smc's f and g)",
           [](nasmc_settings* s) { return s->nominal_theta.theta; }),
      real("oracle.theta", 6, kThetaUnits, "the true robot's theta",
           [](nasmc_settings* s) { return s->oracle_theta.theta; }),
      real("adaptive.theta_init", 6, kThetaUnits, "theta_hat at start",
           [](nasmc_settings* s) { return s->adaptive_theta_init.theta; }),
      real("adaptive.k", 2, "1/s", "K of sigma", [](nasmc_settings* s) { return s->adaptive_k; }),
      real("adaptive.gamma", 6, "-", "Gamma_a diagonal",
           [](nasmc_settings* s) { return s->adaptive_gamma; }),
      real("adaptive.leak", 6, "-", "L diagonal (sigma-modification)",
           [](nasmc_settings* s) { return s->adaptive_leak; }),
  };
}

const std::vector<Entry>& table() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> all;
    for (auto part :
         {loop_entries, sliding_entries, adaptation_entries, network_entries, peer_entries}) {
      std::vector<Entry> entries = part();
      all.insert(all.end(), entries.begin(), entries.end());
    }
    return all;
  }();
  return entries;
}

const Entry* find(const std::string& key) {
  for (const Entry& e : table())
    if (e.info.key == key) return &e;
  return nullptr;
}

const std::vector<std::string>& word_keys() {
  static const std::vector<std::string> keys = {
      "controller",    "adaptation.f_structure", "adaptation.signal", "adaptation.law",
      "nominal.robot", "oracle.robot",           "adaptive.robot"};
  return keys;
}

// A section such as "sliding" or "rbf_f": the prefix of some key.
bool is_section(const std::string& name) {
  const std::string prefix = name + ".";
  for (const Entry& e : table())
    if (e.info.key.compare(0, prefix.size(), prefix) == 0) return true;
  for (const auto& k : word_keys())
    if (k.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

bool is_word_key(const std::string& key) {
  for (const auto& k : word_keys())
    if (k == key) return true;
  return false;
}

// "a, b, c": the names of codes 0 .. count-1.
template <typename Code>
std::string listed_names(int count, const char* (*name_of)(Code)) {
  std::string names;
  for (int i = 0; i < count; ++i) {
    if (i) names += ", ";
    names += name_of(static_cast<Code>(i));
  }
  return names;
}

std::string controller_names() {
  return listed_names(NASMC_CONTROLLER_TYPE_COUNT, nasmc_controller_type_name);
}

std::string robot_names() { return listed_names(NASMC_ROBOT_COUNT, nasmc_robot_name); }

const nasmc_theta* robot_by_name(const std::string& name) {
  for (int i = 0; i < NASMC_ROBOT_COUNT; ++i)
    if (name == nasmc_robot_name(static_cast<nasmc_robot_id>(i)))
      return nasmc_robot_theta(static_cast<nasmc_robot_id>(i));
  return nullptr;
}

// Flattens a scalar, a sequence or a sequence of sequences into numbers.
// Depth is capped: no setting nests deeper than rows of a matrix, and YAML
// aliases can build a node that contains itself.
void flatten(const YAML::Node& node, const std::string& key, const std::string& where,
             std::vector<double>* out, int depth = 0) {
  if (depth > 2) throw ConfigError(where + ": '" + key + "' nests lists deeper than a matrix");
  if (node.IsScalar()) {
    double v;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where + ": '" + key + "' must be a number, got '" + node.Scalar() + "'");
    }
    out->push_back(v);
  } else if (node.IsSequence()) {
    for (const auto& item : node) flatten(item, key, where, out, depth + 1);
  } else {
    throw ConfigError(where + ": '" + key + "' must be a number or a list of numbers");
  }
}

}  // namespace

const nasmc_theta* theta_by_robot_name(const std::string& name) { return robot_by_name(name); }

std::string yaml_word(const YAML::Node& node, const std::string& key, const std::string& where) {
  if (!node || !node.IsScalar())
    throw ConfigError(where + ": '" + key + "' must be a single word or number");
  return node.Scalar();
}

std::vector<double> yaml_numbers(const YAML::Node& node, const std::string& key,
                                 const std::string& where) {
  std::vector<double> values;
  flatten(node, key, where, &values);
  for (double v : values)
    if (!std::isfinite(v)) throw ConfigError(where + ": '" + key + "' must be finite");
  return values;
}

const std::vector<SettingInfo>& controller_setting_keys() {
  static const std::vector<SettingInfo> keys = [] {
    std::vector<SettingInfo> k;
    for (const Entry& e : table()) k.push_back(e.info);
    return k;
  }();
  return keys;
}

void set_controller_setting(nasmc_settings* s, const std::string& key,
                            const std::vector<double>& values) {
  const Entry* e = find(key);
  if (!e) throw ConfigError("unknown controller setting '" + key + "'");
  const int n = e->info.count;
  if (!(static_cast<int>(values.size()) == n || (values.size() == 1 && n > 1))) {
    std::ostringstream msg;
    msg << "'" << key << "' takes " << n << " number" << (n > 1 ? "s" : "")
        << (n > 1 ? " (or one for all)" : "") << ", got " << values.size();
    throw ConfigError(msg.str());
  }
  for (double v : values)
    if (!std::isfinite(v)) throw ConfigError("'" + key + "' must be finite (got a NaN or inf)");
  void* field = e->field(s);
  switch (e->kind) {
    case Kind::Real: {
      double* d = static_cast<double*>(field);
      for (int i = 0; i < n; ++i) d[i] = values.size() == 1 ? values[0] : values[i];
      break;
    }
    case Kind::Flag:
      if (values[0] != 0.0 && values[0] != 1.0)
        throw ConfigError("'" + key + "' must be true/false or 0/1");
      *static_cast<int*>(field) = values[0] != 0.0;
      break;
    case Kind::Delay:
      if (values[0] != std::floor(values[0]) || values[0] < NASMC_DELAY_AUTO ||
          values[0] > NASMC_MAX_DELAY_STEPS)
        throw ConfigError("'" + key + "' must be auto (or -1) or a whole number in [0, " +
                          std::to_string(NASMC_MAX_DELAY_STEPS) + "]");
      *static_cast<int*>(field) = static_cast<int>(values[0]);
      break;
    case Kind::Seed:
      if (values[0] < 0.0 || values[0] != std::floor(values[0]) || values[0] > 9.0e15)
        throw ConfigError("'" + key + "' must be a non-negative whole number");
      *static_cast<uint64_t*>(field) = static_cast<uint64_t>(values[0]);
      break;
  }
}

std::vector<double> get_controller_setting(const nasmc_settings& s, const std::string& key) {
  const Entry* e = find(key);
  if (!e) throw ConfigError("unknown controller setting '" + key + "'");
  nasmc_settings copy = s;
  void* field = e->field(&copy);
  std::vector<double> values;
  switch (e->kind) {
    case Kind::Real:
      values.assign(static_cast<double*>(field), static_cast<double*>(field) + e->info.count);
      break;
    case Kind::Flag:
    case Kind::Delay: values.push_back(*static_cast<int*>(field)); break;
    case Kind::Seed: values.push_back(static_cast<double>(*static_cast<uint64_t*>(field))); break;
  }
  return values;
}

void set_controller_word(nasmc_settings* s, const std::string& key, const std::string& value) {
  if (key == "controller") {
    const nasmc_controller_type t = nasmc_controller_type_from_name(value.c_str());
    if (t == NASMC_CONTROLLER_TYPE_COUNT)
      throw ConfigError("'controller' must be one of " + controller_names() + " (got '" + value +
                        "')");
    s->type = t;
  } else if (key == "adaptation.f_structure") {
    if (value == "increment") s->f_structure = NASMC_F_INCREMENT;
    else if (value == "plain") s->f_structure = NASMC_F_PLAIN;
    else if (value == "relative") s->f_structure = NASMC_F_RELATIVE;
    else
      throw ConfigError("'adaptation.f_structure' must be increment, plain or relative (got '" +
                        value + "')");
  } else if (key == "adaptation.signal") {
    if (value == "surface") s->adaptation_signal = NASMC_ADAPT_SURFACE;
    else if (value == "prediction") s->adaptation_signal = NASMC_ADAPT_PREDICTION;
    else
      throw ConfigError("'adaptation.signal' must be surface or prediction (got '" + value + "')");
  } else if (key == "adaptation.law") {
    if (value == "rls") s->adaptation_law = NASMC_LAW_RLS;
    else if (value == "gradient") s->adaptation_law = NASMC_LAW_GRADIENT;
    else throw ConfigError("'adaptation.law' must be rls or gradient (got '" + value + "')");
  } else if (key == "nominal.robot" || key == "oracle.robot" || key == "adaptive.robot") {
    const nasmc_theta* th = robot_by_name(value);
    if (!th)
      throw ConfigError("'" + key + "' must be one of " + robot_names() + " (got '" + value + "')");
    if (key == "nominal.robot") s->nominal_theta = *th;
    else if (key == "oracle.robot") s->oracle_theta = *th;
    else s->adaptive_theta_init = *th;
  } else {
    throw ConfigError("unknown controller setting '" + key + "'");
  }
}

static void apply_node(const YAML::Node& node, const std::string& prefix, nasmc_settings* s,
                       const std::string& where) {
  if (!node.IsMap())
    throw ConfigError(where + ": '" + (prefix.empty() ? "controller settings" : prefix) +
                      "' must be a mapping");
  for (const auto& kv : node) {
    const std::string name =
        yaml_word(kv.first, prefix.empty() ? "a key" : "a key under " + prefix, where);
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const YAML::Node& value = kv.second;
    try {
      if (is_word_key(key)) {
        if (!value.IsScalar()) throw ConfigError("'" + key + "' must be a word");
        set_controller_word(s, key, value.Scalar());
      } else if (find(key)) {
        const Kind kind = find(key)->kind;
        if (kind == Kind::Flag && value.IsScalar() &&
            (value.Scalar() == "true" || value.Scalar() == "false")) {
          set_controller_setting(s, key, {value.Scalar() == "true" ? 1.0 : 0.0});
        } else if (kind == Kind::Delay && value.IsScalar() && value.Scalar() == "auto") {
          set_controller_setting(s, key, {static_cast<double>(NASMC_DELAY_AUTO)});
        } else {
          set_controller_setting(s, key, yaml_numbers(value, key, where));
        }
      } else if (value.IsMap() && is_section(key)) {
        apply_node(value, key, s, where);
      } else {
        throw ConfigError("unknown controller setting '" + key + "'");
      }
    } catch (const ConfigError& e) {
      const std::string text = e.what();
      if (text.compare(0, where.size(), where) == 0) throw;
      throw ConfigError(where + ": " + text);
    }
  }
}

void apply_controller_yaml(const YAML::Node& node, nasmc_settings* s, const std::string& where) {
  if (!node || node.IsNull()) return;
  apply_node(node, "", s, where);
}

void validate_or_throw(const nasmc_settings& s, const std::string& where) {
  nasmc_error_info info;
  if (nasmc_settings_validate(&s, &info) != NASMC_OK)
    throw ConfigError(where + ": " + info.message);
}

nasmc_settings load_controller_settings(const std::string& path) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  try {
    apply_controller_yaml(root, &s, path);
  } catch (const YAML::Exception& e) {  // a shape the checks above missed
    throw ConfigError(path + ": " + e.what());
  }
  validate_or_throw(s, path);
  return s;
}

namespace {

// The config folder of an installed package: found from where this library
// was loaded (<prefix>/lib -> <prefix>/share/nasmc/config), so that an
// install space, moved or not, uses its own copy. Empty in the devel space,
// which has no such folder.
std::string installed_config_dir() {
#ifdef NASMC_CONFIG_FROM_LIB_DIR
  static const char in_this_library = 0;
  Dl_info info;
  if (dladdr(&in_this_library, &info) == 0 || !info.dli_fname) return "";
  const std::string library = info.dli_fname;
  const std::string::size_type slash = library.rfind('/');
  if (slash == std::string::npos) return "";
  const std::string dir = library.substr(0, slash + 1) + NASMC_CONFIG_FROM_LIB_DIR;
  char canonical[PATH_MAX];
  struct stat st;
  if (realpath(dir.c_str(), canonical) != nullptr &&
      stat((std::string(canonical) + "/nasmc.yaml").c_str(), &st) == 0 && S_ISREG(st.st_mode))
    return canonical;
#endif
  return "";
}

}  // namespace

std::string default_config_dir() {
  const char* env = std::getenv("NASMC_CONFIG_DIR");
  if (env && *env) return env;
  const std::string installed = installed_config_dir();
  if (!installed.empty()) return installed;
  return NASMC_CONFIG_DIR;
}

}  // namespace nasmc
