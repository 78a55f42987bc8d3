#include "passes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "comparator_util.h"
#include "frame_problem.h"
#include "reconstruction_sets.h"

namespace gapfill::gomes {
namespace {

// Welford's running mean and population variance (ddof = 0, as numpy's std).
struct Running {
  double n = 0.0, mean = 0.0, m2 = 0.0;
  void Add(double v) {
    n += 1.0;
    const double delta = v - mean;
    mean += delta / n;
    m2 += delta * (v - mean);
  }
  double sd() const { return n > 0.0 ? std::sqrt(m2 / n) : 0.0; }
};

// The statistics of one ordered pair (i, j), j ∈ A_i, over the frames processed so far in the pass.
struct PairStats {
  Running distance;  // d_ij: μ_dij(f), σ_dij(f) (Eq. 5)
  Running ratio;     // ‖v_i‖/‖v_j‖: μ_vi/vj(f), σ_vi/vj(f) (Eqs. 6, 8)
  Running miss2;     // ‖m_i(f) − pp_i(f)‖² of Eq. 7 at frames where i was measured: the movement equation's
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

bool RunPass(const Trial& trial, const std::vector<std::vector<std::size_t>>& aux, Direction direction,
             std::size_t stop_frame, const PassSettings& settings, SharedGain& gain, Progress& progress,
             std::string_view stage, double begin, double end, PassResult& result, PassProbe* probe) {
  const std::size_t frames = trial.frames, n = trial.markers();
  const bool forward = direction == Direction::kForward;
  const double eps = settings.measurement_error, dt = settings.dt;
  result.xyz = trial.xyz;
  result.estimated.assign(frames * n, 0);
  result.counters = {};
  std::vector<std::uint8_t> present(frames * n);
  for (std::size_t s = 0; s < frames * n; ++s) present[s] = trial.state[s] != SampleState::kMissing;
  std::vector<std::uint8_t> any_measured(frames, 0);  // does frame f hold a measured sample of any marker?
  for (std::size_t s = 0; s < frames * n; ++s) any_measured[s / n] |= present[s];
  // The markers this pass estimates (settings.part, or every marker with a missing sample): only they need a
  // filter, pair statistics and problems; a marker never missing is only ever read where it was measured.
  std::vector<std::uint8_t> active(n, 0);
  if (settings.part.empty()) {
    for (std::size_t s = 0; s < frames * n; ++s) active[s % n] |= !present[s];
  } else {
    for (std::size_t m = 0; m < n && m < settings.part.size(); ++m) active[m] = settings.part[m] != 0;
  }
  std::vector<std::size_t> estimated_markers;
  for (std::size_t m = 0; m < n; ++m)
    if (active[m]) estimated_markers.push_back(m);

  // Pair statistics, A_i's pairs stored contiguously: pair (i, aux[i][k]) is first_pair[i] + k.
  std::vector<std::size_t> first_pair(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) first_pair[i + 1] = first_pair[i] + aux[i].size();
  std::vector<PairStats> pairs(first_pair[n]);
  auto pair_of = [&](std::size_t i, std::size_t j) -> PairStats& {
    for (std::size_t k = 0; k < aux[i].size(); ++k)
      if (aux[i][k] == j) return pairs[first_pair[i] + k];
    return pairs[first_pair[i]];  // unreachable: R_i(f) ⊆ A_i
  };

  std::vector<MarkerFilter> filters(n);
  std::vector<Eigen::Vector3d> velocity(n, Eigen::Vector3d::Zero()), prediction(n);
  std::vector<std::uint8_t> has_velocity(n, 0), solved(n, 0);
  // Variance of each marker's position at the previous frame of the pass: 0 where measured, the solve's
  // (largest-direction) variance where estimated; it widens Eq. 8's scale, since pp_i starts from that position.
  std::vector<double> variance(n, 0.0), variance_now(n, 0.0);
  std::vector<MarkerAt> at(n);
  std::vector<ReconstructionSet> sets;
  FrameSolver solver;
  FrameProblem problem, distance_only;
  Eigen::VectorXd x, start;
  std::vector<double> scratch;
  // Each marker's last measured frame so far in the pass: the information rule's horizon counts from it, and it is
  // the reference of gomes2021_rigid's fourth principle.
  std::vector<std::size_t> last_measured(n, kNoFrame);
  // The information rule (PassSettings::horizon_frames): may the pass estimate missing marker m at frame f?
  auto supported = [&](std::size_t m, std::size_t f) {
    if (!any_measured[f]) return false;
    for (std::size_t j : aux[m])
      if (trial.state[f * n + j] != SampleState::kMissing) return true;
    if (last_measured[m] == kNoFrame) return false;
    const std::size_t since = f > last_measured[m] ? f - last_measured[m] : last_measured[m] - f;
    return since <= settings.horizon_frames;
  };
  Eigen::MatrixX3d rigid_from, rigid_to;
  const Eigen::Matrix3d& transition = gain.Transition();

  const std::size_t count = forward ? stop_frame + 1 : frames - stop_frame;
  for (std::size_t step = 0; step < count; ++step) {
    const std::size_t f = forward ? step : frames - 1 - step;
    const bool has_prev = step > 0;
    const std::size_t prev = forward ? f - 1 : f + 1;  // the previous frame in the pass direction
    if (!progress.Update(begin + (end - begin) * static_cast<double>(step) / static_cast<double>(count), stage))
      return false;
    ++result.counters.frames;

    // 1. Who is what at f, and every participating filter's prediction (FilterPy: predict before update).
    // A marker outside the part is known where measured and unavailable elsewhere (no marker of the part has it
    // in its A_i then: PassParts).
    bool any_missing = false;
    for (std::size_t m = 0; m < n; ++m) at[m] = present[f * n + m] ? MarkerAt::kKnown : MarkerAt::kUnavailable;
    for (std::size_t m : estimated_markers) {
      if (!present[f * n + m] && filters[m].started()) {
        if (supported(m, f)) {
          at[m] = MarkerAt::kToEstimate;
        } else {  // nothing here supports an estimate: the marker drops out until its next measured sample
          filters[m] = MarkerFilter();
          has_velocity[m] = 0;
        }
      }
      if (at[m] != MarkerAt::kUnavailable) prediction[m] = filters[m].Predict(transition);
      any_missing = any_missing || at[m] == MarkerAt::kToEstimate;
      solved[m] = 0;
      variance_now[m] = 0.0;
    }

    // 2. The frame's problems (§3.2): condition-1 markers alone, then the joint groups.
    if (any_missing) {
      sets.clear();
      for (std::size_t m : estimated_markers)
        if (at[m] == MarkerAt::kToEstimate) sets.push_back(SelectReconstructionMarkers(m, aux[m], at));
      auto set_of = [&](std::size_t m) -> const ReconstructionSet& {
        for (const auto& s : sets)
          if (s.marker == m) return s;
        return sets.front();  // unreachable
      };
      for (const auto& group : JointProblems(sets)) {
        problem.variables = static_cast<int>(group.size());
        problem.distances.clear();
        problem.motions.clear();
        problem.rigids.clear();
        x.resize(3 * static_cast<Eigen::Index>(group.size()));
        // The explain API's probe: this group holds the probed sample.
        const bool probing = probe && f == probe->frame &&
                             std::find(group.begin(), group.end(), probe->marker) != group.end();
        if (probing) {
          probe->distance_markers.clear();
          probe->donors.clear();
        }
        auto variable_of = [&](std::size_t m) {
          for (std::size_t v = 0; v < group.size(); ++v)
            if (group[v] == m) return static_cast<int>(v);
          return -1;
        };
        for (std::size_t v = 0; v < group.size(); ++v) {
          const std::size_t i = group[v];
          x.segment<3>(3 * v) = prediction[i];  // initial guess: the UKF prediction (§3.2.2)
          const ReconstructionSet& r = set_of(i);
          // Principles 1 and 3 (Eqs. 5, 9): one term per j ∈ R_i(f) with statistics so far.
          for (std::size_t j : r.markers) {
            const PairStats& p = pair_of(i, j);
            if (p.distance.n < 1.0 || !(p.distance.mean > 0.0)) continue;
            PointRef ref;
            ref.variable = variable_of(j);
            if (ref.variable < 0)  // measured, or solved this frame, or else the filter's prediction
              ref.position = present[f * n + j] ? Point(result.xyz, f * n + j) : prediction[j];
            problem.distances.push_back({static_cast<int>(v), ref, p.distance.mean, std::max(p.distance.sd(), eps)});
            if (probing) probe->distance_markers.push_back(j);
          }
          // Principle 2 (Eqs. 6–8): h ∈ R_i(f) with the lowest σ_vi/vh(f) among those whose position at f is known
          // before this solve (a marker solved in this same problem has no velocity yet).
          if (!has_prev) continue;
          const PairStats* best = nullptr;
          std::size_t h = 0;
          for (std::size_t j : r.markers) {
            if (variable_of(j) >= 0 || !present[prev * n + j]) continue;
            if (at[j] == MarkerAt::kToEstimate && !solved[j]) continue;
            const PairStats& p = pair_of(i, j);
            if (p.ratio.n < 2.0) continue;
            if (!best || p.ratio.sd() < best->ratio.sd()) {
              best = &p;
              h = j;
            }
          }
          if (!best) continue;
          const Eigen::Vector3d step_h = Point(result.xyz, f * n + h) - Point(result.xyz, prev * n + h);  // v_h dt
          MotionTerm motion;
          motion.marker = static_cast<int>(v);
          motion.target = Point(result.xyz, prev * n + i) + best->ratio.mean * step_h;  // Eqs. 6, 7
          // ‖v_h‖·σ_vi/vh·dt (Eq. 8), floored by the RMS error the movement equation made when i was measured and by
          // the measurement error of pp_i itself: three positions known to ε each, so ε·√(1 + 2μ²).
          const double mu = best->ratio.mean;
          const double own = std::max({step_h.norm() * best->ratio.sd(), std::sqrt(best->miss2.mean),
                                       eps * std::sqrt(1.0 + 2.0 * mu * mu)});
          motion.scale = std::sqrt(own * own + std::min(variance[i], 1e8 * eps * eps));
          problem.motions.push_back(motion);
          if (probing) probe->donors.push_back({h, best->ratio.mean, best->ratio.sd(), step_h});
        }
        // The fourth principle (gomes2021_rigid); where it exists its prediction is also the initial guess.
        for (std::size_t v = 0; settings.rigid_principle && v < group.size(); ++v) {
          RigidTerm rigid;
          rigid.marker = static_cast<int>(v);
          const auto usable = [&](std::size_t j) { return variable_of(j) < 0; };
          if (!RigidPrediction(result.xyz, present, n, group[v], f, last_measured[group[v]], aux[group[v]], eps,
                               usable, rigid_from, rigid_to, rigid))
            continue;
          problem.rigids.push_back(rigid);
          x.segment<3>(3 * v) = rigid.target;
        }
        start = x;
        if (problem.RawResidualCount() == 0) {
          result.counters.kalman_only += group.size();  // §6.3: no helper marker, the filter's prediction stands
          for (std::size_t i : group) variance_now[i] = 0.0;
        } else {  // the UKF prediction as the start, and a second start where it is needed (SolveFrameProblem)
          const SolveSummary s = SolveFrameProblem(solver, problem, x, distance_only, scratch,
                                                   probing ? &probe->trace : nullptr);
          ++result.counters.problems;
          result.counters.variables += group.size();
          result.counters.iterations += static_cast<std::size_t>(s.iterations);
          for (std::size_t v = 0; v < group.size(); ++v) variance_now[group[v]] = s.variance[v];
        }
        if (probing) {
          probe->reached = true;
          probe->group = group;
          probe->variable = variable_of(probe->marker);
          probe->set = set_of(probe->marker);
          probe->problem = problem;
          probe->start = start;
          probe->solution = x;
          probe->solved = problem.RawResidualCount() != 0;
        }
        for (std::size_t v = 0; v < group.size(); ++v) {
          const std::size_t i = group[v], s = f * n + i;
          Eigen::Vector3d p = x.segment<3>(3 * v);
          if (!p.allFinite()) p = prediction[i];
          if (!p.allFinite()) {  // nothing usable: the marker drops out until its next valid sample
            filters[i] = MarkerFilter();
            has_velocity[i] = 0;
            continue;
          }
          for (int k = 0; k < 3; ++k) result.xyz[3 * s + k] = p[k];
          present[s] = 1;
          result.estimated[s] = 1;
          solved[i] = 1;
        }
      }
    }

    // 3. The frame joins the statistics of the frames "processed so far" (used from the next frame on).
    for (std::size_t i : estimated_markers) {
      if (!present[f * n + i]) continue;
      const Eigen::Vector3d pi = Point(result.xyz, f * n + i);
      const bool moved_i = has_prev && present[prev * n + i];
      const Eigen::Vector3d step_i = moved_i ? Eigen::Vector3d(pi - Point(result.xyz, prev * n + i))
                                             : Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < aux[i].size(); ++k) {
        const std::size_t j = aux[i][k];
        if (!present[f * n + j]) continue;
        PairStats& p = pairs[first_pair[i] + k];
        p.distance.Add((pi - Point(result.xyz, f * n + j)).norm());
        if (!moved_i || !present[prev * n + j]) continue;
        const Eigen::Vector3d step_j = Point(result.xyz, f * n + j) - Point(result.xyz, prev * n + j);
        if (p.ratio.n >= 2.0 && trial.state[f * n + i] == SampleState::kMeasured &&
            trial.state[prev * n + i] == SampleState::kMeasured)
          p.miss2.Add((step_i - p.ratio.mean * step_j).squaredNorm());  // m_i(f) − pp_i(f), Eq. 7
        if (step_j.norm() < eps) continue;  // ‖v_j‖ ≈ 0: the ratio is noise, not information
        p.ratio.Add(step_i.norm() / step_j.norm());
      }
    }

    variance.swap(variance_now);
    for (std::size_t m : estimated_markers)
      if (trial.state[f * n + m] != SampleState::kMissing) last_measured[m] = f;

    // 4. Every present marker's filter is updated with position, velocity and acceleration (finite differences in
    // the pass direction; 0 where the previous samples are missing), measured or estimated (§3.1.2).
    for (std::size_t m : estimated_markers) {
      const std::size_t s = f * n + m;
      if (!present[s]) {
        has_velocity[m] = 0;
        continue;
      }
      const Eigen::Vector3d p = Point(result.xyz, s);
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
      const bool moved = has_prev && present[prev * n + m];
      if (moved) {
        v = (p - Point(result.xyz, prev * n + m)) / dt;
        if (has_velocity[m]) a = (v - velocity[m]) / dt;
      }
      filters[m].Update(gain, p, v, a);
      velocity[m] = v;
      has_velocity[m] = moved;
    }
  }
  return progress.Update(end, stage);
}

}  // namespace gapfill::gomes
