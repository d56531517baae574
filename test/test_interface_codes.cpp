// The codes the core defines (controller types, status bits, the NA-SMC's
// forms) as msg/ControllerState.msg and lcmtypes/telemetry_t.lcm declare
// them: same names, same values, none missing and none extra.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "nasmc/controller.h"

namespace {

using Constants = std::map<std::string, long long>;

std::string read(const std::string& relative) {
  std::ifstream in(std::string(NASMC_SOURCE_DIR) + "/" + relative);
  EXPECT_TRUE(in.good()) << relative;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string strip_comments(const std::string& text, const std::string& marker) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.find(marker)) + "\n";
  return out;
}

// "uint32 STATUS_X = 1" lines of a ROS message.
Constants msg_constants(const std::string& text) {
  Constants c;
  const std::regex line(R"(^\s*u?int\d+\s+([A-Z_0-9]+)\s*=\s*(\d+)\s*$)");
  std::istringstream in(strip_comments(text, "#"));
  std::string l;
  std::smatch m;
  while (std::getline(in, l))
    if (std::regex_match(l, m, line)) c[m[1]] = std::stoll(m[2]);
  return c;
}

// "const int8_t A = 0, B = 1;" declarations of an LCM type.
Constants lcm_constants(const std::string& text) {
  Constants c;
  const std::string body = strip_comments(text, "//");
  const std::regex declaration(R"(const\s+\w+\s+([^;]*);)");
  const std::regex item(R"(([A-Z_0-9]+)\s*=\s*(\d+))");
  for (std::sregex_iterator d(body.begin(), body.end(), declaration), end; d != end; ++d) {
    const std::string items = (*d)[1];
    for (std::sregex_iterator i(items.begin(), items.end(), item); i != end; ++i)
      c[(*i)[1]] = std::stoll((*i)[2]);
  }
  return c;
}

Constants with_prefix(const Constants& all, const std::string& prefix) {
  Constants c;
  for (const auto& kv : all)
    if (kv.first.compare(0, prefix.size(), prefix) == 0) c.insert(kv);
  return c;
}

std::string upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

// The status bits as the core names them, with their enumerators.
Constants core_status_bits() {
  Constants c;
  for (int i = 0; i < NASMC_STATUS_BIT_COUNT; ++i)
    c["STATUS_" + upper(nasmc_status_bit_name(i))] = 1LL << i;
  return c;
}

TEST(InterfaceCodes, StatusEnumeratorsMatchTheirNames) {
  const std::map<std::string, unsigned> enumerators = {
      {"STATUS_INPUT_REJECTED", NASMC_STATUS_INPUT_REJECTED},
      {"STATUS_SPEED_LIMITED", NASMC_STATUS_SPEED_LIMITED},
      {"STATUS_ACCEL_LIMITED", NASMC_STATUS_ACCEL_LIMITED},
      {"STATUS_WEIGHTS_PROJECTED", NASMC_STATUS_WEIGHTS_PROJECTED},
      {"STATUS_G_CLAMPED", NASMC_STATUS_G_CLAMPED},
      {"STATUS_ADAPTATION_FROZEN", NASMC_STATUS_ADAPTATION_FROZEN},
      {"STATUS_REF_LIMITED", NASMC_STATUS_REF_LIMITED},
      {"STATUS_OUTPUT_GUARDED", NASMC_STATUS_OUTPUT_GUARDED},
      {"STATUS_LIMIT_OBSERVED", NASMC_STATUS_LIMIT_OBSERVED},
      {"STATUS_GOVERNOR_ACTIVE", NASMC_STATUS_GOVERNOR_ACTIVE},
      {"STATUS_MODEL_CHANGED", NASMC_STATUS_MODEL_CHANGED},
      {"STATUS_POSE_LOOP_BACKED_OFF", NASMC_STATUS_POSE_LOOP_BACKED_OFF}};
  const Constants core = core_status_bits();
  ASSERT_EQ(enumerators.size(), core.size());
  for (const auto& kv : enumerators) {
    ASSERT_TRUE(core.count(kv.first)) << kv.first << " has no nasmc_status_bit_name";
    EXPECT_EQ(core.at(kv.first), kv.second) << kv.first;
  }
}

TEST(InterfaceCodes, MessageAndTelemetryStatusBitsAreTheCores) {
  const Constants core = core_status_bits();
  EXPECT_EQ(with_prefix(msg_constants(read("msg/ControllerState.msg")), "STATUS_"), core);
  EXPECT_EQ(with_prefix(lcm_constants(read("lcmtypes/telemetry_t.lcm")), "STATUS_"), core);
}

TEST(InterfaceCodes, TelemetryModesAreTheControllerTypes) {
  Constants core;
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t)
    core["MODE_" + upper(nasmc_controller_type_name(static_cast<nasmc_controller_type>(t)))] = t;
  EXPECT_EQ(with_prefix(lcm_constants(read("lcmtypes/telemetry_t.lcm")), "MODE_"), core);
}

TEST(InterfaceCodes, TelemetryFormsAreTheCores) {
  const Constants lcm = lcm_constants(read("lcmtypes/telemetry_t.lcm"));
  const Constants forms = {{"F_STRUCTURE_INCREMENT", NASMC_F_INCREMENT},
                           {"F_STRUCTURE_PLAIN", NASMC_F_PLAIN},
                           {"F_STRUCTURE_RELATIVE", NASMC_F_RELATIVE}};
  const Constants laws = {{"ADAPTATION_LAW_GRADIENT", NASMC_LAW_GRADIENT},
                          {"ADAPTATION_LAW_RLS", NASMC_LAW_RLS}};
  EXPECT_EQ(with_prefix(lcm, "F_STRUCTURE_"), forms);
  EXPECT_EQ(with_prefix(lcm, "ADAPTATION_LAW_"), laws);
}

}  // namespace
