#include "body_trial.h"

#include "portable_random.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace gapfill::testing {
namespace {

struct Segment {
  const char* name;
  int parent;               // index of the parent segment, -1 for the pelvis
  Eigen::Vector3d joint;    // joint position in the parent's frame, mm
  Eigen::Vector3d axis;     // joint axis in the parent's frame
  double amplitude, phase;  // joint angle = amplitude · sin(ω t + phase), rad
  int markers;
  double size;              // markers within ±size mm of the segment's centre
  Eigen::Vector3d centre;   // segment centre in its own frame
};

const std::vector<Segment>& Skeleton() {
  static const std::vector<Segment> s = {
      {"PELVIS", -1, {0, 0, 0}, {0, 0, 1}, 0.0, 0.0, 4, 90, {0, 0, 0}},
      {"TORSO", 0, {0, 0, 100}, {0, 1, 0}, 0.15, 0.3, 4, 110, {0, 0, 250}},
      {"HEAD", 1, {0, 0, 500}, {0, 1, 0}, 0.25, 1.1, 3, 70, {0, 0, 120}},
      {"LUPPERARM", 1, {0, 180, 450}, {0, 1, 0}, 0.6, 0.0, 2, 40, {0, 0, -150}},
      {"LFOREARM", 3, {0, 0, -300}, {0, 1, 0}, 0.7, 0.8, 3, 40, {0, 0, -130}},
      {"LHAND", 4, {0, 0, -260}, {1, 0, 0}, 0.4, 1.5, 2, 40, {0, 0, -60}},
      {"RUPPERARM", 1, {0, -180, 450}, {0, 1, 0}, 0.6, 3.14, 2, 40, {0, 0, -150}},
      {"RFOREARM", 6, {0, 0, -300}, {0, 1, 0}, 0.7, 3.9, 3, 40, {0, 0, -130}},
      {"RHAND", 7, {0, 0, -260}, {1, 0, 0}, 0.4, 4.6, 2, 40, {0, 0, -60}},
      {"LTHIGH", 0, {0, 100, -60}, {0, 1, 0}, 0.5, 3.14, 2, 50, {0, 0, -200}},
      {"LSHANK", 9, {0, 0, -420}, {0, 1, 0}, 0.6, 4.0, 3, 45, {0, 0, -200}},
      {"LFOOT", 10, {0, 0, -420}, {0, 1, 0}, 0.3, 4.5, 3, 50, {80, 0, -40}},
      {"RTHIGH", 0, {0, -100, -60}, {0, 1, 0}, 0.5, 0.0, 2, 50, {0, 0, -200}},
      {"RSHANK", 12, {0, 0, -420}, {0, 1, 0}, 0.6, 0.9, 3, 45, {0, 0, -200}},
      {"RFOOT", 13, {0, 0, -420}, {0, 1, 0}, 0.3, 1.4, 3, 50, {80, 0, -40}},
  };
  return s;
}

}  // namespace

Trial BodyTrial(std::size_t frames, std::size_t bodies, double rate, double noise_mm, std::uint64_t seed) {
  const auto& skeleton = Skeleton();
  PortableRandom rng(seed);
  std::vector<std::string> labels;
  std::vector<std::pair<int, Eigen::Vector3d>> local;  // (segment, position in the segment's frame)
  for (std::size_t b = 0; b < bodies; ++b)
    for (int s = 0; s < static_cast<int>(skeleton.size()); ++s)
      for (int k = 0; k < skeleton[s].markers; ++k) {
        labels.push_back((bodies > 1 ? "B" + std::to_string(b + 1) + ":" : std::string()) + skeleton[s].name +
                         std::to_string(k + 1));
        const double r = skeleton[s].size;
        local.emplace_back(s, skeleton[s].centre + rng.UniformPoint(-r, r));
      }
  Trial t = MakeEmptyTrial(labels, frames, rate, Units::kMillimetres);
  const double omega = 2.0 * M_PI * 0.9;  // gait cycle ≈ 0.9 Hz
  std::vector<Eigen::Isometry3d> pose(skeleton.size());
  const std::size_t per_body = labels.size() / bodies;
  for (std::size_t f = 0; f < frames; ++f) {
    const double time = static_cast<double>(f) / rate;
    for (std::size_t b = 0; b < bodies; ++b) {
      // Walks along x at 1.2 m/s, turning slowly, bobbing 30 mm; each body 2 m to the side of the previous.
      Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
      root.translate(Eigen::Vector3d(1200.0 * time, 2000.0 * b + 300.0 * std::sin(0.2 * time),
                                     950.0 + 30.0 * std::sin(2.0 * omega * time)));
      root.rotate(Eigen::AngleAxisd(0.3 * std::sin(0.25 * time) + 0.1 * std::sin(omega * time),
                                    Eigen::Vector3d::UnitZ()));
      for (std::size_t s = 0; s < skeleton.size(); ++s) {
        const Segment& seg = skeleton[s];
        Eigen::Isometry3d p = seg.parent < 0 ? root : pose[seg.parent];
        p.translate(seg.joint);
        p.rotate(Eigen::AngleAxisd(seg.amplitude * std::sin(omega * time + seg.phase), seg.axis.normalized()));
        pose[s] = p;
      }
      for (std::size_t k = 0; k < per_body; ++k) {
        const std::size_t m = b * per_body + k;
        const Eigen::Vector3d q = pose[local[m].first] * local[m].second;
        double* out = t.at(f, m);
        for (int a = 0; a < 3; ++a) out[a] = q[a] + rng.Normal(0.0, noise_mm);
        t.state[t.sample(f, m)] = SampleState::kMeasured;
      }
    }
  }
  return t;
}

}  // namespace gapfill::testing
