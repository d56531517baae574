// telemetry_message.cpp - one controller step -> nasmc_telemetry_t.
#include <cmath>
#include <cstring>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"

namespace nasmc {

static_assert(NASMC_NEURONS == 5, "lcmtypes/telemetry_t.lcm sizes Wf and Wdelta for 5 neurons");

namespace {

template <typename T, std::size_t N>
void copy_array(T (&to)[N], const T (&from)[N]) {
  std::memcpy(to, from, sizeof(to));
}

}  // namespace

void fill_telemetry_message(int64_t utime, int64_t sequence, const nasmc_controller& controller,
                            const nasmc_input& input, const nasmc_output& output,
                            double step_time_s, int64_t dropped, nasmc_telemetry_t* message) {
  nasmc_telemetry_t& m = *message;
  const nasmc_state& state = controller.state;
  m.utime = utime;
  m.sequence = sequence;
  m.mode = static_cast<int8_t>(controller.settings.type);
  m.f_structure = static_cast<int8_t>(controller.settings.f_structure);
  m.adaptation_law = static_cast<int8_t>(controller.settings.adaptation_law);
  m.status = static_cast<int32_t>(output.status);
  m.controller_steps = static_cast<int64_t>(state.steps);

  copy_array(m.pose, input.pose);
  // Control point of eq. (1), computed here so that tools need not know a.
  const double a = controller.settings.a;
  m.point[0] = input.pose[0] + a * std::cos(input.pose[2]);
  m.point[1] = input.pose[1] + a * std::sin(input.pose[2]);
  copy_array(m.ref_point, input.ref[0]);
  copy_array(m.ref_point_next, input.ref[1]);
  copy_array(m.pose_error, output.pose_error);

  copy_array(m.x, input.speed);
  copy_array(m.x_ref, output.x_ref);
  copy_array(m.x_ref_next, output.x_ref_next);
  copy_array(m.e, output.e);
  copy_array(m.S, output.s);
  copy_array(m.u, output.u);
  copy_array(m.u_delta, output.u_delta);
  copy_array(m.f_hat, output.f_hat);
  copy_array(m.g_hat, output.g_hat);
  copy_array(m.delta_hat, output.delta_hat);

  copy_array(m.Wf, state.w_f);
  copy_array(m.Wg, state.w_g);
  copy_array(m.Wdelta, state.w_delta);

  m.surface_energy = output.surface_energy;
  m.weight_norm[0] = output.weight_norm_f;
  m.weight_norm[1] = output.weight_norm_g;
  m.weight_norm[2] = output.weight_norm_delta;
  copy_array(m.max_accel, controller.settings.max_accel);
  copy_array(m.accel_limit, output.accel_limit);
  m.delay_steps = static_cast<int32_t>(output.delay_steps);
  m.reference_rate = output.reference_rate;
  m.reference_lag = output.reference_lag;
  m.step_time = step_time_s;
  m.dropped = dropped;
}

}  // namespace nasmc
