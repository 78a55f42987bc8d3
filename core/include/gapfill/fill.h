// Filling gaps: options, the report, the method registry and the one entry point Fill().
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/gaps.h"
#include "gapfill/trial.h"

namespace gapfill {

// Every option of every method, with its default. Lengths are in millimetres and converted to the trial's units
// by the methods. The table returned by OptionTable() documents each field for the CLI (--set) and the page.
struct FillOptions {
  std::string method = "gomes2021";

  // --- gomes2021: Gomes, Guimarães & Silva 2021 -------------------------------------------------------------
  int max_auxiliary_markers = 6;            // a_thr, §3.1.1
  double auxiliary_distance_sd_mm = 30.0;   // d_thr = 3 cm, §3.1.1
  double ukf_alpha = 0.1;                   // §3.1.2
  double ukf_beta = 2.0;                    // §3.1.2
  double ukf_kappa = 0.0;                   // §3.1.2
  double measurement_error_mm = 0.5;        // ε, Eq. 4
  bool bidirectional = true;                // §3.3/§4.3: fill each gap forward and backward and fuse
  double fusion_steepness = 10.0;           // slope of the sigmoid weight across a gap (in units of gap length)
  // The information rule: a pass estimates a missing sample only in a frame where a marker of A_i is measured, or
  // within this many seconds of the marker's own last measured sample in the pass direction (pure extrapolation
  // by the filter and the joint problem beyond it is not written). docs/algorithm.md, "What the data support".
  double extrapolation_horizon_s = 0.5;

  // --- comparators -------------------------------------------------------------------------------------------
  int max_gap_frames = 0;                   // gaps longer than this stay missing (0: no limit), as in Nexus
  int rigid_donors = 3;                     // rigid: how many donor markers (at least 3)
  double pca_variance = 0.99;               // pca: share of the summed singular values the kept components
                                            // reach (Gløersen & Federolf 2016's MinCumSV)

  // --- every method: what the data support (Fill()'s guard; docs/algorithm.md, "What the data support") --------
  // In a frame where no marker at all is measured nothing constrains a fill; such frames are filled only inside a
  // whole-body drop-out of at most this many seconds with the marker's own samples on both sides, by cubic
  // interpolation between them (as Nexus and QTM bound their interpolating fills), never by extrapolation.
  double dropout_interpolation_s = 0.1;
  // A filled sample must not move faster than this factor times the fastest the marker moved between two
  // measured samples of the trial (between the sample and the nearest kept sample before or after it).
  double plausibility_speed_factor = 2.0;
  // A filled sample none of whose marker's steadiest partners is measured in its frame is kept only within this
  // many seconds of the marker's own measured samples: nothing but the marker's own motion then ties it to the
  // body, and an arm or a leg swings hundreds of millimetres in half a second.
  double partnerless_horizon_s = 0.2;

  // --- auto --------------------------------------------------------------------------------------------------
  std::string auto_methods = "rigid,gomes2021_rigid,pca";  // candidates, comma-separated (docs/results.md: why)
  int auto_trials = 3;                      // knock-out trials per gap shape when estimating each method's error
  unsigned auto_seed = 1;
};

// Describes one field of FillOptions for the CLI (--set name=value) and the page (defaults come from here).
struct OptionInfo {
  std::string name;         // as in FillOptions, e.g. "max_auxiliary_markers"
  std::string type;         // "int", "double", "bool", "string"
  std::string methods;      // which methods read it, e.g. "gomes2021" or "all"
  std::string description;  // one line, with the paper's symbol and section where there is one
  std::string default_value;
};
const std::vector<OptionInfo>& OptionTable();

// Sets a field from text. Throws Error(kInvalidOptions) for an unknown name or a value that does not parse:
// "option max_auxiliary_markers: 'six' is not an integer".
void SetOption(FillOptions& options, std::string_view name, std::string_view value);
std::string GetOption(const FillOptions& options, std::string_view name);

// Every rule an option breaks, one message each naming the field, its value and the rule:
// "max_auxiliary_markers = 0: must be at least 1". Empty when the options are valid.
std::vector<std::string> ValidateOptions(const FillOptions& options);

enum class GapStatus { kFilled, kPartlyFilled, kNotFilled };
std::string_view GapStatusName(GapStatus status);  // "filled", "partly filled", "not filled"

// A run of frames of a gap left missing, and why (one reason for the whole run).
struct LeftStretch {
  std::size_t first = 0, last = 0;  // frame indices, inclusive, as Gap
  std::string reason;
};

struct GapReport {
  Gap gap;
  std::string method;               // the method that filled it ("auto" reports the one it chose)
  GapStatus status = GapStatus::kNotFilled;
  std::size_t filled_samples = 0;
  // Why it is not (fully) filled: each reason once, after every stretch it left ("frames 442-445 and 463-464: …");
  // empty when filled. `left` has the stretches one by one.
  std::string reason;
  std::vector<LeftStretch> left;    // the stretches left missing, in frame order; empty when filled
  double estimated_error_mm = std::numeric_limits<double>::quiet_NaN();  // auto: expected RMSE; NaN otherwise
  // The method's own estimate of each filled sample's error: one value per frame of the gap (index f - gap.first),
  // the expected distance between the filled and the true position as a 1-σ figure in mm (docs/algorithm.md,
  // "Uncertainty"); NaN where the frame was left missing or the method has no estimate for it. Empty when the
  // method estimates nothing.
  std::vector<double> sigma_mm;
};

struct FillReport {
  std::string method;
  std::vector<GapReport> gaps;      // one per gap of the input, in FindGaps order
  std::size_t samples_missing = 0;  // in the input
  std::size_t samples_filled = 0;
  bool cancelled = false;           // the progress callback asked to stop; the trial is returned unchanged
  double seconds = 0.0;
  std::vector<std::string> notes;   // e.g. "RBAC-1: no valid sample at all; left missing"
};

struct FillResult {
  Trial trial;
  FillReport report;
};

// Called with the fraction done in [0, 1] and the current stage ("auxiliary markers", "forward pass", ...).
// Returning false asks the fill to stop; it stops between frames.
using ProgressFn = std::function<bool(double fraction, std::string_view stage)>;

// Forwards progress to a ProgressFn at most every `interval_ms` and remembers cancellation. Methods call Update()
// once per frame (or more often); Update() returns false once the caller asked to stop.
class Progress {
 public:
  explicit Progress(ProgressFn fn = {}, double interval_ms = 50.0);
  bool Update(double fraction, std::string_view stage);
  bool cancelled() const { return cancelled_; }
  // A view of [begin, end) of the whole, for a method that runs another method or several stages.
  Progress Sub(double begin, double end);

