// XmlRpc parameter values -> plain numbers and YAML, so that rosparam can
// feed the same settings table and trajectory parser as the YAML files.
#ifndef NASMC_NODE_PARAM_CONVERSION_HPP
#define NASMC_NODE_PARAM_CONVERSION_HPP

#include <string>
#include <vector>

#include <XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

namespace nasmc_node {

// A number or a (nested) list of numbers, flattened row by row. Throws
// std::invalid_argument naming `name` for anything else (a string, a map).
std::vector<double> xmlrpc_to_doubles(XmlRpc::XmlRpcValue value, const std::string& name);

// Any parameter tree as YAML (maps, lists, scalars).
YAML::Node xmlrpc_to_yaml(XmlRpc::XmlRpcValue value);

// One-line text of a parameter for the start-up log: "[0.2, 0.2]",
// "{size: 2, type: pentagon}", numbers with 10 significant digits.
std::string xmlrpc_to_text(XmlRpc::XmlRpcValue value);

// "0.2" for one number, "[0.2, 0.3]" for more; 10 significant digits.
std::string join_numbers(const std::vector<double>& values);

// "kinematic.gain" -> "kinematic/gain": the dotted YAML key as a rosparam
// name below the node's private namespace.
std::string setting_key_to_param(const std::string& key);

}  // namespace nasmc_node

#endif
