#include "gain_reconfigure.hpp"

#include "nasmc/config.hpp"
#include "param_conversion.hpp"

namespace nasmc_node {
namespace {

// One dynamic_reconfigure field <-> one channel of a controller setting.
struct GainField {
  const char* key;  // settings table key
  int channel;      // 0/1 for per-channel settings, -1 for scalars
  double nasmc::NasmcGainsConfig::*field;
};

const GainField kGainFields[] = {
    {"kinematic.gain", 0, &nasmc::NasmcGainsConfig::kinematic_gain_x},
    {"kinematic.gain", 1, &nasmc::NasmcGainsConfig::kinematic_gain_y},
    {"kinematic.saturation", 0, &nasmc::NasmcGainsConfig::kinematic_saturation_x},
    {"kinematic.saturation", 1, &nasmc::NasmcGainsConfig::kinematic_saturation_y},
    {"sliding.lambda", 0, &nasmc::NasmcGainsConfig::lambda_linear},
    {"sliding.lambda", 1, &nasmc::NasmcGainsConfig::lambda_angular},
    {"sliding.alpha", 0, &nasmc::NasmcGainsConfig::alpha_linear},
    {"sliding.alpha", 1, &nasmc::NasmcGainsConfig::alpha_angular},
    {"sliding.eta", 0, &nasmc::NasmcGainsConfig::eta_linear},
    {"sliding.eta", 1, &nasmc::NasmcGainsConfig::eta_angular},
    {"sliding.boundary_layer", 0, &nasmc::NasmcGainsConfig::boundary_layer_linear},
    {"sliding.boundary_layer", 1, &nasmc::NasmcGainsConfig::boundary_layer_angular},
    {"adaptation.gamma_f", -1, &nasmc::NasmcGainsConfig::gamma_f},
    {"adaptation.gamma_g", -1, &nasmc::NasmcGainsConfig::gamma_g},
    {"adaptation.gamma_delta", -1, &nasmc::NasmcGainsConfig::gamma_delta},
    {"robust.alpha0", -1, &nasmc::NasmcGainsConfig::robust_alpha0},
    {"robust.gain", -1, &nasmc::NasmcGainsConfig::robust_gain},
    {"adaptation.rls_forgetting", -1, &nasmc::NasmcGainsConfig::rls_forgetting},
    {"limits.max_speed", 0, &nasmc::NasmcGainsConfig::max_speed_linear},
    {"limits.max_speed", 1, &nasmc::NasmcGainsConfig::max_speed_angular},
    {"limits.max_accel", 0, &nasmc::NasmcGainsConfig::max_accel_linear},
    {"limits.max_accel", 1, &nasmc::NasmcGainsConfig::max_accel_angular},
};

bool known_setting(const std::string& key) {
  for (const auto& info : nasmc::controller_setting_keys())
    if (info.key == key) return true;
  return false;
}

}  // namespace

std::vector<std::string> unmatched_gain_keys() {
  std::vector<std::string> keys;
  for (const GainField& f : kGainFields)
    if (!known_setting(f.key)) keys.push_back(f.key);
  return keys;
}

void gains_from_settings(const nasmc_settings& s, nasmc::NasmcGainsConfig* config) {
  for (const GainField& f : kGainFields) {
    if (!known_setting(f.key)) continue;
    const std::vector<double> v = nasmc::get_controller_setting(s, f.key);
    const std::size_t i = f.channel < 0 ? 0 : static_cast<std::size_t>(f.channel);
    if (i < v.size()) config->*(f.field) = v[i];
  }
}

nasmc_settings settings_with_gains(const nasmc_settings& current,
                                   const nasmc::NasmcGainsConfig& config, std::string* changes) {
  nasmc_settings candidate = current;
  changes->clear();
  for (const GainField& f : kGainFields) {
    if (!known_setting(f.key)) continue;
    const double wanted = config.*(f.field);
    std::vector<double> v = nasmc::get_controller_setting(candidate, f.key);
    const std::size_t i = f.channel < 0 ? 0 : static_cast<std::size_t>(f.channel);
    if (i >= v.size() || v[i] == wanted) continue;
    v[i] = wanted;
    nasmc::set_controller_setting(&candidate, f.key, v);
    *changes += " " + std::string(f.key) +
                (f.channel < 0 ? "" : "[" + std::to_string(f.channel) + "]") + "=" +
                join_numbers({wanted});
  }
  if (!changes->empty()) nasmc::validate_or_throw(candidate, "dynamic_reconfigure");
  return candidate;
}

}  // namespace nasmc_node
