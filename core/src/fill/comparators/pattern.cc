// pattern: Vicon Nexus's "Pattern Fill". A gap takes the shape of one donor marker's trajectory: the donor's
// displacement across the gap, plus the target−donor offset blended linearly from its value at the frame before
// the gap to its value at the frame after, so the fill meets both ends exactly.
//
//   p(f) = d(f) + (1 − s)·(p(a) − d(a)) + s·(p(b) − d(b)),   s = (f − a) / (b − a),
//   a = first − 1, b = last + 1 (the valid frames either side).
//
// Nexus lets the user pick the donor; here it is the marker whose distance to the target has the smallest
// standard deviation over the frames both are present (the one that moves most like the target), among those
// present throughout [a, b]. Like Nexus, it does not fill gaps touching the first or last frame: with one end
// only, the offset could not be blended and the donor's drift relative to the target would go uncorrected.
//
// Each sample's σ is the self-check's (comparator_util.h SelfCheckSigma): the same donor's shape over stretches of
// the gap's length where the marker and the donor are measured. Unlike linear and spline, pattern does not refuse
// frames on it (the guard's rule 6 uses it where few partners are measured): how well a donor follows the target
// elsewhere in the trial says less about the gap than how the marker itself moves (docs/algorithm.md, "the
// self-check").
#include <string>
#include <vector>

#include "comparator_util.h"
#include "fill/methods.h"

namespace gapfill {
namespace {

void FillPattern(Trial& trial, MethodContext& ctx) {
  comparators::PendingFills fills;  // the trial stays as input until every gap is estimated
  comparators::DonorDistances distances;
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
    const Gap& g = ctx.gaps[i];
    const auto action = comparators::BeginGap(
        trial, ctx, i, "pattern fill",
        "pattern fill needs valid samples on both sides of the gap (it does not extrapolate)");
    if (action == comparators::GapAction::kStop) return;
    if (action == comparators::GapAction::kSkip) continue;
    const std::size_t a = g.first - 1, b = g.last + 1;
    const auto donors = comparators::RankDonors(trial, g.marker, distances.For(trial, g.marker), [&](std::size_t m) {
      return comparators::PresentThroughout(trial, m, a, b);
    });
    if (donors.empty()) {
      ctx.reasons[i] = "no other marker is present throughout the gap and on the frames either side";
      continue;
    }
    const std::size_t d = donors.front(), length = g.length();
    // The donor's displacement over frames [first, first + length), blended to meet the target on either side.
    auto shaped = [&](std::size_t first, std::vector<Eigen::Vector3d>& out) {
      const std::size_t x = first - 1, y = first + length;
      if (!comparators::PresentThroughout(trial, d, x, y)) return false;
      const Eigen::Vector3d offset_x = comparators::Position(trial, x, g.marker) - comparators::Position(trial, x, d);
      const Eigen::Vector3d offset_y = comparators::Position(trial, y, g.marker) - comparators::Position(trial, y, d);
      for (std::size_t k = 0; k < length; ++k) {
        const double s = static_cast<double>(k + 1) / static_cast<double>(length + 1);
        out[k] = comparators::Position(trial, first + k, d) + (1.0 - s) * offset_x + s * offset_y;
      }
      return true;
    };
    ctx.sigma_mm[i] = comparators::SelfCheckSigma(trial, g.marker, length, shaped);
    std::vector<Eigen::Vector3d> estimate(length);
    shaped(g.first, estimate);
    for (std::size_t k = 0; k < length; ++k) fills.Add(g.first + k, g.marker, estimate[k]);
  }
  fills.WriteTo(trial);
}

}  // namespace

MethodInfo PatternMethod() {
  return {"pattern",
          "the steadiest-distance donor marker's displacement, blended to meet both ends (Nexus Pattern Fill; no "
          "start/end gaps)",
          FillPattern, false, true};
}

}  // namespace gapfill
