#include "passes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fill/comparators/comparator_util.h"
#include "fill/running_stats.h"
#include "frame_problem.h"
#include "reconstruction_sets.h"

namespace gapfill::gomes {
namespace {

// The statistics of one ordered pair (i, j), j ∈ A_i, over the frames processed so far in the pass.
struct PairStats {
  RunningStats distance;  // d_ij: μ_dij(f), σ_dij(f) (Eq. 5)
  RunningStats ratio;     // ‖v_i‖/‖v_j‖: μ_vi/vj(f), σ_vi/vj(f) (Eqs. 6, 8)
  RunningStats miss2;     // ‖m_i(f) − pp_i(f)‖² of Eq. 7 at frames where i was measured: the movement equation's
                          // own error, which floors Eq. 8's scale (see docs/algorithm.md, principle 2)
};

Eigen::Vector3d Point(const std::vector<double>& xyz, std::size_t sample) {
  return Eigen::Vector3d(xyz[3 * sample], xyz[3 * sample + 1], xyz[3 * sample + 2]);
}

// Whether some principle-1 residual at x is beyond |z₁| = 3, where erf has flattened (|r| > erf(3/√2)).
bool HasSaturatedDistance(const FrameProblem& problem, const Eigen::VectorXd& x, std::vector<double>& r) {
  r.resize(problem.RawResidualCount());
  problem.RawResiduals(x.data(), r.data(), nullptr);
  for (std::size_t k = 0; k < problem.distances.size(); ++k)
    if (std::abs(r[2 * k]) > 0.9973002039367398) return true;
  return false;
}

constexpr std::size_t kNoFrame = static_cast<std::size_t>(-1);

// The fourth principle of gomes2021_rigid for marker i at frame f: the donors are the markers of A_i known at f
// (measured, or solved earlier at f, and not a variable of this problem: `usable`) and present at the reference
// frame `ref` (i's last measured frame in the pass); with at least three of them, not on a line, their
// least-squares rigid motion from ref to f (Kabsch) carries i's position at ref to q_i(f). The term's scale is the
// donors' own misfit (RMS of |R·d(ref) + t − d(f)|, how far from rigid they moved), with the error of the four
// or more positions involved, ε·√2, added in quadrature. Returns false (no term) when there are too few donors.
template <typename Usable>
bool RigidPrediction(const std::vector<double>& xyz, const std::vector<std::uint8_t>& present, std::size_t n,
                     std::size_t i, std::size_t f, std::size_t ref, const std::vector<std::size_t>& aux_i,
                     double eps, Usable usable, Eigen::MatrixX3d& from, Eigen::MatrixX3d& to, RigidTerm& term) {
  if (ref == kNoFrame) return false;
  std::size_t k = 0;
  from.resize(static_cast<Eigen::Index>(aux_i.size()), 3);
  to.resize(static_cast<Eigen::Index>(aux_i.size()), 3);
  for (std::size_t j : aux_i) {
    if (!usable(j) || !present[f * n + j] || !present[ref * n + j]) continue;
    from.row(static_cast<Eigen::Index>(k)) = Point(xyz, ref * n + j).transpose();
    to.row(static_cast<Eigen::Index>(k)) = Point(xyz, f * n + j).transpose();
    ++k;
  }
  if (k < 3) return false;
  from.conservativeResize(static_cast<Eigen::Index>(k), 3);
  to.conservativeResize(static_cast<Eigen::Index>(k), 3);
  if (comparators::SpreadAcrossLine(from) < 2.0 * eps) return false;  // the rotation about the line is free
  const comparators::RigidMotion motion = comparators::FitRigidMotion(from, to);
  double misfit2 = 0.0;
  for (Eigen::Index r = 0; r < from.rows(); ++r)
    misfit2 += (motion.Apply(from.row(r).transpose()) - to.row(r).transpose()).squaredNorm();
  term.target = motion.Apply(Point(xyz, ref * n + i));
  term.scale = std::sqrt(misfit2 / static_cast<double>(k) + 2.0 * eps * eps);
  return true;
}

}  // namespace

std::vector<std::vector<std::size_t>> PassParts(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux) {
  const std::size_t n = trial.markers();
  std::vector<std::uint8_t> missing(n, 0);
  for (std::size_t s = 0; s < trial.frames * n; ++s)
    if (trial.state[s] == SampleState::kMissing) missing[s % n] = 1;
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!missing[i]) continue;
    for (std::size_t j : aux[i]) {
      if (!missing[j]) continue;
      const std::size_t ri = root(i), rj = root(j);
      if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);  // a root is its part's smallest marker
    }
  }
  std::vector<std::vector<std::size_t>> by_root(n);
  for (std::size_t i = 0; i < n; ++i)
    if (missing[i]) by_root[root(i)].push_back(i);
  std::vector<std::vector<std::size_t>> parts;
  for (auto& p : by_root)
    if (!p.empty()) parts.push_back(std::move(p));
  return parts;
}

