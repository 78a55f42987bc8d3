// linear: straight-line interpolation between the valid samples on either side of a gap. The simplest
// comparator; it cannot fill a gap that touches the first or last frame (no second end to interpolate to).
// Each sample's σ is the self-check's (comparator_util.h SelfCheckSigma): the same interpolation over stretches of
// the gap's length where the marker is measured; where 2σ exceeds the guard's rule 6 bound the frame is left.
#include <vector>

#include "comparator_util.h"
#include "fill/methods.h"
#include "fill/plausibility.h"

namespace gapfill {
namespace {

void FillLinear(Trial& trial, MethodContext& ctx) {
  const double sigma_limit_mm = SigmaLimitMm(trial);
  std::vector<bool> refused;
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
    const Gap& g = ctx.gaps[i];
    if (i % 64 == 0 && !ctx.progress.Update(static_cast<double>(i) / ctx.gaps.size(), "linear interpolation"))
      return;
    if (RunsToAnEnd(g, trial.frames)) {
      ctx.reasons[i] = g.length() == trial.frames ? "the marker has no valid sample at all"
                                                  : "linear interpolation needs valid samples on both sides";
      continue;
    }
    const std::size_t length = g.length();
    // The straight line over frames [first, first + length) from the samples either side of them.
    auto line = [&](std::size_t first, std::vector<Eigen::Vector3d>& out) {
      const Eigen::Vector3d a = comparators::Position(trial, first - 1, g.marker);
      const Eigen::Vector3d b = comparators::Position(trial, first + length, g.marker);
      for (std::size_t k = 0; k < length; ++k)
        out[k] = a + (b - a) * (static_cast<double>(k + 1) / static_cast<double>(length + 1));
      return true;
    };
    ctx.sigma_mm[i] = comparators::SelfCheckSigma(trial, g.marker, length, line);
    comparators::RefuseWhereSelfCheckFails(ctx, i, ctx.sigma_mm[i], sigma_limit_mm, "linear interpolation", refused);
    std::vector<Eigen::Vector3d> estimate(length);
    line(g.first, estimate);
    for (std::size_t k = 0; k < length; ++k)
      if (!refused[k]) comparators::WriteFilled(trial, g.first + k, g.marker, estimate[k]);
  }
}

}  // namespace

MethodInfo LinearMethod() {
  return {"linear", "straight line between the samples either side of each gap (no start/end gaps)", FillLinear,
          false, true};
}

}  // namespace gapfill
