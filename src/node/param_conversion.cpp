#include "param_conversion.hpp"

#include <sstream>
#include <stdexcept>

namespace nasmc_node {
namespace {

void append_numbers(XmlRpc::XmlRpcValue& v, const std::string& name, std::vector<double>* out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeDouble: out->push_back(static_cast<double>(v)); return;
    case XmlRpc::XmlRpcValue::TypeInt: out->push_back(static_cast<int>(v)); return;
    case XmlRpc::XmlRpcValue::TypeBoolean:  // flags such as robust/enabled
      out->push_back(static_cast<bool>(v) ? 1.0 : 0.0);
      return;
    case XmlRpc::XmlRpcValue::TypeArray:
      for (int i = 0; i < v.size(); ++i) append_numbers(v[i], name, out);
      return;
    default:
      throw std::invalid_argument("parameter '" + name +
                                  "' must be a number, a boolean or a list of numbers");
  }
}

}  // namespace

std::vector<double> xmlrpc_to_doubles(XmlRpc::XmlRpcValue value, const std::string& name) {
  std::vector<double> out;
  append_numbers(value, name, &out);
  if (out.empty()) throw std::invalid_argument("parameter '" + name + "' is an empty list");
  return out;
}

YAML::Node xmlrpc_to_yaml(XmlRpc::XmlRpcValue value) {
  YAML::Node node;
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: node = static_cast<bool>(value); break;
    case XmlRpc::XmlRpcValue::TypeInt: node = static_cast<int>(value); break;
    case XmlRpc::XmlRpcValue::TypeDouble: node = static_cast<double>(value); break;
    case XmlRpc::XmlRpcValue::TypeString: node = static_cast<std::string>(value); break;
    case XmlRpc::XmlRpcValue::TypeArray:
      node = YAML::Node(YAML::NodeType::Sequence);
      for (int i = 0; i < value.size(); ++i) node.push_back(xmlrpc_to_yaml(value[i]));
      break;
    case XmlRpc::XmlRpcValue::TypeStruct:
      node = YAML::Node(YAML::NodeType::Map);
      for (auto it = value.begin(); it != value.end(); ++it)
        node[it->first] = xmlrpc_to_yaml(it->second);
      break;
    default: break;  // invalid/binary/date: left null, the parser reports the key
  }
  return node;
}

std::string xmlrpc_to_text(XmlRpc::XmlRpcValue value) {
  std::ostringstream out;
  out.precision(10);
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out << (static_cast<bool>(value) ? "true" : "false");
      break;
    case XmlRpc::XmlRpcValue::TypeInt: out << static_cast<int>(value); break;
    case XmlRpc::XmlRpcValue::TypeDouble: out << static_cast<double>(value); break;
    case XmlRpc::XmlRpcValue::TypeString:
      out << '\'' << static_cast<std::string>(value) << '\'';
      break;
    case XmlRpc::XmlRpcValue::TypeArray:
      out << '[';
      for (int i = 0; i < value.size(); ++i) out << (i ? ", " : "") << xmlrpc_to_text(value[i]);
      out << ']';
      break;
    case XmlRpc::XmlRpcValue::TypeStruct: {
      out << '{';
      bool first = true;
      for (auto it = value.begin(); it != value.end(); ++it) {
        out << (first ? "" : ", ") << it->first << ": " << xmlrpc_to_text(it->second);
        first = false;
      }
      out << '}';
      break;
    }
    default: out << "(unsupported type)";
  }
  return out.str();
}

std::string join_numbers(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(10);
  if (values.size() != 1) out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  if (values.size() != 1) out << ']';
  return out.str();
}

std::string setting_key_to_param(const std::string& key) {
  std::string name = key;
  for (char& c : name)
    if (c == '.') c = '/';
  return name;
}

}  // namespace nasmc_node
