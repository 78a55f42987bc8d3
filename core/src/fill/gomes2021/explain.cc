// The explain API (gapfill/explain.h): runs gomes2021's own parts (MakePlan, RunPass, Fuse of gomes2021.h) on the
// one gap that holds the sample, with a PassProbe at the sample, and turns what the probe recorded into the
// quantities of each principle. Nothing of the method is computed a second time here except what the pass never
// needed as such: the statistics of A_i's distances, the sphere projections and the velocity in units/s.
#include "gapfill/explain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gapfill/error.h"
#include "gomes2021.h"
#include "fill/running_stats.h"

namespace gapfill {
namespace {

Point3 ToPoint(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
Eigen::Vector3d ToVector(const double* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

[[noreturn]] void Refuse(const std::string& message) { throw Error(ErrorKind::kInvalidOptions, message); }

std::string Sample(const Trial& trial, std::size_t marker, std::size_t frame) {
  return "marker " + std::to_string(marker) + " (" + trial.labels[marker] + ") at frame " + std::to_string(frame);
}

// A_i with the mean and population SD of d_ij over the frames of `source` where both markers are present: the
// statistics FindAuxiliaryMarkers ranked them by (§3.1.1), with its arithmetic (lower index first, the same sum and
// Welford order), so that the SDs come out in the order it chose, near-ties of a rigid cluster included.
std::vector<ExplainedAuxiliary> AuxiliaryOf(const Trial& source, std::size_t i, const std::vector<std::size_t>& aux) {
  std::vector<ExplainedAuxiliary> out;
  for (std::size_t j : aux) {
    RunningStats d_ij;
    for (std::size_t f = 0; f < source.frames; ++f) {
      if (!source.present(f, i) || !source.present(f, j)) continue;
      const double* a = source.at(f, std::min(i, j));
      const double* b = source.at(f, std::max(i, j));
      const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);  // d_ij(f)
      d_ij.Add(d);
    }
    out.push_back({j, d_ij.mean(), d_ij.sd()});
  }
  return out;
}

// Whether principle subset `mask` leaves some term of variable v in the problem.
bool SubsetTouches(const gomes::FrameProblem& problem, int v, int mask) {
  if (mask & 5)
    for (const auto& t : problem.distances)
      if (t.marker == v || t.other.variable == v) return true;
  if (mask & 2)
    for (const auto& t : problem.motions)
      if (t.marker == v) return true;
  return false;
}

ExplainedPass Describe(const gomes::PassProbe& probe, const gomes::PassResult& result, const Trial& trial,
                       double dt) {
  ExplainedPass e;
  const int v = probe.variable;
  const std::size_t sample = trial.sample(probe.frame, probe.marker);
  e.reconstruction_set = probe.set.markers;
  e.condition2 = probe.set.may_include_missing;
  for (std::size_t m : probe.group)
    if (m != probe.marker) e.joint.push_back(m);
  e.ukf = ToPoint(probe.start.segment<3>(3 * v));
  e.estimate = {result.xyz[3 * sample], result.xyz[3 * sample + 1], result.xyz[3 * sample + 2]};
  e.kalman_only = !probe.solved;
  if (e.kalman_only) {
    e.iterates.push_back(e.ukf);
    return e;
  }
  for (const Eigen::VectorXd& x : probe.trace.iterates) e.iterates.push_back(ToPoint(x.segment<3>(3 * v)));
  e.second_start_tried = probe.trace.second_start_tried;
  e.second_start_won = probe.trace.second_start_won;
  e.initial_cost = probe.trace.initial_cost;
  e.final_cost = probe.trace.final_cost;

  // The raw residuals at the solution, by the problem's own code: [Eq. 5, Eq. 9] per distance term, then Eq. 8 ×3.
  const gomes::FrameProblem& problem = probe.problem;
  std::vector<double> raw(problem.RawResidualCount());
  problem.RawResiduals(probe.solution.data(), raw.data(), nullptr);
  const Eigen::Vector3d x = probe.solution.segment<3>(3 * v);
  for (std::size_t k = 0; k < problem.distances.size(); ++k) {
    const gomes::DistanceTerm& t = problem.distances[k];
    if (t.marker != v) continue;
    ExplainedDistance d;
    d.marker = probe.distance_markers[k];
    d.joint = t.other.variable >= 0;
    const Eigen::Vector3d j = d.joint ? Eigen::Vector3d(probe.solution.segment<3>(3 * t.other.variable))
                                      : t.other.position;
    d.position = ToPoint(j);
    d.mean = t.mean;
    d.sd = t.sd;
    d.distance = (x - j).norm();
    // On the sphere of radius μ_dij about m_j, the nearest point to x (Eq. 9's p_s); at x = m_j every point is.
    d.projection = ToPoint(d.distance > 0.0 ? Eigen::Vector3d(j + t.mean * (x - j) / d.distance) : j);
    d.residual_p1 = raw[2 * k];
    d.residual_p3 = raw[2 * k + 1];
    e.reconstruction.push_back(d);
  }
  const std::size_t first_motion = 2 * problem.distances.size();
  for (std::size_t k = 0; k < problem.motions.size(); ++k) {
    const gomes::MotionTerm& t = problem.motions[k];
    if (t.marker != v) continue;
    const gomes::MotionDonor& h = probe.donors[k];
    ExplainedDonor d;
    d.marker = h.marker;
    d.velocity = ToPoint(h.step / dt);
    d.ratio_mean = h.ratio_mean;
    d.ratio_sd = h.ratio_sd;
    d.predicted = ToPoint(t.target);
    d.scale = t.scale;
    for (int a = 0; a < 3; ++a) d.residual_p2[a] = raw[first_motion + 3 * k + a];
    e.donor = d;
  }

  // Re-solves with principles switched off: the same terms and constants, the same start, the same procedure.
  gomes::FrameSolver solver;
  gomes::FrameProblem subset, distance_only;
  std::vector<double> scratch;
  for (int mask = 1; mask <= 7; ++mask) {
    if (!SubsetTouches(problem, v, mask)) continue;
    subset = problem;
    subset.principle1 = mask & 1;
    subset.principle2 = mask & 2;
    subset.principle3 = mask & 4;
    Eigen::VectorXd y = probe.start;
    gomes::SolveFrameProblem(solver, subset, y, distance_only, scratch, nullptr);
    const Eigen::Vector3d p = y.segment<3>(3 * v);
    if (p.allFinite()) e.subsets[mask] = ToPoint(p);
  }
  return e;
}

}  // namespace

Explanation Explain(const Trial& trial, std::size_t marker, std::size_t frame, const FillOptions& options,
                    const Trial* calibration, const std::optional<Point3>& truth) {
  const auto errors = ValidateOptions(options);
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
    Refuse(all);
  }
  if (options.method != "gomes2021")
    Refuse("explain: method '" + options.method + "' cannot be explained; only gomes2021 (the paper's method) can");
  if (calibration && calibration->labels != trial.labels)
    Refuse("calibration trial: its marker labels differ from the trial's");
  const std::size_t n = trial.markers();
  if (marker >= n)
    Refuse("marker " + std::to_string(marker) + " is out of range: the trial has " + std::to_string(n) + " markers");
  if (frame >= trial.frames)
    Refuse("frame " + std::to_string(frame) + " is out of range: the trial has " + std::to_string(trial.frames) +
           " frames");
  if (trial.present(frame, marker)) Refuse(Sample(trial, marker, frame) + " is not missing: nothing to explain");

