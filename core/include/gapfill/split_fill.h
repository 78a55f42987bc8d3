// Split fills: gomes2021's passes run apart (in two workers, two threads, two machines) and fused afterwards, with
// the same result as Fill(), bit for bit.
//
//   SplitFill split(trial, options);                                // the plan: A_i, the passes, the parts
//   PassEstimates f = split.Run(PassDirection::kForward, {0, 2});   // anywhere: the forward pass of parts 0 and 2
//   PassEstimates g = split.Run(PassDirection::kForward, {1});      // anywhere else, at the same time
//   PassEstimates b = split.Run(PassDirection::kBackward, {0, 1, 2});
//   FillResult r = FuseFillPasses(trial, options, {&f, &g, &b});    // == Fill(trial, options)
//
// Two kinds of exact parallelism: the two passes, and the parts of a pass. Within one pass a frame's estimate
// depends on every frame before it (running statistics μ_dij, σ_dij, Eq. 5; the velocity ratios, Eq. 8; one UKF
// per marker), so a chunk of frames started in the middle would give other numbers. But a marker's estimates
// depend only on the markers of its part (gomes::PassParts: the markers with gaps, linked where one is an
// auxiliary marker of the other), so the parts of a pass are independent chunks (wasm/README.md, "Parts").
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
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
  std::vector<std::uint32_t> covers;     // the markers whose estimates these are (the parts run), ascending
  std::vector<std::uint32_t> samples;    // sample indices f · markers + m, ascending
  std::vector<double> xyz;               // 3 per sample, in the trial's units (the pass's own estimate, unfused)
  // 1 per sample: the solver's variance of the estimate (trial's units², NaN where the filter's prediction stood),
  // from which the fusion gives GapReport::sigma_mm; may be empty (then the fill reports no σ for these samples).
  std::vector<double> variance;
  bool cancelled = false;                // the progress callback asked to stop; samples and xyz are empty
  double seconds = 0.0;
  std::size_t problems = 0, iterations = 0;  // frame problems the pass solved and their solver iterations (§3.2)
};

// Which passes Fill(trial, options) would run (no A_i: cheap). Throws Error(kInvalidOptions) as SplitFill does.
SplitPasses NeededPasses(const Trial& trial, const FillOptions& options);

// One part of a pass (gomes::PassParts): markers whose estimates depend only on each other.
struct SplitPart {
  std::vector<std::uint32_t> markers;  // ascending
  std::size_t gap_samples = 0;         // their missing samples: a measure of the part's share of a pass's work
};

// A split fill of `trial` prepared once: A_i (from `calibration` when given, §3.1.1), which passes the gaps need,
// the parts, and the fingerprint, for any number of Run calls. The trial and the calibration are kept by
// reference and must outlive this object unchanged. Throws Error(kInvalidOptions) when options.method is not
// gomes2021, ValidateOptions fails, or the calibration's labels differ from the trial's.
class SplitFill {
 public:
  SplitFill(const Trial& trial, const FillOptions& options, const Trial* calibration = nullptr);
  ~SplitFill();
  SplitFill(const SplitFill&) = delete;
  SplitFill& operator=(const SplitFill&) = delete;

  SplitPasses passes() const;
  const std::vector<SplitPart>& parts() const;
  // Whether this was prepared for these very objects (by address) and the options its passes read, so that a
  // caller holding one may reuse it for another Run.
  bool PreparedFor(const Trial& trial, const FillOptions& options, const Trial* calibration) const;

  // Runs one pass over the parts listed (indices into parts(), each at most once; empty: none), stopping after
  // the last frame their gaps need. Estimates only where the pass serves a gap (as Fill() fuses). A pass that is
  // not needed returns no samples. Progress goes over [0, 1]; cancelling returns `cancelled` set. Throws
  // Error(kInvalidOptions) for an index that is no part or is listed twice.
  PassEstimates Run(PassDirection direction, const std::vector<std::size_t>& parts,
                    const ProgressFn& progress = {}) const;
  // The same over every part: the whole pass.
  PassEstimates RunAll(PassDirection direction, const ProgressFn& progress = {}) const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

// One whole pass: SplitFill(trial, options, calibration).RunAll(direction, progress).
PassEstimates RunFillPass(const Trial& trial, const FillOptions& options, PassDirection direction,
                          const ProgressFn& progress = {}, const Trial* calibration = nullptr);

// Fuses passes into what Fill(trial, options, progress, calibration) returns, with all of Fill()'s guarantees
// (the same wrapper runs). `passes` may hold any number per direction (null entries are skipped): each marker a
// needed pass serves must be covered by exactly one of that direction; passes of a direction not needed are
// ignored. Throws Error(kInvalidOptions), naming the pass, when a marker's estimates are missing or given twice,
// when a pass was cancelled, or was run on another trial, calibration or other gomes2021 options
// (fusion_steepness and max_gap_frames are applied here and may differ), or when its samples are not inside the
// trial's gaps of the markers it covers.
FillResult FuseFillPasses(const Trial& trial, const FillOptions& options,
                          const std::vector<const PassEstimates*>& passes, const ProgressFn& progress = {},
                          const Trial* calibration = nullptr);
// The same for one whole pass per direction (either may be null where not needed), each checked to be of its slot's
// direction.
FillResult FuseFillPasses(const Trial& trial, const FillOptions& options, const PassEstimates* forward,
                          const PassEstimates* backward, const ProgressFn& progress = {},
                          const Trial* calibration = nullptr);

}  // namespace gapfill
