// dynamic_reconfigure gains <-> controller settings. Each field of
// cfg/NasmcGains.cfg is one channel of a settings-table key; a change is
// applied to a copy of the settings and validated whole, so an invalid
// request leaves the running controller untouched.
#ifndef NASMC_NODE_GAIN_RECONFIGURE_HPP
#define NASMC_NODE_GAIN_RECONFIGURE_HPP

#include <string>
#include <vector>

#include "nasmc/NasmcGainsConfig.h"
#include "nasmc/controller.h"

namespace nasmc_node {

// Settings keys the .cfg names that the settings table does not know
// (empty when the two agree).
std::vector<std::string> unmatched_gain_keys();

// Fills every gain field from the settings.
void gains_from_settings(const nasmc_settings& s, nasmc::NasmcGainsConfig* config);

// The settings with the requested gains applied. *changes lists what
// differs ("sliding.alpha[0]=20 ..."), empty when nothing does. Throws
// nasmc::ConfigError (naming the key) when the result is invalid.
nasmc_settings settings_with_gains(const nasmc_settings& current,
                                   const nasmc::NasmcGainsConfig& config, std::string* changes);

}  // namespace nasmc_node

#endif
