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
#include "frame_problem.h"
#include "kalman.h"
#include "reconstruction_sets.h"

namespace gapfill::gomes {

enum class Direction { kForward, kBackward };

struct PassSettings {
  double dt = 1.0 / 120.0;          // s
  double measurement_error = 0.5;   // ε in the trial's units: the floor of σ_dij and of Eq. 8's scale; per-frame
                                    // displacements below it give no velocity ratio (§3.2.2)
  // gomes2021_rigid's fourth principle (a RigidTerm per estimated marker, docs/algorithm.md): off for gomes2021.
  bool rigid_principle = false;
  // The information rule (docs/algorithm.md, "What the data support"): a missing marker is estimated at frame f
  // only when some marker is measured at f and either a marker of A_i is measured at f or f is at most this many
  // frames past the marker's own last measured sample in the pass direction. Otherwise the marker drops out of
  // the pass (its filter forgotten) until its next measured sample: the filter alone would extrapolate without
  // bound, and a joint problem among estimated markers only carries their drift.
  std::size_t horizon_frames = static_cast<std::size_t>(-1);
  // The markers the pass estimates, 1 per marker: a union of parts (PassParts), or empty for every marker with a
  // missing sample. Only these markers get a filter and pair statistics; the others are read where measured.
  std::vector<std::uint8_t> part;
};

// The parts of a pass: the markers with a missing sample, grouped so that a marker's estimates depend only on the
// markers of its own part. Marker i depends on j when j ∈ A_i and j has a missing sample (i's problems read j's
// estimates, its statistics and donors j's positions); everything else a pass computes for i (its filter, its
// pair statistics, its problems, the order of its problems within a frame) reads only i, A_i and measured
// samples. So a pass run over a union of parts gives each of their markers what the whole pass gives it, bit for
// bit, and the parts of a trial are independent chunks of its passes. Each part ascending; parts ordered by their
// first marker.
std::vector<std::vector<std::size_t>> PassParts(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux);

// Counters for benchmarks and tests (deterministic: no clocks).
struct PassCounters {
  std::size_t frames = 0, problems = 0, variables = 0, iterations = 0, kalman_only = 0;
};

struct PassResult {
  std::vector<double> xyz;             // frames × markers × 3, as Trial::xyz: measured, else estimated, else 0
  std::vector<std::uint8_t> estimated; // frames × markers: 1 where this pass estimated a missing sample
  // frames × markers: where this pass estimated a sample by a solve, the solve's variance of it along its least
  // constrained direction (SolveSummary::variance, the trial's units², +inf where a direction was left free); NaN
  // elsewhere, also where no residual existed and the filter's prediction stood (§6.3). Uncalibrated: Fuse makes
  // it a per-sample σ (docs/algorithm.md, "Uncertainty").
  std::vector<double> variance;
  PassCounters counters;
};

// What a pass's solve of one frame problem went through, for the explain API: the iterates of the start that won
// (the UKF prediction first; after a winning second start, those of the distance-only solve and then of the full
// problem from its minimiser), and whether the second start was tried and won.
struct SolveTrace {
  std::vector<Eigen::VectorXd> iterates;
  bool second_start_tried = false, second_start_won = false;
  double initial_cost = 0.0, final_cost = 0.0;  // ½ Σ ρ(‖block‖²) of `problem` at the start and at the result
};

// Minimises a frame problem from the initial guess in x (replaced by the result) as RunPass does (§3.2.2 and the
// second start of docs/algorithm.md): one solve from x; then, where principle 2 has a term, principle 1 is on and
// some |z₁| > 3 at that solution, the distance principles alone (z₁ unbounded) from the same x and the full problem
// from their minimiser, the lower full cost winning (ties: the first). `distance_only` and `scratch` are
// workspaces. Returns the first solve's summary with the iterations of all solves and the winner's variances.
// `trace` (may be null) receives the record above.
SolveSummary SolveFrameProblem(FrameSolver& solver, const FrameProblem& problem, Eigen::VectorXd& x,
                               FrameProblem& distance_only, std::vector<double>& scratch, SolveTrace* trace);

// The donor of a principle-2 term (Eqs. 6–8): h, the statistics of ‖v_i‖/‖v_h‖ over the frames so far, and
// v_h(f)·dt = m_h(f) − m_h(prev).
struct MotionDonor {
  std::size_t marker = 0;
  double ratio_mean = 0.0, ratio_sd = 0.0;  // μ_vi/vh(f), σ_vi/vh(f)
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
};

// One frame problem of a pass as it was solved, for an observer (the references live until the observer returns).
struct ObservedProblem {
  std::size_t frame;
  const std::vector<std::size_t>& group;            // the problem's variable markers (variable v is group[v])
  const std::vector<ReconstructionSet>& sets;       // R_i(f) of every marker estimated at this frame (§3.2.1)
  const FrameProblem& problem;                      // every term, as solved
  const std::vector<std::size_t>& distance_markers; // j of each problem.distances[k]
  const std::vector<MotionDonor>& donors;           // h of each problem.motions[k]
  const Eigen::VectorXd& start;                     // the initial guess (UKF predictions, or rigid targets)
  const Eigen::VectorXd& solution;                  // the solver's result (the start when not solved)
  bool solved;                                      // false: no residual at all, the UKF prediction stands (§6.3)
  const SolveTrace* trace;                          // the solve's record where Traces asked for it and it solved
};

// Looks at a pass's frame problems: Solved is called once per frame problem, after its solve and before the pass
// writes the estimates. Observing changes nothing in the pass.
class PassObserver {
 public:
  virtual ~PassObserver() = default;
  // Asked before the solve: whether to record its SolveTrace for Solved (recording costs a copy per iterate).
  virtual bool Traces(std::size_t frame, const std::vector<std::size_t>& group) = 0;
  virtual void Solved(const ObservedProblem& problem) = 0;
};

// A look into one sample of a pass (the explain API): set frame and marker, pass it to RunPass, and where the pass
// estimates that sample it records the frame problem exactly as it was solved.
struct PassProbe : PassObserver {
  std::size_t frame = 0, marker = 0;     // in: the sample to look into
  bool reached = false;                  // out: the pass estimated it; the fields below are set
  std::vector<std::size_t> group;        // the problem's variable markers (variable v is group[v])
  int variable = 0;                      // the probed marker's index in `group`
  ReconstructionSet set;                 // R_i(f) of the probed marker (§3.2.1)
  FrameProblem problem;                  // every term of the problem, as solved
  std::vector<std::size_t> distance_markers;  // j of each problem.distances[k]
  std::vector<MotionDonor> donors;            // h of each problem.motions[k]
  Eigen::VectorXd start, solution;       // the initial guess (UKF predictions) and the solver's result
  bool solved = false;                   // false: no residual at all, the UKF prediction stands (§6.3)
  SolveTrace trace;                      // when solved

  bool Traces(std::size_t frame, const std::vector<std::size_t>& group) override;
  void Solved(const ObservedProblem& problem) override;
};

// Runs one pass from the first frame of `direction` through `stop_frame` (inclusive; frames beyond it cannot
// change what the pass gives up to it, so a caller stops where the last gap it needs ends). `aux` holds A_i
// (§3.1.1). Reports progress through progress.Sub(begin, end), once per frame, and returns false, at once, when
// that asks to stop. `observer` (may be null) sees every frame problem.
bool RunPass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
             std::size_t stop_frame, const PassSettings& settings, SharedGain& gain, Progress& progress,
             std::string_view stage, double begin, double end, PassResult& result, PassObserver* observer = nullptr);

// The weight of the backward estimate at `frame` of a gap (the forward one gets 1 − w): a logistic curve of the
// position t ∈ [0, 1] across the gap (t = 0 at its first frame, 1 at its last, ½ for a one-frame gap) with slope
// `steepness`, rescaled so that w(0) = 0, w(½) = ½, w(1) = 1; strictly increasing.
double BackwardWeight(std::size_t frame, const Gap& gap, double steepness);

}  // namespace gapfill::gomes