  const std::vector<Gap> gaps = FindGaps(trial);
  Gap gap;
  for (const Gap& g : gaps)
    if (g.marker == marker && g.first <= frame && frame <= g.last) gap = g;
  if (gap.length() == trial.frames)
    Refuse(Sample(trial, marker, frame) + ": the marker has no valid sample at all, so nothing fills it");
  if (options.max_gap_frames > 0 && gap.length() > static_cast<std::size_t>(options.max_gap_frames))
    Refuse(Sample(trial, marker, frame) + ": its gap (frames " + std::to_string(gap.first) + " to " +
           std::to_string(gap.last) + ") is longer than max_gap_frames (" + std::to_string(gap.length()) + " > " +
           std::to_string(options.max_gap_frames) + " frames), so it is not filled");

  // The plan of the whole fill (A_i, settings), the passes run as far as this gap needs (passes are causal, so
  // their estimates in it are those of Fill()), each probed at the sample.
  const gomes::Plan plan = gomes::MakePlan(trial, options, calibration, gaps);
  gomes::SharedGain gain(plan.ukf);
  Progress quiet;
  gomes::PassResult fwd, bwd;
  gomes::PassProbe fwd_probe, bwd_probe;
  fwd_probe.frame = bwd_probe.frame = frame;
  fwd_probe.marker = bwd_probe.marker = marker;
  const bool run_f = plan.ForwardReaches(gap), run_b = plan.BackwardServes(gap);
  if (run_f)
    gomes::RunPass(trial, plan.aux, gomes::Direction::kForward, gap.last, plan.pass, gain, quiet, "forward pass", 0,
                   1, fwd, &fwd_probe);
  if (run_b)
    gomes::RunPass(trial, plan.aux, gomes::Direction::kBackward, gap.first, plan.pass, gain, quiet, "backward pass",
                   0, 1, bwd, &bwd_probe);

