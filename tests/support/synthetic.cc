#include "synthetic.h"

#include "portable_random.h"

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

namespace gapfill::testing {

Trial RigidClusterTrial(std::size_t frames, std::size_t markers, double rate, std::uint64_t seed) {
  std::vector<std::string> labels;
  for (std::size_t m = 0; m < markers; ++m) labels.push_back("M" + std::to_string(m + 1));
  Trial t = MakeEmptyTrial(labels, frames, rate, Units::kMillimetres);
  PortableRandom rng(seed);
  std::vector<Eigen::Vector3d> body(markers);
  for (auto& p : body) p = rng.UniformPoint(-100.0, 100.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
  for (std::size_t f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / rate;
    const Eigen::Vector3d centre(400.0 * std::sin(0.7 * s), 250.0 * std::cos(0.5 * s), 1000.0 + 80.0 * std::sin(1.3 * s));
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9 * s + 0.2 * std::sin(2.0 * s), axis).toRotationMatrix();
    for (std::size_t m = 0; m < markers; ++m) {
      const Eigen::Vector3d p = centre + r * body[m];
      double* q = t.at(f, m);
      q[0] = p.x(); q[1] = p.y(); q[2] = p.z();
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  return t;
}

Trial SmoothCurveBesideStillMarker(std::size_t frames, double rate) {
  const Trial curve = SmoothCurveTrial(frames, rate);
  Trial t = MakeEmptyTrial({"CURVE", "STILL"}, frames, rate, Units::kMillimetres);
  for (std::size_t f = 0; f < frames; ++f) {
    for (int k = 0; k < 3; ++k) t.at(f, 0)[k] = curve.at(f, 0)[k];
    t.at(f, 1)[0] = 2000.0;
    t.at(f, 1)[1] = 0.0;
    t.at(f, 1)[2] = 900.0;
    t.state[t.sample(f, 0)] = t.state[t.sample(f, 1)] = SampleState::kMeasured;
  }
  return t;
}

Trial SmoothCurveTrial(std::size_t frames, double rate) {
  Trial t = MakeEmptyTrial({"CURVE"}, frames, rate, Units::kMillimetres);
  for (std::size_t f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / rate;
    double* q = t.at(f, 0);
    q[0] = 300.0 * std::sin(0.8 * s) + 40.0 * std::sin(2.1 * s);
    q[1] = 200.0 * std::cos(0.6 * s);
    q[2] = 900.0 + 50.0 * std::sin(1.1 * s);
    t.state[f] = SampleState::kMeasured;
  }
  return t;
}

void RemoveSamples(Trial& trial, std::size_t marker, std::size_t first, std::size_t last) {
  for (std::size_t f = first; f <= last; ++f) {
    double* q = trial.at(f, marker);
    q[0] = q[1] = q[2] = 0.0;
    trial.state[trial.sample(f, marker)] = SampleState::kMissing;
  }
}

}  // namespace gapfill::testing
