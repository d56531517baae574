#include "reference_clock.hpp"

#include <algorithm>
#include <cmath>

namespace nasmc_node {

double ReferenceClock::advance(double rate, double min_rate, double max_rate) {
  if (!std::isfinite(rate)) rate = 1.0;
  rate = std::min(std::max(rate, std::max(min_rate, 0.0)), std::max(max_rate, 1.0));
  ++steps_;
  if (rate != 1.0) offset_ += (rate - 1.0) * t0_;
  return rate;
}

}  // namespace nasmc_node
