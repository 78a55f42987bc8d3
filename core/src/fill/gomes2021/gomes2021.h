// gomes2021, the loop of §3.3 in three parts that a caller may run apart: the plan (auxiliary markers A_i, the UKF
// and pass settings, which passes the gaps need and how far each must go), one pass (passes.h), and the fusion of
// the forward and backward estimates across each gap (§4.3). FillGomes2021 runs all three in turn; the explain
// API (one frame of one pass, looked into) and split fills (the two passes in two workers) run the parts.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "gapfill/trial.h"
#include "kalman.h"
#include "passes.h"

namespace gapfill::gomes {

struct Plan {
  std::vector<std::vector<std::size_t>> aux;  // A_i (§3.1.1), from the calibration trial when there is one
  UkfSettings ukf;
  PassSettings pass;
  // Which passes the gaps need. A gap with a valid sample before it is reachable forward, one with a valid sample
  // after it backward; with bidirectional off, backward serves only the gaps forward cannot reach.
  bool need_forward = false, need_backward = false;
  std::size_t forward_stop = 0, backward_stop = 0;  // the last frame each pass must reach (inclusive)
  std::size_t frames = 0;
  bool bidirectional = true;

  bool ForwardReaches(const Gap& g) const { return g.first > 0; }
  bool BackwardReaches(const Gap& g) const { return g.last + 1 < frames; }
  bool BackwardServes(const Gap& g) const { return BackwardReaches(g) && (bidirectional || !ForwardReaches(g)); }
};

// The plan for filling `gaps` (FindGaps(trial)) of `trial` with `options`; `calibration` (or null) gives A_i.
Plan MakePlan(const Trial& trial, const FillOptions& options, const Trial* calibration, const std::vector<Gap>& gaps);

// The plan without A_i (aux left empty): which passes the gaps need, how far, the UKF and pass settings. What
// split fills need to decide the passes and to fuse them, without the cost of §3.1.1.
Plan PlanPasses(const Trial& trial, const FillOptions& options, const std::vector<Gap>& gaps);

// The calibration of a pass's solver variance into a 1-σ distance error: σ = kSigmaPerSolverSd · √variance
// (docs/algorithm.md, "Uncertainty", says what it was fitted on and how it was checked).
constexpr double kSigmaPerSolverSd = 2.8;

// Writes the fused estimate of every gap sample that a pass estimated into `trial` (state kFilled): the forward
// estimate alone, the backward alone, or, where both exist, (1 − w)·forward + w·backward with w = BackwardWeight.
// A pass that did not run is null. Calls progress.Update over [0.95, 1] and returns false when that asks to stop.
// `sigma_mm` (may be null) receives, per gap, one value per frame: the fused estimate's 1-σ distance error in mm,
// (1 − w)·σ_forward + w·σ_backward with each σ from its pass's variance (kSigmaPerSolverSd); NaN where the frame
// was not filled or a pass that weighs in has no variance there.
bool Fuse(Trial& trial, const Plan& plan, const std::vector<Gap>& gaps, const PassResult* forward,
          const PassResult* backward, double fusion_steepness, Progress& progress,
          std::vector<std::vector<double>>* sigma_mm = nullptr);

// What Fuse reads of one pass at sample s (f · markers + m): the 3 coordinates it estimated (null where it
// estimated none) and their solver variance (PassResult::variance). Fuse with PassResults reads them through this;
// split fills read compact estimates.
struct PassSample {
  const double* xyz = nullptr;
  double variance = std::numeric_limits<double>::quiet_NaN();
};
using PassLookup = std::function<PassSample(std::size_t sample)>;
bool FuseLookups(Trial& trial, const Plan& plan, const std::vector<Gap>& gaps, const PassLookup* forward,
                 const PassLookup* backward, double fusion_steepness, Progress& progress,
                 std::vector<std::vector<double>>* sigma_mm = nullptr);

// A finished pass reduced to what the fusion reads: its estimates inside the gaps `serves` accepts, by ascending
// sample index f · markers + m, 3 coordinates and one variance each. A whole pass holds frames × markers × 3 doubles; this holds the
// gap samples only (FillByPasses keeps one pass whole at a time; split fills send this to the other worker).
// Index: std::size_t in core, std::uint32_t where the pass crosses to JavaScript.
template <typename Index, typename Serves>
void CompactPass(const PassResult& pass, const std::vector<Gap>& gaps, std::size_t markers, Serves serves,
                 std::vector<Index>& samples, std::vector<double>& xyz, std::vector<double>& variance) {
  samples.clear();
  xyz.clear();
  variance.clear();
  for (const Gap& g : gaps) {
    if (!serves(g)) continue;
    for (std::size_t f = g.first; f <= g.last; ++f)
      if (pass.estimated[f * markers + g.marker]) samples.push_back(static_cast<Index>(f * markers + g.marker));
  }
  std::sort(samples.begin(), samples.end());
  xyz.reserve(3 * samples.size());
  variance.reserve(samples.size());
  for (Index s : samples) {
    xyz.insert(xyz.end(), &pass.xyz[3 * s], &pass.xyz[3 * s] + 3);
    variance.push_back(pass.variance[s]);
  }
}

// The lookup of a compacted pass for FuseLookups (the vectors must outlive it). `variance` is one per sample, or
// empty when the pass came without variances (then every variance reads NaN).
template <typename Index>
PassLookup LookupOf(const std::vector<Index>& samples, const std::vector<double>& xyz,
                    const std::vector<double>& variance) {
  return [&samples, &xyz, &variance](std::size_t s) -> PassSample {
    const auto it = std::lower_bound(samples.begin(), samples.end(), s);
    if (it == samples.end() || static_cast<std::size_t>(*it) != s) return {};
    const std::size_t k = static_cast<std::size_t>(it - samples.begin());
    PassSample out;
    out.xyz = &xyz[3 * k];
    if (k < variance.size()) out.variance = variance[k];
    return out;
  };
}

// After the fusion: each gap the passes left (partly) missing gets its reason in ctx.reasons. Where frames
// hold no measured marker at all, Fill()'s guard says so itself; elsewhere the passes stopped by the information
// rule (PassSettings::horizon_frames) or never started (no measured sample of the marker on either side).
void SayWhyLeft(const Trial& trial, MethodContext& ctx);

// The whole method, plan → passes → fusion, written into `trial` for ctx.gaps: the fill of `gomes2021`, and of
// `gomes2021_rigid` (MakePlan turns its fourth principle on by the method's name).
void FillByPasses(Trial& trial, MethodContext& ctx);

}  // namespace gapfill::gomes
