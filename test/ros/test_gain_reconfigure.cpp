// dynamic_reconfigure gains: applied to a copy, validated whole.
#include <gtest/gtest.h>

#include "gain_reconfigure.hpp"
#include "nasmc/config.hpp"

namespace {

nasmc_settings defaults() {
  nasmc_settings s;
  nasmc_settings_default(&s);
  return s;
}

}  // namespace

TEST(GainReconfigure, EveryFieldHasASetting) {
  EXPECT_TRUE(nasmc_node::unmatched_gain_keys().empty());
}

TEST(GainReconfigure, TheCfgDefaultsAreTheControllerDefaults) {
  // rqt_reconfigure's "defaults" come from cfg/NasmcGains.cfg: they must
  // be config/nasmc.yaml's, or resetting a gain changes the controller.
  std::string changes;
  nasmc_node::settings_with_gains(defaults(), nasmc::NasmcGainsConfig::__getDefault__(), &changes);
  EXPECT_TRUE(changes.empty()) << "cfg defaults differ:" << changes;
}

TEST(GainReconfigure, RoundTripChangesNothing) {
  const nasmc_settings s = defaults();
  nasmc::NasmcGainsConfig config;
  nasmc_node::gains_from_settings(s, &config);
  EXPECT_EQ(s.kinematic.gain[1], config.kinematic_gain_y);
  EXPECT_EQ(s.max_speed[0], config.max_speed_linear);
  std::string changes;
  nasmc_node::settings_with_gains(s, config, &changes);
  EXPECT_TRUE(changes.empty()) << changes;
}

TEST(GainReconfigure, ValidChangeLandsOnItsChannelOnly) {
  const nasmc_settings s = defaults();
  nasmc::NasmcGainsConfig config;
  nasmc_node::gains_from_settings(s, &config);
  config.eta_angular = 0.02;
  config.gamma_f = 0.3;
  std::string changes;
  const nasmc_settings out = nasmc_node::settings_with_gains(s, config, &changes);
  EXPECT_EQ(0.02, out.eta[1]);
  EXPECT_EQ(s.eta[0], out.eta[0]);
  EXPECT_EQ(0.3, out.gamma_f);
  EXPECT_NE(std::string::npos, changes.find("sliding.eta[1]=0.02"));
  EXPECT_NE(std::string::npos, changes.find("adaptation.gamma_f=0.3"));
}

TEST(GainReconfigure, InvalidChangeThrowsNamingTheKey) {
  const nasmc_settings s = defaults();
  nasmc::NasmcGainsConfig config;
  nasmc_node::gains_from_settings(s, &config);
  config.alpha_linear = 1.0 / s.t0 * 2;  // alpha T0 = 2 > 1
  std::string changes;
  try {
    nasmc_node::settings_with_gains(s, config, &changes);
    FAIL() << "alpha T0 = 2 accepted";
  } catch (const nasmc::ConfigError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("alpha")) << e.what();
  }
}