double BackwardWeight(std::size_t frame, const Gap& gap, double steepness) {
  const double t = gap.length() > 1 ? static_cast<double>(frame - gap.first) / static_cast<double>(gap.length() - 1)
                                    : 0.5;
  // (σ(t) − σ(0)) / (σ(1) − σ(0)) with σ(u) = 1 / (1 + e^(−k(u − ½))), written with tanh so that the ends and the
  // middle come out exact: σ(u) = ½ + ½ tanh(k(u − ½)/2).
  return 0.5 + 0.5 * std::tanh(steepness * (t - 0.5) / 2.0) / std::tanh(steepness / 4.0);
}

SolveSummary SolveFrameProblem(FrameSolver& solver, const FrameProblem& problem, Eigen::VectorXd& x,
                               FrameProblem& distance_only, std::vector<double>& scratch, SolveTrace* trace) {
  // The paper starts from the UKF prediction. Its objective is not convex (erf saturates beyond a few σ and
  // soft-L1 is concave in |r|), and a prediction that has drifted a few σ_dij sits in a local minimum
  // where the distances no longer pull (docs/algorithm.md). So where the solution leaves a distance more
  // than 3σ_dij off, a second start: the minimiser of the distance principles alone, with z₁ in place of
  // erf(z₁/√2) so that they pull from any distance (Eqs. 5, 9), from the same prediction; then the full
  // problem from there. The lower full cost wins (ties: the first), which is the paper's objective minimised
  // better, not a different objective.
  std::vector<Eigen::VectorXd>* const record = solver.iterates;
  std::vector<Eigen::VectorXd> second;
  if (trace) {
    *trace = SolveTrace();
    solver.iterates = &trace->iterates;
  }
  const Eigen::VectorXd start = x;
  SolveSummary s = solver.Solve(problem, x);
  if (trace) {
    trace->initial_cost = s.initial_cost;
    trace->final_cost = s.final_cost;
  }
  if (!problem.motions.empty() && problem.principle2 && HasSaturatedDistance(problem, x, scratch)) {
    distance_only.variables = problem.variables;
    distance_only.unbounded_distances = true;
    distance_only.principle1 = problem.principle1;
    distance_only.principle3 = problem.principle3;
    distance_only.distances = problem.distances;
    distance_only.motions.clear();
    Eigen::VectorXd y = start;
    if (trace) solver.iterates = &second;
    const SolveSummary s0 = solver.Solve(distance_only, y);
    if (trace && !second.empty()) second.pop_back();  // the full solve records its start, s0's last iterate, again
    const SolveSummary s1 = solver.Solve(problem, y);
    if (s1.final_cost < s.final_cost) {
      x = y;
      s.variance = s1.variance;
      if (trace) {
        trace->iterates.swap(second);
        trace->second_start_won = true;
        trace->final_cost = s1.final_cost;
      }
    }
    if (trace) trace->second_start_tried = true;
    s.iterations += s0.iterations + s1.iterations;
  }
  solver.iterates = record;
  return s;
}

