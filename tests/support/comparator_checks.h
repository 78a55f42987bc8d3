// Checks shared by the comparator-method tests (spline, pattern, rigid, pca): error of a fill against ground
// truth, a generated low-rank trial, and a knock-out measurement on a complete recording.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "gapfill/trial.h"
#include "test_data.h"

namespace gapfill::testing {

// Largest distance, in mm, between `filled` and `truth` for `marker` over frames [first, last]; infinity when one
// of those samples is not kFilled in `filled`.
double MaxErrorMm(const Trial& truth, const Trial& filled, std::size_t marker, std::size_t first, std::size_t last);

// The diagonal, in mm, of the box of every measured sample of `t` (0 when nothing is measured): the guard's volume,
// computed here on its own so that tests of the bounds derived from it do not read them from the code they test.
double MeasuredDiagonalMm(const Trial& t);

// Root mean square error over every sample of `gaps` (filled or not), in the trial's units.
double RmseOverGaps(const Trial& filled, const Trial& truth, const std::vector<Gap>& gaps);

// The name of every registered method (Methods(), in its order), for tests that hold for every one.
std::vector<std::string> EveryMethodName();

// options.method itself, without Fill()'s guard: fills `trial` in place and returns the σ it reports for each gap
// (FindGaps order; empty for a gap it estimates none of). For tests of what a method does and says of its own
// error, which the guard would otherwise cut where that error is large. `progress`, when given, sees every update.
std::vector<std::vector<double>> RunMethodAlone(const FillOptions& options, Trial& trial, ProgressFn progress = {});

// `markers` markers whose coordinates are fixed linear mixtures of `components` smooth latent signals (sines of
// different frequencies) plus a fixed offset per marker, in mm, every sample measured: the centred data has rank
// `components` exactly. Deterministic for a seed.
Trial LowRankTrial(std::size_t frames, std::size_t markers, std::size_t components, std::uint64_t seed = 1);

// RMSE (mm) of `options`' fill over `runs` artificial gaps of `length` frames, each in a randomly chosen marker
// and position of an otherwise complete `trial` (one gap per run, never touching the first or last frame).
// Samples a run leaves unfilled are counted in `unfilled` and left out of the RMSE.
struct KnockoutResult {
  double rmse_mm = 0.0;
  std::size_t samples = 0;
  std::size_t unfilled = 0;
};
KnockoutResult MeasureOnKnockouts(const Trial& trial, const FillOptions& options, std::size_t length,
                                  std::size_t runs, std::uint64_t seed = 1);

// The shared-recording check of every comparator: 20 runs of one 30-frame gap each (MeasureOnKnockouts, seed 1);
// expects `options` to fill every removed sample, to beat linear interpolation on the same gaps and to stay below
// `bound_mm`. Records the RMSE as the test property "rmse_mm_30_frames".
void ExpectBeatsLinearOnKnockouts(const Trial& trial, const FillOptions& options, double bound_mm);

}  // namespace gapfill::testing

// Reads a shared full-body recording into `var`, or skips saying why (the data is absent: a bare clone). A reader
// error fails the test.
#define GAPFILL_REQUIRE_SHARED_TRIAL(var, relative)                                                        \
  ::gapfill::Trial var;                                                                                    \
  do {                                                                                                     \
    GAPFILL_REQUIRE_SHARED_FILE(path_, relative);                                                          \
    var = ::gapfill::ReadTrial(::gapfill::testing::ReadFileBytes(path_));                                  \
  } while (0)
