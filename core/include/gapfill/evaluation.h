// The evaluation experiments, run once in core for the CLI's `gapfill bench` and the page's "Validate":
//  - the paper's protocol (§4.2-4.5): artificial gaps knocked out of a trial, every method, RMSE against the
//    original, summarised as in Tables 4-7;
//  - the real-occlusion experiment: the missingness of a real recording moved onto a complete trial, so the truth
//    of every removed sample is known, scored by error, coverage and plausibility.
// Neither prints: each returns its runs and notes, and reports progress through gapfill::Progress (cancellable
// between fills and inside each fill).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"
#include "gapfill/trial.h"

namespace gapfill {

// ---------------------------------------------------------------------------------------------------------------
// The paper's protocol, §4
// ---------------------------------------------------------------------------------------------------------------

enum class RmseReading { kMarker, kPose };  // Metrics::rmse_marker_mm or Metrics::rmse_pose_mm (metrics.h)

struct ProtocolOptions {
  std::vector<std::string> methods;                          // registered names (Methods()), in table order
  std::vector<std::size_t> lengths{60, 120, 240, 600};       // l, frames per gap (§4.2)
  std::vector<std::size_t> marker_counts{1, 2, 4, 6, 8, 10, 12, 14};  // n, markers losing the gap(s) (§4.2)
  std::size_t combinations = 4;                              // knockouts per (l, n)
  GapPlacement placement = GapPlacement::kMiddle;
  std::uint64_t seed = 1;                                    // base of KnockoutSeed
  // §4.3: the original sequence (fully labelled, no gaps) is the calibration trial. A trial with gaps of its own
  // cannot serve, so methods then calibrate on the knocked-out trial itself; false: never use the original.
  bool calibrate_on_original = true;
};

// Every rule the options break, one message each naming the field, its value and the rule
// ("methods: unknown method 'nosuch' (available: ...)"). Empty when valid.
std::vector<std::string> ValidateProtocolOptions(const ProtocolOptions& options);

// One gap of a run whose method estimates its own error (auto): its choice, its estimate, the error it made.
struct GapEstimate {
  std::size_t marker = 0, first = 0, last = 0;
  std::string method;
  double estimated_mm = 0.0;
  double measured_mm = 0.0;  // RMSE over the gap's samples against the truth, mm
};

struct ProtocolRun {
  std::string trial;         // the name the trial was given (the CLI: the file's base name)
  std::size_t length = 0, markers = 0, combination = 0;
  std::uint64_t seed = 0;    // KnockoutSeed(options.seed, trial, length, markers, combination)
  std::string method;
  Metrics metrics;           // Evaluate(original, filled, mask): unfilled samples penalised as in §4.5
  double seconds = 0.0;      // wall clock of Fill
  std::vector<GapEstimate> gaps;  // empty unless the method reported error estimates
};

struct ProtocolResult {
  std::vector<ProtocolRun> runs;   // by length, then markers, then combination, then method (options order)
  std::vector<std::string> notes;  // what was skipped and why (a trial too short, a method refusing a trial)
  bool cancelled = false;          // the progress callback asked to stop; `runs` holds the fills finished
};

// Runs the protocol on one trial (`name` seeds the knockouts, so the same trial gets the same gaps whatever else
// is run): for every length × marker count × combination, knock out (Knockout, seed from KnockoutSeed), fill with
// every method, score against `original` (Evaluate). A length the trial is too short for, or a knockout that
// finds no placement, is skipped with a note; a method that throws Error counts as filling nothing, with a note.
// Throws Error(kInvalidOptions) when ValidateProtocolOptions fails.
ProtocolResult RunProtocol(const Trial& original, std::string_view name, const ProtocolOptions& options,
                           Progress& progress);

// The summary statistics of the paper's tables over a set of values (RMSE in cm, say).
struct Summary {
  std::size_t n = 0;  // 0: no values, every other field 0
  double mean = 0, median = 0, sd = 0, iqr = 0, min = 0, max = 0;  // sd: sample SD (n − 1); 0 when n = 1
};
Summary Summarise(std::vector<double> values);
// Quantile q of ascending `sorted` (not empty) by linear interpolation between order statistics (numpy's default).
double Quantile(const std::vector<double>& sorted, double q);

// Tables 4-7 and the time and estimate summaries, over runs of one or several trials. Every Summary is of the
// chosen RMSE reading in cm. Indices: [method] in options.methods order, [trial] in `trials` order, [length] and
// [count] in options.lengths and options.marker_counts order.
struct ProtocolSummary {
  std::vector<Summary> per_method;                               // Table 4
  std::vector<std::vector<Summary>> per_trial;                   // Table 5: [method][trial]
  std::vector<std::vector<std::vector<Summary>>> per_condition;  // Tables 6, 7: [method][length][count]
  std::vector<std::vector<Summary>> per_length;                  // Table 7's last column: [method][length]
  std::vector<std::vector<Summary>> per_count;                   // Table 7's last row: [method][count]

