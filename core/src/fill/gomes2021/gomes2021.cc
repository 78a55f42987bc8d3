// gomes2021: the gap filler of Gomes, Guimarães & Silva 2021 (Sensors 21, 6144). The loop: auxiliary markers
// (§3.1.1), a forward and a backward pass (§3.2, §3.3), and the sigmoid fusion of the two across each gap (§4.3).
// docs/algorithm.md puts each equation beside the function that computes it, with every interpretation made.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gomes2021.h"

#include "auxiliary_markers.h"
#include "fill/methods.h"
#include "fill/plausibility.h"

namespace gapfill {
namespace gomes {

Plan MakePlan(const Trial& trial, const FillOptions& o, const Trial* calibration, const std::vector<Gap>& gaps) {
  Plan plan = PlanPasses(trial, o, gaps);
  // A_i, from the calibration trial when there is one (§3.1.1, §4.3), else from the trial itself. d_thr is in mm.
  const Trial& source = calibration ? *calibration : trial;
  plan.aux = FindAuxiliaryMarkers(source, static_cast<std::size_t>(o.max_auxiliary_markers),
                                  o.auxiliary_distance_sd_mm / MillimetresPerUnit(source.units));
  return plan;
}

Plan PlanPasses(const Trial& trial, const FillOptions& o, const std::vector<Gap>& gaps) {
  Plan plan;
  plan.frames = trial.frames;
  plan.bidirectional = o.bidirectional;
  plan.backward_stop = trial.frames - 1;
  for (const Gap& g : gaps) {
    if (plan.ForwardReaches(g)) {
      plan.need_forward = true;
      plan.forward_stop = std::max(plan.forward_stop, g.last);
    }
    if (plan.BackwardServes(g)) {
      plan.need_backward = true;
      plan.backward_stop = std::min(plan.backward_stop, g.first);
    }
  }
  plan.ukf.dt = 1.0 / trial.rate;
  plan.ukf.unit = 1.0 / MillimetresPerUnit(trial.units);
  plan.ukf.measurement_error = o.measurement_error_mm * plan.ukf.unit;
  plan.ukf.alpha = o.ukf_alpha;
  plan.ukf.beta = o.ukf_beta;
  plan.ukf.kappa = o.ukf_kappa;
  plan.pass.dt = plan.ukf.dt;
  plan.pass.measurement_error = plan.ukf.measurement_error;
  plan.pass.rigid_principle = o.method == "gomes2021_rigid";  // its fourth principle; all else is gomes2021's
  plan.pass.horizon_frames = FramesIn(o.extrapolation_horizon_s, trial.rate);
  return plan;
}

bool Fuse(Trial& trial, const Plan& plan, const std::vector<Gap>& gaps, const PassResult* fwd,
          const PassResult* bwd, double fusion_steepness, Progress& progress,
          std::vector<std::vector<double>>* sigma_mm) {
  auto lookup = [](const PassResult& r) -> PassLookup {
    return [&r](std::size_t s) {
      return r.estimated[s] ? PassSample{&r.xyz[3 * s], r.variance[s]} : PassSample{};
    };
  };
  const PassLookup f = fwd ? lookup(*fwd) : PassLookup(), b = bwd ? lookup(*bwd) : PassLookup();
  return FuseLookups(trial, plan, gaps, fwd ? &f : nullptr, bwd ? &b : nullptr, fusion_steepness, progress,
                     sigma_mm);
}

bool FuseLookups(Trial& trial, const Plan& plan, const std::vector<Gap>& gaps, const PassLookup* fwd,
                 const PassLookup* bwd, double fusion_steepness, Progress& progress,
                 std::vector<std::vector<double>>* sigma_mm) {
  // Fusion (§4.3): more weight to the forward estimate at a gap's start, to the backward one at its end.
  const std::size_t n = trial.markers();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double sigma_per_sd = kSigmaPerSolverSd * MillimetresPerUnit(trial.units);
  if (sigma_mm) {
    sigma_mm->resize(gaps.size());
    for (std::size_t gi = 0; gi < gaps.size(); ++gi) (*sigma_mm)[gi].assign(gaps[gi].length(), nan);
  }
  for (std::size_t gi = 0; gi < gaps.size(); ++gi) {
    const Gap& g = gaps[gi];
    if (!progress.Update(0.95 + 0.05 * static_cast<double>(gi) / static_cast<double>(gaps.size()), "fusion"))
      return false;
    const bool use_f = fwd && plan.ForwardReaches(g), use_b = bwd && plan.BackwardServes(g);
    if (!use_f && !use_b) continue;  // no valid sample at all: Fill() reports it
    for (std::size_t f = g.first; f <= g.last; ++f) {
      const std::size_t s = f * n + g.marker;
      const PassSample sf = use_f ? (*fwd)(s) : PassSample{}, sb = use_b ? (*bwd)(s) : PassSample{};
      const double *ef = sf.xyz, *eb = sb.xyz;
      const bool has_f = ef != nullptr, has_b = eb != nullptr;
      if (!has_f && !has_b) continue;
      const double w = has_f && has_b ? BackwardWeight(f, g, fusion_steepness) : has_b ? 1.0 : 0.0;
      double* out = trial.at(f, g.marker);
      for (int k = 0; k < 3; ++k) {
        const double a = has_f ? ef[k] : 0.0, b = has_b ? eb[k] : 0.0;
        out[k] = w == 0.0 ? a : w == 1.0 ? b : (1.0 - w) * a + w * b;
      }
      trial.state[s] = SampleState::kFilled;
      // The fused error is (1 − w)·e_f + w·e_b, whose norm is at most (1 − w)‖e_f‖ + w‖e_b‖ however the two
      // passes' errors are correlated (they read the same samples): so the σs are blended linearly too.
      if (sigma_mm) {
        const double s_f = sigma_per_sd * std::sqrt(sf.variance), s_b = sigma_per_sd * std::sqrt(sb.variance);
        (*sigma_mm)[gi][f - g.first] = w == 0.0 ? s_f : w == 1.0 ? s_b : (1.0 - w) * s_f + w * s_b;
      }
    }
  }
  return true;
}

void FillByPasses(Trial& trial, MethodContext& ctx) {
  if (!ctx.progress.Update(0.0, "auxiliary markers")) return;
  const Plan plan = MakePlan(trial, ctx.options, ctx.calibration, ctx.gaps);
  if (!ctx.progress.Update(0.05, "auxiliary markers")) return;

  SharedGain gain(plan.ukf);  // one gain sequence for every marker of both passes
  const double split = plan.need_forward && plan.need_backward ? 0.5 : plan.need_forward ? 0.95 : 0.05;
  const std::size_t n = trial.markers();
  PassResult pass;  // one at a time: each is reduced to its gap samples as soon as it ends
  std::vector<std::size_t> fwd_samples, bwd_samples;
  std::vector<double> fwd_xyz, bwd_xyz, fwd_variance, bwd_variance;
  if (plan.need_forward) {
    if (!RunPass(trial, plan.aux, Direction::kForward, plan.forward_stop, plan.pass, gain, ctx.progress,
                 "forward pass", 0.05, split, pass))
      return;
    CompactPass(pass, ctx.gaps, n, [&](const Gap& g) { return plan.ForwardReaches(g); }, fwd_samples, fwd_xyz,
                fwd_variance);
    pass = PassResult{};
  }
  if (plan.need_backward) {
    if (!RunPass(trial, plan.aux, Direction::kBackward, plan.backward_stop, plan.pass, gain, ctx.progress,
                 "backward pass", split, 0.95, pass))
      return;
    CompactPass(pass, ctx.gaps, n, [&](const Gap& g) { return plan.BackwardServes(g); }, bwd_samples, bwd_xyz,
                bwd_variance);
    pass = PassResult{};
  }
  const PassLookup f = LookupOf(fwd_samples, fwd_xyz, fwd_variance), b = LookupOf(bwd_samples, bwd_xyz, bwd_variance);
  if (FuseLookups(trial, plan, ctx.gaps, plan.need_forward ? &f : nullptr, plan.need_backward ? &b : nullptr,
                  ctx.options.fusion_steepness, ctx.progress, &ctx.sigma_mm))
    SayWhyLeft(trial, ctx);
}

void SayWhyLeft(const Trial& trial, MethodContext& ctx) {
  char horizon[32];
  std::snprintf(horizon, sizeof horizon, "%g", ctx.options.extrapolation_horizon_s);
  for (std::size_t gi = 0; gi < ctx.gaps.size(); ++gi) {
    const Gap& g = ctx.gaps[gi];
    if (!ctx.reasons[gi].empty() || g.length() == trial.frames) continue;
    bool left = false;
    for (std::size_t f = g.first; f <= g.last && !left; ++f)
      left = trial.state_at(f, g.marker) != SampleState::kFilled;
    if (left)
      ctx.reasons[gi] = std::string("no auxiliary marker of it was measured there and its own samples are more than ") +
                        horizon + " s away (extrapolation_horizon_s): the data do not support an estimate";
  }
}

}  // namespace gomes

MethodInfo Gomes2021Method() {
  return {"gomes2021",
          "Gomes et al. 2021: auxiliary markers, per-marker UKF, least squares per frame, fused forward/backward "
          "passes (fills start and end gaps)",
          gomes::FillByPasses, true};
}

}  // namespace gapfill