 private:
  ProgressFn fn_;
  double interval_ms_;
  double begin_ = 0.0, end_ = 1.0;
  double last_ms_ = -1e300;
  bool cancelled_ = false;
  Progress* parent_ = nullptr;
};

// Independent pieces of one fill (auto's candidate fills), for a caller that can run them at once. A JobRunner
// calls job(k, progress) exactly once for every k in [0, weights.size()), in any order and on any threads, and
// returns when every job it started has returned; weights[k] is job k's share of the work (for the progress and,
// on threads, for starting the heaviest first). A job writes only what is its own (slot k) and reports through its
// `progress` (fraction of that job, stage; false: stop and return); the runner forwards to `progress` (fraction
// of all the jobs) from one thread at a time, so a method may let it update its own Progress. The runner returns
// false when any progress returned false (the fill is cancelled), and rethrows a job's exception once the jobs it
// started have returned. Whatever the runner, the fill gives the same bits: a method merges the jobs' slots in
// index order.
using Job = std::function<void(std::size_t k, const ProgressFn& progress)>;
using JobRunner =
    std::function<bool(const std::vector<double>& weights, const Job& job, const ProgressFn& progress)>;
// The runner Fill() uses when given none: the jobs in index order, on the calling thread.
bool RunJobsInOrder(const std::vector<double>& weights, const Job& job, const ProgressFn& progress);

// What a registered method receives. It writes coordinates into `trial` for the missing samples it fills and sets
// their state to kFilled; it must not touch measured samples (Fill() checks). For a gap it leaves (partly)
// missing it may say why in `reasons` (index = index into `gaps`), and for stretches of it in `stretches`
// (same index; a frame of no stretch takes the gap's reason).
struct MethodContext {
  const FillOptions& options;
  const Trial* calibration;             // a separate gap-free trial with the same labels, or nullptr
  const std::vector<Gap>& gaps;         // FindGaps(trial) before the method ran
  std::vector<std::string>& reasons;    // same size as gaps, initially empty
  std::vector<std::vector<LeftStretch>>& stretches;  // same size as gaps, initially empty
  std::vector<std::string>& chosen;     // same size as gaps; a method that picks per gap (auto) names its choice
  std::vector<double>& estimated_error_mm;  // same size as gaps; NaN unless the method estimates errors
  // Same size as gaps; a method that estimates each sample's uncertainty writes GapReport::sigma_mm's values here
  // (one per frame of the gap); left empty otherwise. Frames the guard empties become NaN.
  std::vector<std::vector<double>>& sigma_mm;
  std::vector<std::string>& notes;
  Progress& progress;
  JobRunner jobs = RunJobsInOrder;  // how the method's independent pieces may run (see JobRunner)
};
using FillMethod = std::function<void(Trial& trial, MethodContext& context)>;

struct MethodInfo {
  std::string name;
  std::string description;  // one line for --help and the page
  FillMethod run;
  bool fills_edges = false; // can it fill gaps touching the first or last frame?
  // Is its σ (GapReport::sigma_mm) measured against the trial's own data (its model checked where the truth is
  // known), rather than a solver's variance? The guard then lets one partner's distance confirm it (rule 6).
  bool sigma_checked = false;
};

// Every built-in method, in a fixed order (the list lives in src/fill/registry.cc; the core has no mutable
// globals, so there is no run-time registration).
const std::vector<MethodInfo>& Methods();
const MethodInfo* FindMethod(std::string_view name);

// Fills every gap of `trial` it can with options.method. Throws Error(kInvalidOptions) when ValidateOptions fails
// or the calibration trial's labels differ. Guarantees, whatever the method does: measured samples come out
// bit-identical, no NaN or infinity is written (such an estimate is left missing, with a reason), nothing
// implausible is written (the guard of docs/algorithm.md, "What the data support": frames where no marker is
// measured only by a brief interpolation; no sample outside the measured volume by more than 10 % of its
// diagonal, away from the marker's steadiest partners beyond their observed distances, or faster than the
// marker ever moved times plausibility_speed_factor), the report has one entry per input gap that says which
// frames were left and why, and the same input gives the same output bits. `jobs` runs the method's independent
// pieces (empty: RunJobsInOrder); the result does not depend on it.
FillResult Fill(const Trial& trial, const FillOptions& options, const ProgressFn& progress = {},
                const Trial* calibration = nullptr, const JobRunner& jobs = {});

}  // namespace gapfill
