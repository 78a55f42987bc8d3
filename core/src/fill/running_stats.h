// Welford's running mean and variance of a stream of values: one pass, numerically stable for long trials (thousands
// of distances near 1 m, far from the origin) where the naive sum of squares loses digits. Every statistic of the
// fill folder that accumulates a stream (pair distances, velocity ratios, a movement equation's error) uses this one
// type, so the same values in the same order give the same bits wherever they are accumulated.
#pragma once

#include <cmath>

namespace gapfill {

class RunningStats {
 public:
  void Add(double v) {
    n_ += 1.0;
    const double delta = v - mean_;
    mean_ += delta / n_;
    m2_ += delta * (v - mean_);
  }
  double count() const { return n_; }  // a double: the divisor of the updates above
  double mean() const { return mean_; }  // 0 before the first value
  // Population variance (ddof = 0, numpy's default) and its root; 0 before the first value.
  double variance() const { return n_ > 0.0 ? m2_ / n_ : 0.0; }
  double sd() const { return std::sqrt(variance()); }
  // Sample variance (ddof = 1); meaningful from two values on.
  double sample_variance() const { return m2_ / (n_ - 1.0); }

 private:
  double n_ = 0.0, mean_ = 0.0, m2_ = 0.0;
};

}  // namespace gapfill
