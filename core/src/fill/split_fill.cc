// Split fills (split_fill.h): one pass of gomes2021 alone, and the fusion of two passes inside Fill()'s
// guarantees. The pass runs exactly as inside Fill() (same plan, same A_i, a SharedGain of its own, which computes
// the same deterministic gain sequence), and the fusion is gomes::FuseLookups, the code Fill() fuses with, so the
// result is Fill()'s bit for bit.
#include "gapfill/split_fill.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <string>

#include "gapfill/error.h"
#include "gapfill/gaps.h"
#include "gomes2021.h"
#include "guarded_fill.h"

namespace gapfill {
namespace {

constexpr std::string_view kMethod = "gomes2021";

double NowSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void CheckSplitRequest(const Trial& trial, const FillOptions& options, const Trial* calibration) {
  if (options.method != kMethod)
    throw Error(ErrorKind::kInvalidOptions,
                "split fills run gomes2021's passes; method = " + options.method + " has none");
  CheckFillRequest(trial, options, calibration);
  if (trial.frames * trial.markers() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorKind::kUnsupported, "split fills index samples in 32 bits; this trial has " +
                                             std::to_string(trial.frames * trial.markers()) + " samples");
}

// A 64-bit digest of everything a pass's estimates depend on: the trial's samples, rate and units, the calibration
// (A_i), and the options a pass reads. Word-wise multiply-xorshift: a guard against mixing up inputs, not a
// cryptographic hash.
class Digest {
 public:
  void Add(std::uint64_t w) {
    h_ = (h_ ^ w) * 0x100000001b3ULL;
    h_ ^= h_ >> 29;
  }
  void Add(double d) {
    std::uint64_t w;
    std::memcpy(&w, &d, sizeof w);
    Add(w);
  }
  void Add(const Trial& t) {
    Add(static_cast<std::uint64_t>(t.frames));
    Add(static_cast<std::uint64_t>(t.markers()));
    Add(t.rate);
    Add(static_cast<std::uint64_t>(t.units));
    for (double v : t.xyz) Add(v);
    for (SampleState s : t.state) Add(static_cast<std::uint64_t>(s));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::uint64_t Fingerprint(const Trial& trial, const FillOptions& o, const Trial* calibration) {
  Digest d;
  d.Add(trial);
  d.Add(static_cast<std::uint64_t>(calibration != nullptr));
  if (calibration) d.Add(*calibration);
  d.Add(static_cast<std::uint64_t>(o.max_auxiliary_markers));
  d.Add(o.auxiliary_distance_sd_mm);
  d.Add(o.ukf_alpha);
  d.Add(o.ukf_beta);
  d.Add(o.ukf_kappa);
  d.Add(o.measurement_error_mm);
  d.Add(static_cast<std::uint64_t>(o.bidirectional));
  return d.value();
}

// Does this pass serve gap g in the plan (the gaps whose samples Fuse takes from it)?
bool Serves(const gomes::Plan& plan, PassDirection direction, const Gap& g) {
  return direction == PassDirection::kForward ? plan.ForwardReaches(g) : plan.BackwardServes(g);
}

bool Needed(const gomes::Plan& plan, PassDirection direction) {
  return direction == PassDirection::kForward ? plan.need_forward : plan.need_backward;
}

// Checks one pass given to FuseFillPasses against the trial; the message names the pass and what differs.
void CheckPass(const PassEstimates* pass, PassDirection slot, const gomes::Plan& plan, const Trial& trial,
               std::uint64_t fingerprint) {
  const std::string name = std::string(PassDirectionName(slot)) + " pass";
  if (!pass) {
    if (Needed(plan, slot))
      throw Error(ErrorKind::kInvalidOptions,
                  name + ": needed (a gap has a valid sample " +
                      (slot == PassDirection::kForward ? "before" : "after") + " it) but not given");
    return;
  }
  if (pass->direction != slot)
    throw Error(ErrorKind::kInvalidOptions,
                name + ": the estimates given are of the " + std::string(PassDirectionName(pass->direction)) +
                    " pass");
  if (pass->cancelled) throw Error(ErrorKind::kInvalidOptions, name + ": it was cancelled; run it again");
  if (pass->frames != trial.frames || pass->markers != trial.markers())
    throw Error(ErrorKind::kInvalidOptions,
                name + ": it ran on a trial of " + std::to_string(pass->frames) + " frames × " +
                    std::to_string(pass->markers) + " markers; this one has " + std::to_string(trial.frames) +
                    " × " + std::to_string(trial.markers()));
  if (pass->fingerprint != fingerprint)
    throw Error(ErrorKind::kInvalidOptions,
                name + ": it ran on other samples, another calibration or other gomes2021 options than this fill's");
  if (pass->xyz.size() != 3 * pass->samples.size())
    throw Error(ErrorKind::kInvalidOptions, name + ": " + std::to_string(pass->samples.size()) + " samples but " +
                                                std::to_string(pass->xyz.size()) + " coordinates (3 per sample)");
  const std::size_t total = trial.frames * trial.markers();
  for (std::size_t i = 0; i < pass->samples.size(); ++i) {
    const std::size_t s = pass->samples[i];
    if (i > 0 && s <= pass->samples[i - 1])
      throw Error(ErrorKind::kInvalidOptions, name + ": samples are not in ascending order (at entry " +
                                                  std::to_string(i) + ")");
    if (s >= total || trial.state[s] != SampleState::kMissing)
      throw Error(ErrorKind::kInvalidOptions, name + ": entry " + std::to_string(i) + " (sample " +
                                                  std::to_string(s) + ") is not a missing sample of the trial");
  }
}


}  // namespace

std::string_view PassDirectionName(PassDirection direction) {
  return direction == PassDirection::kForward ? "forward" : "backward";
}

SplitPasses NeededPasses(const Trial& trial, const FillOptions& options) {
  CheckSplitRequest(trial, options, nullptr);
  const gomes::Plan plan = gomes::PlanPasses(trial, options, FindGaps(trial));
  return {plan.need_forward, plan.need_backward};
}

PassEstimates RunFillPass(const Trial& trial, const FillOptions& options, PassDirection direction,
                          const ProgressFn& progress_fn, const Trial* calibration) {
  CheckSplitRequest(trial, options, calibration);
  const double start = NowSeconds();
  PassEstimates out;
  out.direction = direction;
  out.frames = trial.frames;
  out.markers = trial.markers();
  out.fingerprint = Fingerprint(trial, options, calibration);
  const std::vector<Gap> gaps = FindGaps(trial);
  Progress progress(progress_fn);
  auto finish = [&](bool cancelled) {
    out.cancelled = cancelled;
    if (cancelled) out.samples.clear(), out.xyz.clear();
    out.seconds = NowSeconds() - start;
    return out;
  };
  if (!Needed(gomes::PlanPasses(trial, options, gaps), direction)) return finish(!progress.Update(1.0, "done"));

  if (!progress.Update(0.0, "auxiliary markers")) return finish(true);
  const gomes::Plan plan = gomes::MakePlan(trial, options, calibration, gaps);
  if (!progress.Update(0.05, "auxiliary markers")) return finish(true);
  gomes::SharedGain gain(plan.ukf);
  gomes::PassResult result;
  const bool forward = direction == PassDirection::kForward;
  if (!gomes::RunPass(trial, plan.aux, forward ? gomes::Direction::kForward : gomes::Direction::kBackward,
                      forward ? plan.forward_stop : plan.backward_stop, plan.pass, gain, progress,
                      forward ? "forward pass" : "backward pass", 0.05, 1.0, result))
    return finish(true);

  out.problems = result.counters.problems;
  out.iterations = result.counters.iterations;
  // Only the samples Fuse will take from this pass: those it estimated inside the gaps it serves, ascending.
  gomes::CompactPass(result, gaps, trial.markers(), [&](const Gap& g) { return Serves(plan, direction, g); },
                     out.samples, out.xyz);
  progress.Update(1.0, "done");
  return finish(false);
}

FillResult FuseFillPasses(const Trial& trial, const FillOptions& options, const PassEstimates* forward,
                          const PassEstimates* backward, const ProgressFn& progress,
                          const Trial* calibration) {
  CheckSplitRequest(trial, options, calibration);
  const std::vector<Gap> gaps = FindGaps(trial);
  const gomes::Plan plan = gomes::PlanPasses(trial, options, gaps);
  const std::uint64_t fingerprint = Fingerprint(trial, options, calibration);
  CheckPass(forward, PassDirection::kForward, plan, trial, fingerprint);
  CheckPass(backward, PassDirection::kBackward, plan, trial, fingerprint);
  const gomes::PassLookup f = forward ? gomes::LookupOf(forward->samples, forward->xyz) : gomes::PassLookup();
  const gomes::PassLookup b = backward ? gomes::LookupOf(backward->samples, backward->xyz) : gomes::PassLookup();
  return GuardedFill(trial, options, progress, calibration, [&](Trial& out, MethodContext& context) {
    gomes::FuseLookups(out, plan, context.gaps, plan.need_forward && forward ? &f : nullptr,
                       plan.need_backward && backward ? &b : nullptr, options.fusion_steepness, context.progress);
  });
}

}  // namespace gapfill
