// The reference's own clock tau: r_ref(k..k+2) are evaluated at tau, tau +
// T0, tau + 2 T0. Each step taken moves tau by reference_rate T0, the rate
// the core's reference governor chose (1 when it is off), so the reference
// waits for a robot that cannot keep up and catches up afterwards.
#ifndef NASMC_NODE_REFERENCE_CLOCK_HPP
#define NASMC_NODE_REFERENCE_CLOCK_HPP

#include <cstdint>

namespace nasmc_node {

class ReferenceClock {
 public:
  explicit ReferenceClock(double t0 = 0.1) : t0_(t0) {}

  // tau [s]. Whole steps times T0 plus what the governor added or held
  // back, so that at rate 1 it is exactly steps T0.
  double time() const { return static_cast<double>(steps_) * t0_ + offset_; }
  uint64_t steps() const { return steps_; }

  // One step taken at the governor's rate. A non-finite rate counts as 1;
  // one outside [min_rate, max_rate] is clamped there (min_rate taken as
  // >= 0, max_rate as >= 1), so tau never runs backwards nor leaps, and
  // with min_rate > 0 never stalls, whatever the rate says.
  // Returns the rate used.
  double advance(double rate, double min_rate, double max_rate);

  void reset() {
    steps_ = 0;
    offset_ = 0;
  }

 private:
  double t0_;
  uint64_t steps_ = 0;
  double offset_ = 0;  // sum of (rate - 1) T0 [s]
};

}  // namespace nasmc_node

#endif
