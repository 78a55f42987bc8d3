// Split fills: gomes2021's forward and backward passes run apart (in two workers, two threads, two machines) and
// are fused afterwards, with the same result as Fill(), bit for bit.
//
//   SplitPasses needs = NeededPasses(trial, options);              // which passes the gaps need
//   PassEstimates f = RunFillPass(trial, options, PassDirection::kForward);   // anywhere
//   PassEstimates b = RunFillPass(trial, options, PassDirection::kBackward);  // anywhere else, at the same time
//   FillResult r = FuseFillPasses(trial, options, &f, &b);         // == Fill(trial, options)
//
// The two passes are the only exact parallelism gomes2021 has: each pass carries running statistics (μ_dij, σ_dij,
// Eq. 5; the velocity ratios, Eq. 8) and one UKF per marker from its first frame on, so a frame's estimate depends
// on every frame before it in the pass direction. A chunk of frames started in the middle would lack that history
// and give other numbers (wasm/README.md, "Independent chunks").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/trial.h"

namespace gapfill {

enum class PassDirection : std::uint8_t { kForward, kBackward };
std::string_view PassDirectionName(PassDirection direction);  // "forward", "backward"

// Which passes gomes2021 runs for this trial and options: forward when a gap has a valid sample before it,
// backward when a gap has one after it (with bidirectional off, only for gaps forward cannot reach).
struct SplitPasses {
  bool forward = false, backward = false;
};

// What one pass estimated: only the samples it estimated inside the input's gaps, compact.
struct PassEstimates {
  PassDirection direction = PassDirection::kForward;
  std::size_t frames = 0, markers = 0;   // of the trial the pass ran on
  std::uint64_t fingerprint = 0;         // of that trial, the calibration and the options a pass reads
  std::vector<std::uint32_t> samples;    // sample indices f · markers + m, ascending
  std::vector<double> xyz;               // 3 per sample, in the trial's units (the pass's own estimate, unfused)
  bool cancelled = false;                // the progress callback asked to stop; samples and xyz are empty
  double seconds = 0.0;
  std::size_t problems = 0, iterations = 0;  // frame problems the pass solved and their solver iterations (§3.2)
};

// Which passes Fill(trial, options) would run. Throws Error(kInvalidOptions) as RunFillPass does.
SplitPasses NeededPasses(const Trial& trial, const FillOptions& options);

// Runs one pass of gomes2021 for `trial` (the auxiliary markers A_i come from `calibration` when given, §3.1.1).
// A pass that is not needed returns no samples. Progress goes over [0, 1]; cancelling returns `cancelled` set.
// Throws Error(kInvalidOptions) when options.method is not gomes2021, ValidateOptions fails, or the calibration's
// labels differ from the trial's.
PassEstimates RunFillPass(const Trial& trial, const FillOptions& options, PassDirection direction,
                          const ProgressFn& progress = {}, const Trial* calibration = nullptr);

// Fuses the passes into what Fill(trial, options, progress, calibration) returns, with all of Fill()'s guarantees
// (the same wrapper runs). A pass not needed may be null. Throws Error(kInvalidOptions), naming the pass, when a
// needed pass is missing, was cancelled, is of the other direction, or was run on another trial, calibration or
// other gomes2021 options (fusion_steepness and max_gap_frames are applied here and may differ), or when its
// samples are not inside the trial's gaps.
FillResult FuseFillPasses(const Trial& trial, const FillOptions& options, const PassEstimates* forward,
                          const PassEstimates* backward, const ProgressFn& progress = {},
                          const Trial* calibration = nullptr);

}  // namespace gapfill
