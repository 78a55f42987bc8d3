// Random numbers that are the same with every standard library (std::*_distribution algorithms are not), so the
// generated test trials, and so the test results, are the same natively and in WASM.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Dense>

namespace gapfill::testing {

class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {  // SplitMix64
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(Next() >> 11) * 0x1.0p-53); }
  std::size_t Index(std::size_t lo, std::size_t hi) { return lo + static_cast<std::size_t>(Next() % (hi - lo + 1)); }
  // A point with each coordinate uniform on [lo, hi). The coordinates are drawn in separate statements, z first:
  // the arguments of one call are evaluated in an unspecified order (GCC right to left, Clang left to right), which
  // gave the native and WASM builds different trials from one seed; z first keeps the trials the native tests
  // were measured on.
  Eigen::Vector3d UniformPoint(double lo, double hi) {
    const double z = Uniform(lo, hi);
    const double y = Uniform(lo, hi);
    const double x = Uniform(lo, hi);
    return {x, y, z};
  }
  double Normal(double mean, double sd) {  // Box–Muller
    const double u = 1.0 - Uniform(0.0, 1.0), v = Uniform(0.0, 1.0);
    return mean + sd * std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::uint64_t state_;
};

}  // namespace gapfill::testing
