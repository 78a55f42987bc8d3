// spline: a natural cubic spline through the marker's own valid samples around each gap, per axis, as Vicon
// Nexus's "Spline Fill" (a local cubic that uses only the gapped trajectory). It interpolates and never
// extrapolates, so a gap touching the first or last frame stays missing, with a reason.
//
// Choice (docs/algorithm.md, "Comparators"): the knots are the marker's valid samples within kContextFrames frames
// before and after the gap (other gaps inside that window simply contribute no knots). An interpolating cubic
// spline's influence decays by about a factor 0.27 per knot, so 10 knots a side make the fill practically
// independent of the window while keeping the cost per gap constant. Natural end conditions (zero second
// derivative) apply at the window's ends, far from the gap.
//
// Each sample's σ is the self-check's (comparator_util.h SelfCheckSigma): the same spline over stretches of the
// gap's length where the marker is measured; where 2σ exceeds the guard's rule 6 bound the frame is left.
#include <algorithm>
#include <string>
#include <vector>

#include "comparator_util.h"
#include "fill/methods.h"
#include "fill/plausibility.h"

namespace gapfill {
namespace {

constexpr std::size_t kContextFrames = 10;  // frames searched for knots on each side of a gap
constexpr std::size_t kMinKnotsPerSide = 2;  // one would leave the slope at that end undetermined

// Natural cubic spline through (x_i, y_i), x strictly increasing, n ≥ 2. Stores the second derivatives at the
// knots (the tridiagonal system of the natural spline, solved by the Thomas algorithm).
class NaturalCubicSpline {
 public:
  NaturalCubicSpline(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    const std::size_t n = x_.size();
    m_.assign(n, 0.0);
    if (n < 3) return;  // a straight line: all second derivatives 0
    // For interior knot i: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i − s_{i-1}), s = slope.
    std::vector<double> diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
      diag[i] = 2.0 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6.0 * ((y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0);
    }
    for (std::size_t i = 2; i + 1 < n; ++i) {  // forward elimination; the sub-diagonal of row i is h_{i-1}
      const double w = (x_[i] - x_[i - 1]) / diag[i - 1];
      diag[i] -= w * upper[i - 1];
      rhs[i] -= w * rhs[i - 1];
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m_[i] = (rhs[i] - upper[i] * m_[i + 1]) / diag[i];
      if (i == 1) break;
    }
  }

  double operator()(double t) const {
    const std::size_t hi = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), t) - x_.begin()), 1, x_.size() - 1);
    const std::size_t lo = hi - 1;
    const double h = x_[hi] - x_[lo], a = (x_[hi] - t) / h, b = (t - x_[lo]) / h;
    return a * y_[lo] + b * y_[hi] + ((a * a * a - a) * m_[lo] + (b * b * b - b) * m_[hi]) * h * h / 6.0;
  }

 private:
  std::vector<double> x_, y_, m_;
};

// The spline through the marker's samples within kContextFrames of frames [first, first + out.size()) and not in
// them, evaluated on those frames; false (with the knots counted on each side) when a side has too few knots.
bool Interpolate(const Trial& trial, std::size_t marker, std::size_t first, std::vector<Eigen::Vector3d>& out,
                 std::size_t& before, std::size_t& after) {
  const std::size_t last = first + out.size() - 1;
  std::vector<double> x;
  before = after = 0;
  const std::size_t from = first >= kContextFrames ? first - kContextFrames : 0;
  const std::size_t to = std::min(trial.frames - 1, last + kContextFrames);
  for (std::size_t f = from; f <= to; ++f) {
    if (f >= first && f <= last) continue;
    if (!trial.present(f, marker)) continue;
    x.push_back(static_cast<double>(f));
    (f < first ? before : after) += 1;
  }
  if (before < kMinKnotsPerSide || after < kMinKnotsPerSide) return false;
  std::vector<NaturalCubicSpline> axes;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> y;
    for (double f : x) y.push_back(trial.at(static_cast<std::size_t>(f), marker)[k]);
    axes.emplace_back(x, std::move(y));
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double t = static_cast<double>(first + k);
    out[k] = {axes[0](t), axes[1](t), axes[2](t)};
  }
  return true;
}

void FillSpline(Trial& trial, MethodContext& ctx) {
  const double sigma_limit_mm = SigmaLimitMm(trial);
  std::vector<bool> refused;
  comparators::PendingFills fills;  // a gap's knots are measured samples, never another gap's fill
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
    const Gap& g = ctx.gaps[i];
    const auto action = comparators::BeginGap(
        trial, ctx, i, "spline interpolation",
        "spline interpolation needs valid samples on both sides (it does not extrapolate)");
    if (action == comparators::GapAction::kStop) return;
    if (action == comparators::GapAction::kSkip) continue;
    std::vector<Eigen::Vector3d> estimate(g.length());
    std::size_t before = 0, after = 0;
    if (!Interpolate(trial, g.marker, g.first, estimate, before, after)) {
      ctx.reasons[i] = "spline interpolation needs at least 2 valid samples on each side within " +
                       std::to_string(kContextFrames) + " frames (found " + std::to_string(before) + " before, " +
                       std::to_string(after) + " after)";
      continue;
    }
    ctx.sigma_mm[i] = comparators::SelfCheckSigma(
        trial, g.marker, g.length(), [&](std::size_t first, std::vector<Eigen::Vector3d>& out) {
          std::size_t b = 0, a = 0;
          return Interpolate(trial, g.marker, first, out, b, a);
        });
    comparators::RefuseWhereSelfCheckFails(ctx, i, ctx.sigma_mm[i], sigma_limit_mm, "spline interpolation",
                                           refused);
    for (std::size_t k = 0; k < g.length(); ++k)
      if (!refused[k]) fills.Add(g.first + k, g.marker, estimate[k]);
  }
  fills.WriteTo(trial);
}

}  // namespace

MethodInfo SplineMethod() {
  return {"spline",
          "natural cubic spline through the marker's valid samples within 10 frames of each gap (Nexus Spline Fill;"
          " no start/end gaps)",
          FillSpline, false, true};
}

}  // namespace gapfill