namespace {

// One pass (passes.h): its state as members, its stages as methods in the order of §3.2–§3.3 for each frame f.
//   Predict               every participating filter's prediction, and who is known, to estimate or unavailable
//   BuildFrameProblem     the terms of one joint group's problem (Eqs. 5–9, and the fourth principle)
//   Solve                 its minimisation from the UKF prediction (SolveFrameProblem), written into the pass
//   AccumulateStatistics  frame f joins the pair statistics (Eqs. 5, 6, 8), used from the next frame on
//   UpdateFilters         every present marker's filter takes position, velocity and acceleration (§3.1.2)
class Pass {
 public:
  Pass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
       const PassSettings& settings, SharedGain& gain, PassResult& result, PassObserver* observer);
  // Frames from the first of the direction through stop_frame; progress over [0, 1], false when it asks to stop.
  bool Run(std::size_t stop_frame, Progress& progress, std::string_view stage);

 private:
  bool Predict(std::size_t f);
  void BuildFrameProblem(std::size_t f, const std::vector<std::size_t>& group);
  void Solve(std::size_t f, const std::vector<std::size_t>& group);
  void AccumulateStatistics(std::size_t f);
  void UpdateFilters(std::size_t f);

  // The information rule (PassSettings::horizon_frames): may the pass estimate missing marker m at frame f?
  bool Supported(std::size_t m, std::size_t f) const;
  PairStats& PairOf(std::size_t i, std::size_t j);
  const ReconstructionSet& SetOf(std::size_t m) const;
  int VariableOf(const std::vector<std::size_t>& group, std::size_t m) const;

  const Trial& trial_;
  const std::vector<std::vector<std::size_t>>& aux_;
  const PassSettings& settings_;
  SharedGain& gain_;
  PassResult& result_;
  PassObserver* const observer_;
  const std::size_t frames_, n_;
  const bool forward_;
  const double eps_, dt_;
  // The frame before f in the pass direction, while f is processed (has_prev_: f is not the pass's first frame).
  bool has_prev_ = false;
  std::size_t prev_ = 0;

  std::vector<std::uint8_t> present_;       // frames × markers: measured, or estimated earlier in the pass
  std::vector<std::uint8_t> any_measured_;  // does frame f hold a measured sample of any marker?
  // The markers this pass estimates (settings.part, or every marker with a missing sample): only they need a
  // filter, pair statistics and problems; a marker never missing is only ever read where it was measured.
  std::vector<std::size_t> estimated_markers_;
  // Pair statistics, A_i's pairs stored contiguously: pair (i, aux[i][k]) is first_pair_[i] + k.
  std::vector<std::size_t> first_pair_;
  std::vector<PairStats> pairs_;

  std::vector<MarkerFilter> filters_;
  std::vector<Eigen::Vector3d> velocity_, prediction_;
  std::vector<std::uint8_t> has_velocity_, solved_;
  // Variance of each marker's position at the previous frame of the pass: 0 where measured, the solve's
  // (largest-direction) variance where estimated; it widens Eq. 8's scale, since pp_i starts from that position.
  std::vector<double> variance_, variance_now_;
  // Each marker's last measured frame so far in the pass: the information rule's horizon counts from it, and it is
  // the reference of gomes2021_rigid's fourth principle.
  std::vector<std::size_t> last_measured_;
  std::vector<MarkerAt> at_;
  std::vector<ReconstructionSet> sets_;

  // Workspaces of one frame problem: its terms, which marker each distance and motion term reads (for observers),
  // the initial guess and solution, the solver's.
  FrameSolver solver_;
  FrameProblem problem_, distance_only_;
  std::vector<std::size_t> distance_markers_;
  std::vector<MotionDonor> donors_;
  Eigen::VectorXd x_, start_;
  std::vector<double> scratch_;
  Eigen::MatrixX3d rigid_from_, rigid_to_;
  SolveTrace trace_;
};

