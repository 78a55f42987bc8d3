#include "comparator_util.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "fill/plausibility.h"
#include "fill/running_stats.h"

namespace gapfill::comparators {

bool PresentThroughout(const Trial& trial, std::size_t marker, std::size_t first, std::size_t last) {
  for (std::size_t f = first; f <= last; ++f)
    if (!trial.present(f, marker)) return false;
  return true;
}

double DistanceSd(const Trial& trial, std::size_t a, std::size_t b) {
  RunningStats d_ab;
  for (std::size_t f = 0; f < trial.frames; ++f) {
    if (!trial.present(f, a) || !trial.present(f, b)) continue;
    d_ab.Add((Position(trial, f, a) - Position(trial, f, b)).norm());
  }
  if (d_ab.count() < 2.0) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(d_ab.sample_variance());
}

std::vector<double> DistanceSds(const Trial& trial, std::size_t target) {
  std::vector<double> sd(trial.markers(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t m = 0; m < trial.markers(); ++m)
    if (m != target) sd[m] = DistanceSd(trial, target, m);
  return sd;
}

double MeanDistance(const Trial& trial, std::size_t a, std::size_t b) {
  std::size_t n = 0;
  double sum = 0.0;
  for (std::size_t f = 0; f < trial.frames; ++f) {
    if (!trial.present(f, a) || !trial.present(f, b)) continue;
    sum += (Position(trial, f, a) - Position(trial, f, b)).norm();
    ++n;
  }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

GapAction BeginGap(const Trial& trial, MethodContext& ctx, std::size_t i, std::string_view stage,
                   const char* edge_reason) {
  const Gap& g = ctx.gaps[i];
  if (!ctx.progress.Update(static_cast<double>(i) / static_cast<double>(ctx.gaps.size()), stage))
    return GapAction::kStop;
  if (g.length() == trial.frames) {
    ctx.reasons[i] = "the marker has no valid sample at all";
    return GapAction::kSkip;
  }
  if (edge_reason && RunsToAnEnd(g, trial.frames)) {
    ctx.reasons[i] = edge_reason;
    return GapAction::kSkip;
  }
  return GapAction::kEstimate;
}

RigidMotion FitRigidMotion(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to) {
  const Eigen::RowVector3d from_centre = from.colwise().mean();
  const Eigen::RowVector3d to_centre = to.colwise().mean();
  // H = Σ (from_k − from̄)ᵀ (to_k − tō); with H = U S Vᵀ the best rotation is V diag(1, 1, det(V Uᵀ)) Uᵀ
  // (Kabsch 1976; the sign fix rules out a reflection).
  const Eigen::Matrix3d h = (from.rowwise() - from_centre).transpose() * (to.rowwise() - to_centre);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  RigidMotion motion;
  motion.rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  motion.translation = to_centre.transpose() - motion.rotation * from_centre.transpose();
  return motion;
}

double SpreadAcrossLine(const Eigen::MatrixX3d& points) {
  if (points.rows() < 2) return 0.0;
  const Eigen::MatrixX3d centred = points.rowwise() - points.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixX3d> svd(centred);
  return svd.singularValues()(1) / std::sqrt(static_cast<double>(points.rows()));
}

std::vector<double> SelfCheckSigma(
    const Trial& trial, std::size_t marker, std::size_t length,
    const std::function<bool(std::size_t first, std::vector<Eigen::Vector3d>& out)>& estimate) {
  const std::size_t frames = trial.frames;
  std::vector<double> sigma(length, std::numeric_limits<double>::quiet_NaN());
  if (length == 0 || frames < length + 2) return sigma;
  // run[f]: consecutive measured samples of the marker from frame f on.
  std::vector<std::size_t> run(frames + 1, 0);
  for (std::size_t f = frames; f-- > 0;)
    run[f] = trial.state_at(f, marker) == SampleState::kMeasured ? run[f + 1] + 1 : 0;
  std::vector<std::size_t> starts;  // first frames of the stretches, the frame before each included
  for (std::size_t f = 0; f + length + 2 <= frames; ++f)
    if (run[f] >= length + 2) starts.push_back(f + 1);
  if (starts.empty()) return sigma;
  const double mm = MillimetresPerUnit(trial.units);
  std::vector<double> squared(length, 0.0);
  std::vector<Eigen::Vector3d> out(length);
  std::size_t checked = 0;
  const std::size_t windows = std::min(kSelfCheckWindows, starts.size());
  for (std::size_t w = 0; w < windows; ++w) {
    // Evenly spread over the stretches found, first and last included.
    const std::size_t first = starts[windows == 1 ? 0 : w * (starts.size() - 1) / (windows - 1)];
    if (!estimate(first, out)) continue;
    for (std::size_t k = 0; k < length; ++k)
      squared[k] += (out[k] - Position(trial, first + k, marker)).squaredNorm() * mm * mm;
    ++checked;
  }
  if (checked == 0) return sigma;
  for (std::size_t k = 0; k < length; ++k) sigma[k] = std::sqrt(squared[k] / static_cast<double>(checked));
  return sigma;
}

void LeaveWithReason(MethodContext& ctx, std::size_t i, const std::vector<bool>& left, const std::string& reason) {
  const Gap& g = ctx.gaps[i];
  for (std::size_t k = 0; k < g.length() && k < left.size(); ++k)
    if (left[k]) ExtendLeft(ctx.stretches[i], g.first + k, reason);
}

void RefuseWhereSelfCheckFails(MethodContext& ctx, std::size_t i, const std::vector<double>& sigma,
                               double sigma_limit_mm, std::string_view what, std::vector<bool>& refused) {
  const Gap& g = ctx.gaps[i];
  refused.assign(g.length(), false);
  for (std::size_t k = 0; k < g.length(); ++k)
    refused[k] = sigma[k] > sigma_limit_mm;  // NaN: nothing could check it, and the guard decides
  char text[64];
  std::snprintf(text, sizeof text, "%.0f mm", sigma_limit_mm);
  LeaveWithReason(ctx, i, refused,
                  std::string(what) + " across a gap this long misses this marker's own measured stretches of the " +
                      "same length by more than " + text + " RMS here (2σ beyond 10 % of the measured volume's " +
                      "diagonal)");
}

}  // namespace gapfill::comparators
