// gomes2021, §3.3 (and §3.2 frame by frame): one filling pass through the trial in one direction, and the sigmoid
// fusion of a forward and a backward pass across each gap (§4.3).
//
// A pass visits frames in order (forward: 0, 1, …; backward: F−1, F−2, …). A marker takes part from its first
// valid sample in the pass direction on: from then on it has a filter, and at each frame where it is missing it is
// estimated (§3.2.2) with the UKF prediction as the initial guess. Estimated positions count as present for the
// rest of the pass (running statistics, velocities, the filter's next update), exactly like measured ones. A
// pass therefore needs no complete frame: it fills every gap that has a valid sample of its marker before it (in
// the pass direction), which is what lets real recordings with overlapping, asynchronous gaps be filled.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "gapfill/trial.h"
#include "kalman.h"

namespace gapfill::gomes {

enum class Direction { kForward, kBackward };

struct PassSettings {
  double dt = 1.0 / 120.0;          // s
  double measurement_error = 0.5;   // ε in the trial's units: the floor of σ_dij and of Eq. 8's scale; per-frame
                                    // displacements below it give no velocity ratio (§3.2.2)
  // gomes2021_rigid's fourth principle (a RigidTerm per estimated marker, docs/algorithm.md): off for gomes2021.
  bool rigid_principle = false;
};

// Counters for benchmarks and tests (deterministic: no clocks).
struct PassCounters {
  std::size_t frames = 0, problems = 0, variables = 0, iterations = 0, kalman_only = 0;
};

struct PassResult {
  std::vector<double> xyz;             // frames × markers × 3, as Trial::xyz: measured, else estimated, else 0
  std::vector<std::uint8_t> estimated; // frames × markers: 1 where this pass estimated a missing sample
  PassCounters counters;
};

// Runs one pass from the first frame of `direction` through `stop_frame` (inclusive; frames beyond it cannot
// change what the pass gives up to it, so a caller stops where the last gap it needs ends). `aux` holds A_i
// (§3.1.1). Calls progress.Update(begin + (end − begin)·done, stage) once per frame and returns false, at once,
// when that asks to stop.
bool RunPass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
             std::size_t stop_frame, const PassSettings& settings, SharedGain& gain, Progress& progress,
             std::string_view stage, double begin, double end, PassResult& result);

// The weight of the backward estimate at `frame` of a gap (the forward one gets 1 − w): a logistic curve of the
// position t ∈ [0, 1] across the gap (t = 0 at its first frame, 1 at its last, ½ for a one-frame gap) with slope
// `steepness`, rescaled so that w(0) = 0, w(½) = ½, w(1) = 1; strictly increasing.
double BackwardWeight(std::size_t frame, const Gap& gap, double steepness);

// The whole method: auxiliary markers (§3.1.1), the forward and backward passes for the gaps each can reach, and
// their fusion across each gap (§4.3), written into `trial` for ctx.gaps. gomes2021_rigid calls it with the fourth
// principle on; it is the loop of gomes2021.cc with PassSettings::rigid_principle set from `rigid_principle`.
void FillByPasses(Trial& trial, MethodContext& ctx, bool rigid_principle);

}  // namespace gapfill::gomes
