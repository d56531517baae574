#include "metrics.hpp"

#include <cmath>

namespace nasmc {

MetricsAccumulator::MetricsAccumulator(double settle_time, double t0, const double max_speed[2])
    : settle_time_(settle_time), t0_(t0), max_speed_{max_speed[0], max_speed[1]} {}

void MetricsAccumulator::add(double time, double position_error, const nasmc_output& out) {
  m_.steps++;
  if (out.status & NASMC_STATUS_INPUT_REJECTED) m_.rejected_inputs++;
  bool finite = std::isfinite(out.u[0]) && std::isfinite(out.u[1]);
  if (!finite) {
    m_.nonfinite_outputs++;
  } else {
    for (int i = 0; i < 2; ++i) {
      if (std::fabs(out.u[i]) > max_speed_[i] + 1e-9) m_.limit_violations++;
      m_.control_total_variation += std::fabs(out.u[i] - u_prev_[i]);
      u_prev_[i] = out.u[i];
    }
    m_.control_effort += (out.u[0] * out.u[0] + out.u[1] * out.u[1]) * t0_;
  }
  sum_sq_ += position_error * position_error;
  m_.iae_m_s += position_error * t0_;
  if (position_error > m_.max_position_error_m) m_.max_position_error_m = position_error;
  // settle boundary with a half-sample tolerance against rounding of k*T0
  if (time >= settle_time_ - 0.5 * t0_) {
    sum_sq_after_ += position_error * position_error;
    sum_speed_sq_after_ += out.e[0] * out.e[0] + out.e[1] * out.e[1];
    count_after_++;
    if (position_error <= 0.02) within_after_++;
    if (position_error > m_.max_position_error_after_settle_m)
      m_.max_position_error_after_settle_m = position_error;
  }
  m_.final_position_error_m = position_error;
  if (out.reference_lag > m_.max_reference_lag_s) m_.max_reference_lag_s = out.reference_lag;
}

Metrics MetricsAccumulator::result() const {
  Metrics r = m_;
  if (r.steps > 0) r.rms_position_error_m = std::sqrt(sum_sq_ / r.steps);
  if (count_after_ > 0) {
    r.rms_position_error_after_settle_m = std::sqrt(sum_sq_after_ / count_after_);
    r.rms_speed_error = std::sqrt(sum_speed_sq_after_ / count_after_);
    r.share_within_20mm_after_settle = static_cast<double>(within_after_) / count_after_;
  }
  return r;
}

}  // namespace nasmc
