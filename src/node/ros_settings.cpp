#include "ros_settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "param_conversion.hpp"

namespace nasmc_node {

namespace {

bool is_number(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

// Word settings as given ("controller: nasmc"); numbers are logged from the
// settings in effect instead.
void log_words(const YAML::Node& node, const std::string& prefix, ParamLog* log) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string name = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) log_words(kv.second, name + "/", log);
    else if (kv.second.IsScalar() && !is_number(kv.second.Scalar()))
      log->emplace_back(name, kv.second.Scalar());
  }
}

}  // namespace

nasmc_settings settings_from_params(const ros::NodeHandle& pnh,
                                    const std::vector<std::string>& node_keys, ParamLog* log) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  const std::string where = "parameters of " + pnh.getNamespace();

  XmlRpc::XmlRpcValue tree;
  if (pnh.getParam(pnh.getNamespace(), tree) && tree.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    YAML::Node settings(YAML::NodeType::Map);
    for (auto it = tree.begin(); it != tree.end(); ++it) {
      if (std::find(node_keys.begin(), node_keys.end(), it->first) != node_keys.end()) {
        if (log) log->emplace_back(it->first, xmlrpc_to_text(it->second));
        continue;
      }
      settings[it->first] = xmlrpc_to_yaml(it->second);
    }
    nasmc::apply_controller_yaml(settings, &s, where);
    if (log) log_words(settings, "", log);
  }
  nasmc::validate_or_throw(s, where);

  if (log) {
    for (const nasmc::SettingInfo& info : nasmc::controller_setting_keys())
      log->emplace_back(
          setting_key_to_param(info.key) + (info.unit.empty() ? "" : " [" + info.unit + "]"),
          join_numbers(nasmc::get_controller_setting(s, info.key)));
  }
  return s;
}

nasmc_trajectory trajectory_from_params(const ros::NodeHandle& pnh, ParamLog* log) {
  nasmc_trajectory t;
  nasmc_trajectory_default(&t);
  XmlRpc::XmlRpcValue raw;
  if (pnh.getParam("trajectory", raw)) {
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw nasmc::ConfigError(
          "~trajectory must be a mapping (type: ..., "
          "size: ..., speed: ...)");
    t = nasmc::parse_trajectory(xmlrpc_to_yaml(raw), pnh.getNamespace() + "/trajectory");
  }
  char message[NASMC_ERROR_MESSAGE_LEN];
  if (nasmc_trajectory_validate(&t, message, sizeof message) != 0)
    throw nasmc::ConfigError("~trajectory: " + std::string(message));
  if (log) {
    log->emplace_back("trajectory/type", nasmc_trajectory_type_name(t.type));
    log->emplace_back("trajectory/size [m]", join_numbers({t.size}));
    log->emplace_back("trajectory/radius [m]", join_numbers({t.radius}));
    log->emplace_back("trajectory/speed [m/s]", join_numbers({t.speed}));
    log->emplace_back("trajectory/period [s]", join_numbers({t.period}));
    log->emplace_back("trajectory/center [m]", join_numbers({t.center[0], t.center[1]}));
    log->emplace_back("trajectory/start [m]", join_numbers({t.start[0], t.start[1]}));
    log->emplace_back("trajectory/heading [rad]", join_numbers({t.heading}));
    log->emplace_back("trajectory/corner_accel [m/s^2]",
                      t.corner_accel > 0.0 ? join_numbers({t.corner_accel}) : "0 (sharp corners)");
    if (t.type == NASMC_TRAJ_IDENTIFICATION) {
      log->emplace_back("trajectory/accel [m/s^2]", join_numbers({t.accel}));
      log->emplace_back("trajectory/turn_rate [rad/s]", join_numbers({t.turn_rate}));
      log->emplace_back("trajectory/turn_accel [rad/s^2]", join_numbers({t.turn_accel}));
    }
  }
  return t;
}

}  // namespace nasmc_node
