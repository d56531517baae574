// Tracking metrics accumulated step by step (private to the simulator).
#ifndef NASMC_SIM_METRICS_HPP
#define NASMC_SIM_METRICS_HPP

#include "nasmc/closed_loop.hpp"

namespace nasmc {

class MetricsAccumulator {
 public:
  MetricsAccumulator(double settle_time, double t0, const double max_speed[2]);
  void add(double time, double position_error, const nasmc_output& out);
  Metrics result() const;

 private:
  double settle_time_, t0_, max_speed_[2];
  double sum_sq_ = 0, sum_sq_after_ = 0, sum_speed_sq_after_ = 0;
  long count_after_ = 0, within_after_ = 0;
  double u_prev_[2] = {0, 0};
  Metrics m_;
};

}  // namespace nasmc

#endif
