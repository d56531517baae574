// Running mean / standard deviation / extremes (Welford), for the loop
// period jitter and the odometry-to-command latency the node reports.
#ifndef NASMC_NODE_TIMING_STATS_HPP
#define NASMC_NODE_TIMING_STATS_HPP

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace nasmc_node {

class RunningStats {
 public:
  void add(double x) {
    ++count_;
    const double d = x - mean_;
    mean_ += d / static_cast<double>(count_);
    m2_ += d * (x - mean_);
    min_ = count_ == 1 ? x : std::min(min_, x);
    max_ = count_ == 1 ? x : std::max(max_, x);
  }
  uint64_t count() const { return count_; }
  double mean() const { return mean_; }
  double stddev() const {
    return count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_ - 1)) : 0;
  }
  double min() const { return min_; }
  double max() const { return max_; }
  // "n=.. mean=.. std=.. min=.. max=.." in milliseconds.
  std::string summary_ms() const {
    char text[160];
    std::snprintf(text, sizeof text, "n=%llu mean=%.3f ms std=%.3f ms min=%.3f ms max=%.3f ms",
                  static_cast<unsigned long long>(count_), 1e3 * mean_, 1e3 * stddev(), 1e3 * min_,
                  1e3 * max_);
    return text;
  }

 private:
  uint64_t count_ = 0;
  double mean_ = 0, m2_ = 0, min_ = 0, max_ = 0;
};

}  // namespace nasmc_node

#endif