Pass::Pass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
           const PassSettings& settings, SharedGain& gain, PassResult& result, PassObserver* observer)
    : trial_(trial),
      aux_(aux),
      settings_(settings),
      gain_(gain),
      result_(result),
      observer_(observer),
      frames_(trial.frames),
      n_(trial.markers()),
      forward_(direction == Direction::kForward),
      eps_(settings.measurement_error),
      dt_(settings.dt) {
  const std::size_t frames = frames_, n = n_;
  result_.xyz = trial.xyz;
  result_.estimated.assign(frames * n, 0);
  result_.variance.assign(frames * n, std::numeric_limits<double>::quiet_NaN());
  result_.counters = {};
  present_.resize(frames * n);
  for (std::size_t s = 0; s < frames * n; ++s) present_[s] = trial.state[s] != SampleState::kMissing;
  any_measured_.assign(frames, 0);
  for (std::size_t s = 0; s < frames * n; ++s) any_measured_[s / n] |= present_[s];
  std::vector<std::uint8_t> active(n, 0);
  if (settings.part.empty()) {
    for (std::size_t s = 0; s < frames * n; ++s) active[s % n] |= !present_[s];
  } else {
    for (std::size_t m = 0; m < n && m < settings.part.size(); ++m) active[m] = settings.part[m] != 0;
  }
  for (std::size_t m = 0; m < n; ++m)
    if (active[m]) estimated_markers_.push_back(m);
  first_pair_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) first_pair_[i + 1] = first_pair_[i] + aux[i].size();
  pairs_.resize(first_pair_[n]);
  filters_.resize(n);
  velocity_.assign(n, Eigen::Vector3d::Zero());
  prediction_.resize(n);
  has_velocity_.assign(n, 0);
  solved_.assign(n, 0);
  variance_.assign(n, 0.0);
  variance_now_.assign(n, 0.0);
  last_measured_.assign(n, kNoFrame);
  at_.resize(n);
}

bool Pass::Supported(std::size_t m, std::size_t f) const {
  if (!any_measured_[f]) return false;
  for (std::size_t j : aux_[m])
    if (trial_.state[f * n_ + j] != SampleState::kMissing) return true;
  if (last_measured_[m] == kNoFrame) return false;
  const std::size_t since = f > last_measured_[m] ? f - last_measured_[m] : last_measured_[m] - f;
  return since <= settings_.horizon_frames;
}

PairStats& Pass::PairOf(std::size_t i, std::size_t j) {
  for (std::size_t k = 0; k < aux_[i].size(); ++k)
    if (aux_[i][k] == j) return pairs_[first_pair_[i] + k];
  return pairs_[first_pair_[i]];  // unreachable: R_i(f) ⊆ A_i
}

const ReconstructionSet& Pass::SetOf(std::size_t m) const {
  for (const auto& s : sets_)
    if (s.marker == m) return s;
  return sets_.front();  // unreachable
}

int Pass::VariableOf(const std::vector<std::size_t>& group, std::size_t m) const {
  for (std::size_t v = 0; v < group.size(); ++v)
    if (group[v] == m) return static_cast<int>(v);
  return -1;
}