  struct Time {
    std::size_t fills = 0;
    double total_seconds = 0.0;
    std::size_t samples = 0, unfilled = 0;  // removed samples, and those left unfilled (penalised)
  };
  std::vector<Time> time;  // [method]

  // For a method that estimates its errors (auto): which method each gap got, and how its estimates compare with
  // the errors measured. gaps == 0 for a method without estimates.
  struct Estimates {
    std::size_t gaps = 0, within_factor_2 = 0;  // estimate/measured in [0.5, 2]
    std::map<std::string, std::size_t> chosen;  // gaps per chosen method
    double median_ratio = 0.0;                  // median of estimate/measured
  };
  std::vector<Estimates> estimates;  // [method]
};
ProtocolSummary SummariseProtocol(const std::vector<ProtocolRun>& runs, const std::vector<std::string>& trials,
                                  const ProtocolOptions& options, RmseReading reading);

// ---------------------------------------------------------------------------------------------------------------
// Real occlusions moved onto a complete trial
// ---------------------------------------------------------------------------------------------------------------

// The missingness of `recording` moved onto `complete` (a trial with no missing sample):
//  - Frames: `truth` is a window of `complete` as long as the recording (offset drawn from the seed), and mask
//    frame f is the recording's frame f, so drop-outs at the ends stay at the ends and every gap keeps its length
//    in frames. When `complete` is the shorter, `truth` is all of it and the mask takes the recording's first
//    ⌊C/2⌋ frames followed by its last C − ⌊C/2⌋ frames (C: the complete trial's frames), so the start and end
//    drop-outs still sit at the ends; a gap crossing the join is shortened (`joined` says this happened).
//  - Markers: each marker of `complete` takes the pattern of one source marker of the recording, through a seeded
//    permutation of the recording's markers that are measured at least once (a label never measured is unused,
//    not occluded), cycled when the trial has more markers than the pool. A frame in which the recording measures
//    no marker is therefore a frame in which the moved mask removes every marker.
// The recording's rate is ignored: patterns move frame for frame.
struct MovedOcclusions {
  Trial truth;                            // the window of `complete`: every sample measured
  KnockoutMask mask;                      // over truth: removed where the source marker is missing
  std::size_t offset = 0;                 // truth's frame 0 is complete's frame `offset`
  bool joined = false;                    // the recording was longer than `complete` (halves joined)
  std::vector<std::size_t> source_marker;  // [marker of truth] = the recording's marker whose pattern it took
};

// Throws Error(kInvalidInput) when CheckCompleteTrial(complete) or CheckNaturalGaps(recording) does, or when the
// moved mask removes nothing (the source markers drawn are measured in every frame moved: the trial has fewer
// markers than the pool, or the recording's gaps all fall in the middle part left out when halves are joined).
MovedOcclusions MoveOcclusions(const Trial& recording, const Trial& complete, std::uint64_t seed);

// Throws Error(kInvalidInput) unless `trial` has a frame, a marker and no missing sample, saying how many are
// missing.
void CheckCompleteTrial(const Trial& trial);
// Throws Error(kInvalidInput) unless some marker of `recording` that is measured at least once is missing in some
// frame: a natural gap (a marker never measured is an unused label, not an occlusion).
void CheckNaturalGaps(const Trial& recording);

// A well-mixed seed for one (recording, complete trial, combination): independent of the order they are listed.
std::uint64_t OcclusionSeed(std::uint64_t base, std::string_view recording_name, std::string_view trial_name,
                            std::size_t combination);

// How a fill did on the moved occlusions. A sample counts as filled when the fill left it not kMissing.
struct OcclusionScore {
  std::size_t removed = 0, filled = 0;
  // Removed samples in frames where at least 3 markers are still measured (so a rigid or pose estimate is
  // supported), and how many of them were filled.
  std::size_t removed_supported = 0, filled_supported = 0;
  // Of those, the ones the guard's information rules let some fill write (the rest: a marker never measured in
  // the gapped trial, one measured on too few frames to know its partners, or a frame where none of its partners
  // is measured, beyond the horizon of its own samples; docs/algorithm.md, "What the data support", rules 1 and
  // 4), and how many of them were filled: the ceiling no method can pass, and how near a fill comes to it.
  std::size_t removed_fillable = 0, filled_fillable = 0;
  // Filled samples that are not finite or lie farther from the truth than kImplausibleShare of the diagonal of
  // the box spanned by every measured sample of the truth: a sample no user could accept.
  std::size_t implausible = 0;
  double rmse_mm = 0.0;         // over the filled removed samples with a finite error; NaN when there are none
  double worst_error_mm = 0.0;  // largest finite |filled − truth| (mm); 0 when nothing was filled; inf when a
                                // filled sample is not finite
  double diagonal_mm = 0.0;     // the truth's box diagonal
  double coverage() const;            // filled / removed
  double coverage_supported() const;  // filled_supported / removed_supported; NaN when removed_supported is 0
  double coverage_fillable() const;   // filled_fillable / removed_fillable; NaN when removed_fillable is 0
};
constexpr double kImplausibleShare = 0.10;

// Scores `filled` against `truth` over mask.removed (units of either converted to mm). `beyond` (frames × markers,
// 1 where no fill may write the sample: the guard's BeyondTheData of the gapped trial, which RunOcclusions
// passes) takes samples out of the fillable counts; empty, every supported sample counts as fillable. Throws
// Error(kInvalidInput) when the trials or the mask differ in frames or markers, `beyond` is neither empty nor of
// that size, or the mask removes a sample the truth lacks.
OcclusionScore ScoreOcclusions(const Trial& truth, const Trial& filled, const KnockoutMask& mask,
                               const std::vector<std::uint8_t>& beyond = {});

struct OcclusionOptions {
  std::vector<std::string> methods;  // registered names, in table order
  std::uint64_t seed = 1;            // base of OcclusionSeed
  std::size_t combinations = 1;      // moves (offset, permutation) per recording × complete trial
};
std::vector<std::string> ValidateOcclusionOptions(const OcclusionOptions& options);

struct OcclusionRun {
  std::string recording, trial, method;
  std::size_t combination = 0;
  std::uint64_t seed = 0;  // OcclusionSeed(options.seed, recording, trial, combination)
  std::size_t offset = 0;
  bool joined = false;
  OcclusionScore score;
  double seconds = 0.0;    // wall clock of Fill
};

struct OcclusionResult {
  std::vector<OcclusionRun> runs;  // by combination, then method (options order)
  // A method that refused the trial (it counts as filling nothing), or a move skipped because it removes no sample.
  std::vector<std::string> notes;
  bool cancelled = false;
};

// Moves the recording's occlusions onto the complete trial (MoveOcclusions) once per combination and fills the
// result with every method. No calibration trial is given: a user filling a real recording has none. A move whose
// mask removes no sample (its window and permutation took only markers the recording measures throughout) is
// skipped with a note, and the other moves and pairs still count. Throws what MoveOcclusions throws otherwise, and
// Error(kInvalidOptions) when ValidateOcclusionOptions fails.
OcclusionResult RunOcclusions(const Trial& recording, std::string_view recording_name, const Trial& complete,
                              std::string_view trial_name, const OcclusionOptions& options, Progress& progress);

// Aggregate over a set of runs: means over fills (RMSE over the fills that filled something), implausible samples
// summed, the worst error and the slowest fill.
struct OcclusionSummary {
  std::size_t fills = 0, fills_with_rmse = 0;
  double mean_rmse_mm = 0.0;                // NaN when no fill filled anything
  double mean_coverage = 0.0;
  double mean_coverage_supported = 0.0;     // over the fills whose masks leave supported frames; NaN if none
  double mean_coverage_fillable = 0.0;      // over the fills whose masks leave fillable samples; NaN if none
  std::size_t implausible = 0;
  double worst_error_mm = 0.0;
  double mean_seconds = 0.0, max_seconds = 0.0;
};
OcclusionSummary SummariseOcclusions(const std::vector<const OcclusionRun*>& runs);

}  // namespace gapfill
