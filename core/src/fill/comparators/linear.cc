// linear: straight-line interpolation between the valid samples on either side of a gap. The simplest
// comparator; it cannot fill a gap that touches the first or last frame (no second end to interpolate to).
#include "fill/methods.h"

namespace gapfill {
namespace {

void FillLinear(Trial& trial, MethodContext& ctx) {
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
    const Gap& g = ctx.gaps[i];
    if (i % 64 == 0 && !ctx.progress.Update(static_cast<double>(i) / ctx.gaps.size(), "linear interpolation"))
      return;
    if (g.first == 0 || g.last + 1 >= trial.frames) {
      ctx.reasons[i] = g.length() == trial.frames ? "the marker has no valid sample at all"
                                                  : "linear interpolation needs valid samples on both sides";
      continue;
    }
    const double* a = trial.at(g.first - 1, g.marker);
    const double* b = trial.at(g.last + 1, g.marker);
    const double span = static_cast<double>(g.length() + 1);
    for (std::size_t f = g.first; f <= g.last; ++f) {
      const double t = static_cast<double>(f - (g.first - 1)) / span;
      double* p = trial.at(f, g.marker);
      for (int k = 0; k < 3; ++k) p[k] = a[k] + (b[k] - a[k]) * t;
      trial.state[trial.sample(f, g.marker)] = SampleState::kFilled;
    }
  }
}

}  // namespace

MethodInfo LinearMethod() {
  return {"linear", "straight line between the samples either side of each gap (no start/end gaps)", FillLinear,
          false};
}

}  // namespace gapfill
