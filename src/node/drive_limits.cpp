#include "drive_limits.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace nasmc_node {

const char* const kOwnSettingSource = "own setting";

namespace {

bool usable(double v) { return std::isfinite(v) && v > 0; }

// Replaces best with candidate when candidate is known and strictly tighter.
void take_tighter(SourcedLimit* best, const SourcedLimit& candidate) {
  if (usable(candidate.value) && candidate.value < best->value) *best = candidate;
}

std::string format_limit(const SourcedLimit& limit, const char* unit) {
  char number[48];
  std::snprintf(number, sizeof number, "%.4g %s", limit.value, unit);
  return std::string(number) + " (" + limit.source + ")";
}

}  // namespace

bool DriverLimits::any_known() const {
  for (int i = 0; i < 2; ++i)
    if (usable(max_speed[i].value) || usable(accel[i].value) || usable(decel[i].value)) return true;
  return false;
}

bool DriverLimits::same_values(const DriverLimits& other) const {
  for (int i = 0; i < 2; ++i)
    if (max_speed[i].value != other.max_speed[i].value || accel[i].value != other.accel[i].value ||
        decel[i].value != other.decel[i].value)
      return false;
  return true;
}

bool LimitSet::same_values(const LimitSet& other) const {
  for (int i = 0; i < 2; ++i)
    if (max_speed[i].value != other.max_speed[i].value ||
        max_accel[i].value != other.max_accel[i].value)
      return false;
  return true;
}

LimitSet combine_limits(const double own_speed[2], const double own_accel[2],
                        const double urdf_speed[2], const std::string& urdf_source,
                        const DriverLimits& driver) {
  LimitSet out;
  for (int i = 0; i < 2; ++i) {
    out.max_speed[i] = {own_speed[i], kOwnSettingSource};
    take_tighter(&out.max_speed[i], {urdf_speed[i], urdf_source});
    take_tighter(&out.max_speed[i], driver.max_speed[i]);

    out.max_accel[i] = {own_accel[i], kOwnSettingSource};
    take_tighter(&out.max_accel[i], driver.accel[i]);
    take_tighter(&out.max_accel[i], driver.decel[i]);
  }
  return out;
}

std::string describe_limits(const LimitSet& limits) {
  return "max_speed [" + format_limit(limits.max_speed[0], "m/s") + ", " +
         format_limit(limits.max_speed[1], "rad/s") + "], max_accel [" +
         format_limit(limits.max_accel[0], "m/s^2") + ", " +
         format_limit(limits.max_accel[1], "rad/s^2") + "]";
}

RosAriaLimitReader::RosAriaLimitReader(std::string descriptions_topic, std::string updates_topic)
    : fields_{{"trans_accel", false, 0},
              {"trans_decel", true, 0},
              {"rot_accel", false, 1},
              {"rot_decel", true, 1}},
      descriptions_topic_(std::move(descriptions_topic)),
      updates_topic_(std::move(updates_topic)) {}

bool RosAriaLimitReader::on_description(const dynamic_reconfigure::ConfigDescription& message) {
  heard_description_ = true;
  const DriverLimits before = limits();
  for (Field& f : fields_)
    for (const auto& p : message.dflt.doubles)
      // A dflt of 0 (the .cfg's own, published before ARIA's values are
      // known) says nothing about the robot.
      if (p.name == f.name) f.flash = usable(p.value) ? p.value : 0;
  return !before.same_values(limits());
}

bool RosAriaLimitReader::on_update(const dynamic_reconfigure::Config& message) {
  heard_update_ = true;
  bool changed = false;
  for (Field& f : fields_)
    for (const auto& p : message.doubles)
      if (p.name == f.name && usable(p.value) && p.value != f.requested) {
        f.requested = p.value;
        changed = true;
      }
  return changed;
}

DriverLimits RosAriaLimitReader::limits() const {
  DriverLimits out;
  for (const Field& f : fields_) {
    SourcedLimit value;
    if (f.requested > 0) value = {f.requested, updates_topic_ + " " + f.name};
    else if (f.flash > 0) value = {f.flash, descriptions_topic_ + " dflt " + f.name};
    (f.decel ? out.decel : out.accel)[f.channel] = value;
  }
  return out;
}

namespace {

const char* const kP2osNames[] = {"max_xspeed",   "max_yawspeed", "max_xaccel",
                                  "max_yawaccel", "max_xdecel",   "max_yawdecel"};

}  // namespace

const char* const* p2os_limit_parameter_names(int* count) {
  *count = static_cast<int>(sizeof kP2osNames / sizeof kP2osNames[0]);
  return kP2osNames;
}

DriverLimits p2os_limits(const std::map<std::string, double>& parameters,
                         const std::string& namespace_prefix) {
  DriverLimits out;
  auto read = [&](const char* name, bool negative_counts, SourcedLimit* to) {
    const auto it = parameters.find(name);
    if (it == parameters.end() || !std::isfinite(it->second)) return;
    const double v = negative_counts ? -it->second : it->second;
    if (v > 0) *to = {v, namespace_prefix + "/" + name};
  };
  read("max_xspeed", false, &out.max_speed[0]);
  read("max_yawspeed", false, &out.max_speed[1]);
  read("max_xaccel", false, &out.accel[0]);
  read("max_yawaccel", false, &out.accel[1]);
  read("max_xdecel", true, &out.decel[0]);
  read("max_yawdecel", true, &out.decel[1]);
  return out;
}

}  // namespace nasmc_node