  Explanation out;
  out.marker = marker;
  out.frame = frame;
  out.gap = gap;
  out.auxiliary = AuxiliaryOf(calibration ? *calibration : trial, marker, plan.aux[marker]);
  if (run_f && fwd_probe.reached) out.forward = Describe(fwd_probe, fwd, trial, plan.pass.dt);
  if (run_b && bwd_probe.reached) out.backward = Describe(bwd_probe, bwd, trial, plan.pass.dt);

  // The fusion, by Fuse itself on a copy of the samples (labels, xyz, states: all it reads).
  Trial fused;
  fused.labels = trial.labels;
  fused.frames = trial.frames;
  fused.xyz = trial.xyz;
  fused.state = trial.state;
  gomes::Fuse(fused, plan, {gap}, run_f ? &fwd : nullptr, run_b ? &bwd : nullptr, options.fusion_steepness, quiet);
  ExplainedFusion& fusion = out.fusion;
  for (std::size_t f = gap.first; f <= gap.last; ++f) {
    const std::size_t s = trial.sample(f, marker);
    const bool has_f = run_f && fwd.estimated[s], has_b = run_b && bwd.estimated[s];
    fusion.frames.push_back(f);
    fusion.weight_backward.push_back(has_f && has_b ? gomes::BackwardWeight(f, gap, options.fusion_steepness)
                                     : has_b        ? 1.0
                                                    : 0.0);
    fusion.forward.push_back(has_f ? std::optional<Point3>(ToPoint(ToVector(&fwd.xyz[3 * s]))) : std::nullopt);
    fusion.backward.push_back(has_b ? std::optional<Point3>(ToPoint(ToVector(&bwd.xyz[3 * s]))) : std::nullopt);
    const Eigen::Vector3d p = ToVector(fused.at(f, marker));
    fusion.fused.push_back(fused.state[s] == SampleState::kFilled && p.allFinite() ? std::optional<Point3>(ToPoint(p))
                                                                                   : std::nullopt);
  }
  const std::optional<Point3>& here = fusion.fused[frame - gap.first];
  if (!here) Refuse(Sample(trial, marker, frame) + ": no pass gave a finite estimate, so Fill() leaves it missing");
  out.estimate = *here;
  out.truth = truth;
  if (truth)
    out.error_mm = (ToVector(out.estimate.data()) - ToVector(truth->data())).norm() * MillimetresPerUnit(trial.units);
  return out;
}

}  // namespace gapfill
