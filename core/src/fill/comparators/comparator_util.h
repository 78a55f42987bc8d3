// Internal helpers shared by the comparator methods (spline, pattern, rigid, pca, auto): donor ranking by the
// steadiness of inter-marker distances, and the least-squares rigid fit (Kabsch).
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gapfill/fill.h"
#include "gapfill/trial.h"

namespace gapfill::comparators {

// True when `marker` is present (measured or filled) on every frame of [first, last].
bool PresentThroughout(const Trial& trial, std::size_t marker, std::size_t first, std::size_t last);

// Standard deviation over time of the distance between markers a and b, over the frames where both are present,
// in trial units. NaN when they share fewer than 2 frames. A rigidly linked pair has SD ≈ 0.
double DistanceSd(const Trial& trial, std::size_t a, std::size_t b);

// DistanceSd(trial, target, m) for every marker m (NaN for the target itself).
std::vector<double> DistanceSds(const Trial& trial, std::size_t target);

// Mean distance between markers a and b over the frames where both are present, in trial units; NaN when they
// share no frame.
double MeanDistance(const Trial& trial, std::size_t a, std::size_t b);

// The markers other than `target` that satisfy `eligible`, ordered by DistanceSd to the target, steadiest first
// (ties by marker index, so the order is deterministic). Markers sharing fewer than 2 frames with the target are
// left out.
template <typename Eligible>
std::vector<std::size_t> RankDonors(const Trial& trial, std::size_t target, const std::vector<double>& sd_to_target,
                                    Eligible eligible);

// DistanceSds for one marker at a time, recomputed only when the marker changes (FindGaps orders gaps by marker,
// so a per-gap loop computes each ranking once).
class DonorDistances {
 public:
  const std::vector<double>& For(const Trial& trial, std::size_t target) {
    if (target != target_) {
      sds_ = DistanceSds(trial, target);
      target_ = target;
    }
    return sds_;
  }

 private:
  std::size_t target_ = static_cast<std::size_t>(-1);
  std::vector<double> sds_;
};

// The start of a per-gap method's loop for gap i: reports progress, and gives every gap that cannot be estimated
// its reason: a marker with no valid sample, or (when `edge_reason` is not null) a gap touching the first or last
// frame.
enum class GapAction { kStop, kSkip, kEstimate };
GapAction BeginGap(const Trial& trial, MethodContext& ctx, std::size_t i, std::string_view stage,
                   const char* edge_reason);

// Least-squares rigid motion (Kabsch / Horn): the rotation R (det +1) and translation t minimising
// Σ_k |R·from_k + t − to_k|². Rows are points (k × 3); at least 3 non-collinear points give a unique answer.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};
RigidMotion FitRigidMotion(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to);

// How far the point set is from a line: the root-mean-square distance of the points from their best-fitting line
// (the second singular value of the centred k × 3 matrix over √k). A rigid fit is unique only when this is > 0.
double SpreadAcrossLine(const Eigen::MatrixX3d& points);

// Position of a marker at a frame as an Eigen vector (the sample must be present).
inline Eigen::Vector3d Position(const Trial& trial, std::size_t frame, std::size_t marker) {
  const double* p = trial.at(frame, marker);
  return {p[0], p[1], p[2]};
}

// Writes an estimate and marks the sample filled.
inline void WriteFilled(Trial& trial, std::size_t frame, std::size_t marker, const Eigen::Vector3d& p) {
  double* q = trial.at(frame, marker);
  q[0] = p.x();
  q[1] = p.y();
  q[2] = p.z();
  trial.state[trial.sample(frame, marker)] = SampleState::kFilled;
}

// Estimates held back until every gap has been estimated, so that each gap is estimated from the measured input
// only (a filled gap never serves as a donor or enters a distance statistic), whatever the gap order.
class PendingFills {
 public:
  void Add(std::size_t frame, std::size_t marker, const Eigen::Vector3d& p) { fills_.push_back({frame, marker, p}); }
  void WriteTo(Trial& trial) const {
    for (const auto& f : fills_) WriteFilled(trial, f.frame, f.marker, f.position);
  }

 private:
  struct Fill {
    std::size_t frame, marker;
    Eigen::Vector3d position;
  };
  std::vector<Fill> fills_;
};

// An interpolating method's error measured on the marker's own samples (docs/algorithm.md, "Comparators: the
// self-check"): the gap's length is laid over up to kSelfCheckWindows stretches, evenly spread over the trial, where
// the marker is measured on every frame of the stretch and on the frame either side, and `estimate(first, out)`
// writes the method's estimates for frames first … first + length − 1 into `out` (length entries) from the samples
// outside them, or returns false where it cannot. Returns, per position in the gap, the root mean square of the
// distance between estimate and measured sample over the stretches, in mm; NaN everywhere when no stretch could be
// checked. Only kMeasured samples count as truth (an estimate this run wrote is none).
constexpr std::size_t kSelfCheckWindows = 32;
std::vector<double> SelfCheckSigma(
    const Trial& trial, std::size_t marker, std::size_t length,
    const std::function<bool(std::size_t first, std::vector<Eigen::Vector3d>& out)>& estimate);

// Names each run of frames k of gap i with left[k] set in ctx.stretches[i], with `reason` (ExtendLeft,
// plausibility.h).
void LeaveWithReason(MethodContext& ctx, std::size_t i, const std::vector<bool>& left, const std::string& reason);

// The frames of gap i an interpolating method must leave given its self-check σ (SelfCheckSigma): `refused[k]` is
// set where σ exceeds `sigma_limit_mm` (the guard's rule 6 bound, plausibility.h SigmaLimitMm), i.e. where the
// marker's own samples show that this interpolation, over a gap this long, misses by as much as a sample outside
// the volume; NaN refuses nothing. Each stretch of refused frames is named in ctx.stretches[i], `what` (the method's
// interpolation) and the bound in its reason.
void RefuseWhereSelfCheckFails(MethodContext& ctx, std::size_t i, const std::vector<double>& sigma,
                               double sigma_limit_mm, std::string_view what, std::vector<bool>& refused);

// ---------------------------------------------------------------------------------------------------------------

template <typename Eligible>
std::vector<std::size_t> RankDonors(const Trial& trial, std::size_t target, const std::vector<double>& sd_to_target,
                                    Eligible eligible) {
  std::vector<std::size_t> donors;
  for (std::size_t m = 0; m < trial.markers(); ++m)
    if (m != target && sd_to_target[m] == sd_to_target[m] && eligible(m)) donors.push_back(m);  // x == x: not NaN
  std::stable_sort(donors.begin(), donors.end(),
                   [&](std::size_t a, std::size_t b) { return sd_to_target[a] < sd_to_target[b]; });
  return donors;
}

}  // namespace gapfill::comparators