bool Pass::Run(std::size_t stop_frame, Progress& progress, std::string_view stage) {
  const std::size_t count = forward_ ? stop_frame + 1 : frames_ - stop_frame;
  for (std::size_t step = 0; step < count; ++step) {
    const std::size_t f = forward_ ? step : frames_ - 1 - step;
    has_prev_ = step > 0;
    prev_ = forward_ ? f - 1 : f + 1;
    if (!progress.Update(static_cast<double>(step) / static_cast<double>(count), stage)) return false;
    ++result_.counters.frames;
    // The frame's problems (§3.2): condition-1 markers alone, then the joint groups.
    if (Predict(f)) {
      sets_.clear();
      for (std::size_t m : estimated_markers_)
        if (at_[m] == MarkerAt::kToEstimate) sets_.push_back(SelectReconstructionMarkers(m, aux_[m], at_));
      for (const auto& group : JointProblems(sets_)) {
        BuildFrameProblem(f, group);
        Solve(f, group);
      }
    }
    AccumulateStatistics(f);
    variance_.swap(variance_now_);
    for (std::size_t m : estimated_markers_)
      if (trial_.state[f * n_ + m] != SampleState::kMissing) last_measured_[m] = f;
    UpdateFilters(f);
  }
  return progress.Update(1.0, stage);
}

// Who is what at f, and every participating filter's prediction (FilterPy: predict before update). A marker
// outside the part is known where measured and unavailable elsewhere (no marker of the part has it in its A_i
// then: PassParts). Returns whether some marker is to be estimated at f.
bool Pass::Predict(std::size_t f) {
  const std::size_t n = n_;
  const Eigen::Matrix3d& transition = gain_.Transition();
  bool any_missing = false;
  for (std::size_t m = 0; m < n; ++m) at_[m] = present_[f * n + m] ? MarkerAt::kKnown : MarkerAt::kUnavailable;
  for (std::size_t m : estimated_markers_) {
    if (!present_[f * n + m] && filters_[m].started()) {
      if (Supported(m, f)) {
        at_[m] = MarkerAt::kToEstimate;
      } else {  // nothing here supports an estimate: the marker drops out until its next measured sample
        filters_[m] = MarkerFilter();
        has_velocity_[m] = 0;
      }
    }
    if (at_[m] != MarkerAt::kUnavailable) prediction_[m] = filters_[m].Predict(transition);
    any_missing = any_missing || at_[m] == MarkerAt::kToEstimate;
    solved_[m] = 0;
    variance_now_[m] = 0.0;
  }
  return any_missing;
}

