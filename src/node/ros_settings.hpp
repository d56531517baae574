// Controller settings from the node's private parameters, through the same
// key table as config/nasmc.yaml (nasmc::controller_setting_keys()).
#ifndef NASMC_NODE_ROS_SETTINGS_HPP
#define NASMC_NODE_ROS_SETTINGS_HPP

#include <string>
#include <utility>
#include <vector>

#include <ros/node_handle.h>

#include "nasmc/config.hpp"
#include "param_conversion.hpp"

namespace nasmc_node {

// (parameter name, value as text), in table order, for the start-up log.
using ParamLog = std::vector<std::pair<std::string, std::string>>;

// Defaults, then the node's private parameter tree read as one YAML mapping
// (nasmc::apply_controller_yaml, the same reader as config/nasmc.yaml), then
// validation. The top-level names in node_keys are the node's own and are
// skipped; anything else must be a controller setting, so a misspelt
// parameter is an error rather than silently ignored. Throws
// nasmc::ConfigError naming the parameter.
nasmc_settings settings_from_params(const ros::NodeHandle& pnh,
                                    const std::vector<std::string>& node_keys, ParamLog* log);

// ~trajectory (a mapping as in a scenario's `trajectory:`), or the core's
// default pentagon when absent. Throws nasmc::ConfigError.
nasmc_trajectory trajectory_from_params(const ros::NodeHandle& pnh, ParamLog* log);

}  // namespace nasmc_node

#endif