// The problem of one joint group at f into problem_, its initial guess into x_ (and start_).
void Pass::BuildFrameProblem(std::size_t f, const std::vector<std::size_t>& group) {
  const std::size_t n = n_, prev = prev_;
  const double eps = eps_;
  problem_.variables = static_cast<int>(group.size());
  problem_.distances.clear();
  problem_.motions.clear();
  problem_.rigids.clear();
  distance_markers_.clear();
  donors_.clear();
  x_.resize(3 * static_cast<Eigen::Index>(group.size()));
  for (std::size_t v = 0; v < group.size(); ++v) {
    const std::size_t i = group[v];
    x_.segment<3>(3 * v) = prediction_[i];  // initial guess: the UKF prediction (§3.2.2)
    const ReconstructionSet& r = SetOf(i);
    // Principles 1 and 3 (Eqs. 5, 9): one term per j ∈ R_i(f) with statistics so far.
    for (std::size_t j : r.markers) {
      const PairStats& p = PairOf(i, j);
      if (p.distance.count() < 1.0 || !(p.distance.mean() > 0.0)) continue;
      PointRef ref;
      ref.variable = VariableOf(group, j);
      if (ref.variable < 0)  // measured, or solved this frame, or else the filter's prediction
        ref.position = present_[f * n + j] ? Point(result_.xyz, f * n + j) : prediction_[j];
      problem_.distances.push_back({static_cast<int>(v), ref, p.distance.mean(), std::max(p.distance.sd(), eps)});
      distance_markers_.push_back(j);
    }
    // Principle 2 (Eqs. 6–8): h ∈ R_i(f) with the lowest σ_vi/vh(f) among those whose position at f is known
    // before this solve (a marker solved in this same problem has no velocity yet).
    if (!has_prev_) continue;
    const PairStats* best = nullptr;
    std::size_t h = 0;
    for (std::size_t j : r.markers) {
      if (VariableOf(group, j) >= 0 || !present_[prev * n + j]) continue;
      if (at_[j] == MarkerAt::kToEstimate && !solved_[j]) continue;
      const PairStats& p = PairOf(i, j);
      if (p.ratio.count() < 2.0) continue;
      if (!best || p.ratio.sd() < best->ratio.sd()) {
        best = &p;
        h = j;
      }
    }
    if (!best) continue;
    const Eigen::Vector3d step_h = Point(result_.xyz, f * n + h) - Point(result_.xyz, prev * n + h);  // v_h dt
    MotionTerm motion;
    motion.marker = static_cast<int>(v);
    motion.target = Point(result_.xyz, prev * n + i) + best->ratio.mean() * step_h;  // Eqs. 6, 7
    // ‖v_h‖·σ_vi/vh·dt (Eq. 8), floored by the RMS error the movement equation made when i was measured and by
    // the measurement error of pp_i itself: three positions known to ε each, so ε·√(1 + 2μ²).
    const double mu = best->ratio.mean();
    const double own = std::max({step_h.norm() * best->ratio.sd(), std::sqrt(best->miss2.mean()),
                                 eps * std::sqrt(1.0 + 2.0 * mu * mu)});
    motion.scale = std::sqrt(own * own + std::min(variance_[i], 1e8 * eps * eps));
    problem_.motions.push_back(motion);
    donors_.push_back({h, best->ratio.mean(), best->ratio.sd(), step_h});
  }
  // The fourth principle (gomes2021_rigid); where it exists its prediction is also the initial guess.
  for (std::size_t v = 0; settings_.rigid_principle && v < group.size(); ++v) {
    RigidTerm rigid;
    rigid.marker = static_cast<int>(v);
    const auto usable = [&](std::size_t j) { return VariableOf(group, j) < 0; };
    if (!RigidPrediction(result_.xyz, present_, n, group[v], f, last_measured_[group[v]], aux_[group[v]], eps,
                         usable, rigid_from_, rigid_to_, rigid))
      continue;
    problem_.rigids.push_back(rigid);
    x_.segment<3>(3 * v) = rigid.target;
  }
  start_ = x_;
}

// Minimises problem_ from x_, tells the observer, and writes the group's estimates into the pass.
void Pass::Solve(std::size_t f, const std::vector<std::size_t>& group) {
  const std::size_t n = n_;
  const bool traced = observer_ && observer_->Traces(f, group);
  const bool solved = problem_.RawResidualCount() != 0;
  if (!solved) {
    result_.counters.kalman_only += group.size();  // §6.3: no helper marker, the filter's prediction stands
    for (std::size_t i : group) variance_now_[i] = 0.0;
  } else {  // the UKF prediction as the start, and a second start where it is needed (SolveFrameProblem)
    const SolveSummary s = SolveFrameProblem(solver_, problem_, x_, distance_only_, scratch_,
                                             traced ? &trace_ : nullptr);
    ++result_.counters.problems;
    result_.counters.variables += group.size();
    result_.counters.iterations += static_cast<std::size_t>(s.iterations);
    for (std::size_t v = 0; v < group.size(); ++v) variance_now_[group[v]] = s.variance[v];
  }
  if (observer_)
    observer_->Solved({f, group, sets_, problem_, distance_markers_, donors_, start_, x_, solved,
                       solved && traced ? &trace_ : nullptr});
  for (std::size_t v = 0; v < group.size(); ++v) {
    const std::size_t i = group[v], s = f * n + i;
    Eigen::Vector3d p = x_.segment<3>(3 * v);
    if (!p.allFinite()) p = prediction_[i];
    if (!p.allFinite()) {  // nothing usable: the marker drops out until its next valid sample
      filters_[i] = MarkerFilter();
      has_velocity_[i] = 0;
      continue;
    }
    for (int k = 0; k < 3; ++k) result_.xyz[3 * s + k] = p[k];
    present_[s] = 1;
    result_.estimated[s] = 1;
    if (solved) result_.variance[s] = variance_now_[i];
    solved_[i] = 1;
  }
}

// Frame f joins the statistics of the frames "processed so far" (used from the next frame on).
void Pass::AccumulateStatistics(std::size_t f) {
  const std::size_t n = n_, prev = prev_;
  for (std::size_t i : estimated_markers_) {
    if (!present_[f * n + i]) continue;
    const Eigen::Vector3d pi = Point(result_.xyz, f * n + i);
    const bool moved_i = has_prev_ && present_[prev * n + i];
    const Eigen::Vector3d step_i = moved_i ? Eigen::Vector3d(pi - Point(result_.xyz, prev * n + i))
                                           : Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < aux_[i].size(); ++k) {
      const std::size_t j = aux_[i][k];
      if (!present_[f * n + j]) continue;
      PairStats& p = pairs_[first_pair_[i] + k];
      p.distance.Add((pi - Point(result_.xyz, f * n + j)).norm());
      if (!moved_i || !present_[prev * n + j]) continue;
      const Eigen::Vector3d step_j = Point(result_.xyz, f * n + j) - Point(result_.xyz, prev * n + j);
      if (p.ratio.count() >= 2.0 && trial_.state[f * n + i] == SampleState::kMeasured &&
          trial_.state[prev * n + i] == SampleState::kMeasured)
        p.miss2.Add((step_i - p.ratio.mean() * step_j).squaredNorm());  // m_i(f) − pp_i(f), Eq. 7
      if (step_j.norm() < eps_) continue;  // ‖v_j‖ ≈ 0: the ratio is noise, not information
      p.ratio.Add(step_i.norm() / step_j.norm());
    }
  }
}

// Every present marker's filter is updated with position, velocity and acceleration (finite differences in the
// pass direction; 0 where the previous samples are missing), measured or estimated (§3.1.2).
void Pass::UpdateFilters(std::size_t f) {
  const std::size_t n = n_, prev = prev_;
  for (std::size_t m : estimated_markers_) {
    const std::size_t s = f * n + m;
    if (!present_[s]) {
      has_velocity_[m] = 0;
      continue;
    }
    const Eigen::Vector3d p = Point(result_.xyz, s);
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    const bool moved = has_prev_ && present_[prev * n + m];
    if (moved) {
      v = (p - Point(result_.xyz, prev * n + m)) / dt_;
      if (has_velocity_[m]) a = (v - velocity_[m]) / dt_;
    }
    filters_[m].Update(gain_, p, v, a);
    velocity_[m] = v;
    has_velocity_[m] = moved;
  }
}

}  // namespace

bool PassProbe::Traces(std::size_t f, const std::vector<std::size_t>& group) {
  return f == frame && std::find(group.begin(), group.end(), marker) != group.end();
}

void PassProbe::Solved(const ObservedProblem& seen) {
  if (!Traces(seen.frame, seen.group)) return;
  reached = true;
  group = seen.group;
  variable = 0;
  for (std::size_t v = 0; v < group.size(); ++v)
    if (group[v] == marker) variable = static_cast<int>(v);
  for (const auto& s : seen.sets)
    if (s.marker == marker) set = s;
  problem = seen.problem;
  distance_markers = seen.distance_markers;
  donors = seen.donors;
  start = seen.start;
  solution = seen.solution;
  solved = seen.solved;
  if (seen.trace) trace = *seen.trace;
}

bool RunPass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
             std::size_t stop_frame, const PassSettings& settings, SharedGain& gain, Progress& progress,
             std::string_view stage, double begin, double end, PassResult& result, PassObserver* observer) {
  Progress sub = progress.Sub(begin, end);
  return Pass(trial, aux, direction, settings, gain, result, observer).Run(stop_frame, sub, stage);
}

}  // namespace gapfill::gomes
