// Split fills (split_fill.h): one pass of gomes2021 over some of its parts, and the fusion of passes inside
// Fill()'s guarantees. A pass runs exactly as inside Fill() (same plan, same A_i, a SharedGain of its own, which
// computes the same deterministic gain sequence; a part gives its markers what the whole pass gives them,
// gomes::PassParts), and the fusion is gomes::FuseLookups, the code Fill() fuses with, so the result is Fill()'s
// bit for bit.
#include "gapfill/split_fill.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "gapfill/error.h"
#include "gapfill/gaps.h"
#include "fill/gomes2021/gomes2021.h"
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
  d.Add(o.extrapolation_horizon_s);
  return d.value();
}

// Does a pass in `direction` serve gap g in the plan (the gaps whose samples Fuse takes from it)?
bool Serves(const gomes::Plan& plan, PassDirection direction, const Gap& g) {
  return direction == PassDirection::kForward ? plan.ForwardReaches(g) : plan.BackwardServes(g);
}

bool Needed(const gomes::Plan& plan, PassDirection direction) {
  return direction == PassDirection::kForward ? plan.need_forward : plan.need_backward;
}

bool SameSplitOptions(const FillOptions& a, const FillOptions& b) {
  return a.method == b.method && a.max_auxiliary_markers == b.max_auxiliary_markers &&
         a.auxiliary_distance_sd_mm == b.auxiliary_distance_sd_mm && a.ukf_alpha == b.ukf_alpha &&
         a.ukf_beta == b.ukf_beta && a.ukf_kappa == b.ukf_kappa && a.measurement_error_mm == b.measurement_error_mm &&
         a.bidirectional == b.bidirectional && a.extrapolation_horizon_s == b.extrapolation_horizon_s;
}

// Checks what one pass given to FuseFillPasses says of itself against the trial; `name` names it in messages.
void CheckPass(const PassEstimates& pass, const std::string& name, const Trial& trial, std::uint64_t fingerprint) {
  if (pass.cancelled) throw Error(ErrorKind::kInvalidOptions, name + ": it was cancelled; run it again");
  if (pass.frames != trial.frames || pass.markers != trial.markers())
    throw Error(ErrorKind::kInvalidOptions,
                name + ": it ran on a trial of " + std::to_string(pass.frames) + " frames × " +
                    std::to_string(pass.markers) + " markers; this one has " + std::to_string(trial.frames) +
                    " × " + std::to_string(trial.markers()));
  if (pass.fingerprint != fingerprint)
    throw Error(ErrorKind::kInvalidOptions,
                name + ": it ran on other samples, another calibration or other gomes2021 options than this fill's");
  if (pass.xyz.size() != 3 * pass.samples.size())
    throw Error(ErrorKind::kInvalidOptions, name + ": " + std::to_string(pass.samples.size()) + " samples but " +
                                                std::to_string(pass.xyz.size()) + " coordinates (3 per sample)");
  if (!pass.variance.empty() && pass.variance.size() != pass.samples.size())
    throw Error(ErrorKind::kInvalidOptions, name + ": " + std::to_string(pass.samples.size()) + " samples but " +
                                                std::to_string(pass.variance.size()) +
                                                " variances (1 per sample, or none)");
  const std::size_t n = trial.markers();
  for (std::size_t k = 0; k < pass.covers.size(); ++k)
    if (pass.covers[k] >= n || (k > 0 && pass.covers[k] <= pass.covers[k - 1]))
      throw Error(ErrorKind::kInvalidOptions, name + ": the markers it covers are not ascending marker indices (at "
                                                     "entry " + std::to_string(k) + ")");
  const std::size_t total = trial.frames * n;
  for (std::size_t i = 0; i < pass.samples.size(); ++i) {
    const std::size_t s = pass.samples[i];
    if (i > 0 && s <= pass.samples[i - 1])
      throw Error(ErrorKind::kInvalidOptions, name + ": samples are not in ascending order (at entry " +
                                                  std::to_string(i) + ")");
    if (s >= total || trial.state[s] != SampleState::kMissing)
      throw Error(ErrorKind::kInvalidOptions, name + ": entry " + std::to_string(i) + " (sample " +
                                                  std::to_string(s) + ") is not a missing sample of the trial");
    if (!std::binary_search(pass.covers.begin(), pass.covers.end(), static_cast<std::uint32_t>(s % n)))
      throw Error(ErrorKind::kInvalidOptions, name + ": entry " + std::to_string(i) + " (sample " +
                                                  std::to_string(s) + ") is of marker " + trial.labels[s % n] +
                                                  ", which it does not cover");
  }
}

// The estimates of one direction gathered from its passes, ascending by sample.
struct Gathered {
  std::vector<std::uint32_t> samples;
  std::vector<double> xyz;
  std::vector<double> variance;  // NaN for a pass that came without variances
};

Gathered Gather(const std::vector<const PassEstimates*>& passes) {
  struct Entry {
    std::uint32_t sample;
    const double* xyz;
    double variance;
  };
  std::vector<Entry> all;
  for (const PassEstimates* p : passes)
    for (std::size_t i = 0; i < p->samples.size(); ++i)
      all.push_back({p->samples[i], &p->xyz[3 * i],
                     p->variance.empty() ? std::numeric_limits<double>::quiet_NaN() : p->variance[i]});
  std::sort(all.begin(), all.end(),
            [](const Entry& a, const Entry& b) { return a.sample < b.sample; });  // unique: the covers are disjoint
  Gathered g;
  g.samples.reserve(all.size());
  g.xyz.reserve(3 * all.size());
  g.variance.reserve(all.size());
  for (const Entry& e : all) {
    g.samples.push_back(e.sample);
    g.xyz.insert(g.xyz.end(), e.xyz, e.xyz + 3);
    g.variance.push_back(e.variance);
  }
  return g;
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

struct SplitFill::Impl {
  const Trial& trial;
  const Trial* calibration;
  FillOptions options;
  std::uint64_t fingerprint;
  std::vector<Gap> gaps;
  gomes::Plan plan;
  std::vector<SplitPart> parts;
};

SplitFill::SplitFill(const Trial& trial, const FillOptions& options, const Trial* calibration) {
  CheckSplitRequest(trial, options, calibration);
  std::vector<Gap> gaps = FindGaps(trial);
  gomes::Plan plan = gomes::MakePlan(trial, options, calibration, gaps);
  std::vector<SplitPart> parts;
  for (const auto& markers : gomes::PassParts(trial, plan.aux)) {
    SplitPart part;
    part.markers.assign(markers.begin(), markers.end());
    for (const Gap& g : gaps)
      if (std::binary_search(markers.begin(), markers.end(), g.marker)) part.gap_samples += g.length();
    parts.push_back(std::move(part));
  }
  const std::uint64_t fingerprint = Fingerprint(trial, options, calibration);
  impl_.reset(new Impl{trial, calibration, options, fingerprint, std::move(gaps), std::move(plan), std::move(parts)});
}

SplitFill::~SplitFill() = default;

SplitPasses SplitFill::passes() const { return {impl_->plan.need_forward, impl_->plan.need_backward}; }

const std::vector<SplitPart>& SplitFill::parts() const { return impl_->parts; }

bool SplitFill::PreparedFor(const Trial& trial, const FillOptions& options, const Trial* calibration) const {
  return &trial == &impl_->trial && calibration == impl_->calibration && SameSplitOptions(options, impl_->options);
}

PassEstimates SplitFill::Run(PassDirection direction, const std::vector<std::size_t>& part_indices,
                             const ProgressFn& progress_fn) const {
  const Impl& im = *impl_;
  const Trial& trial = im.trial;
  const gomes::Plan& plan = im.plan;
  const double start = NowSeconds();
  const std::size_t n = trial.markers();
  PassEstimates out;
  out.direction = direction;
  out.frames = trial.frames;
  out.markers = n;
  out.fingerprint = im.fingerprint;
  gomes::PassSettings settings = plan.pass;
  settings.part.assign(n, 0);
  for (std::size_t k : part_indices) {
    if (k >= im.parts.size())
      throw Error(ErrorKind::kInvalidOptions, "parts: " + std::to_string(k) + " is not a part (this fill has " +
                                                  std::to_string(im.parts.size()) + ", numbered from 0)");
    for (std::uint32_t m : im.parts[k].markers) {
      if (settings.part[m])
        throw Error(ErrorKind::kInvalidOptions, "parts: part " + std::to_string(k) + " is listed twice");
      settings.part[m] = 1;
      out.covers.push_back(m);
    }
  }
  std::sort(out.covers.begin(), out.covers.end());
  Progress progress(progress_fn);
  auto finish = [&](bool cancelled) {
    out.cancelled = cancelled;
    if (cancelled) out.samples.clear(), out.xyz.clear(), out.variance.clear();
    out.seconds = NowSeconds() - start;
    return out;
  };
  // The gaps of these parts that this pass serves, and how far the pass must go for them: frames beyond the last
  // one they need cannot change their estimates.
  const bool forward = direction == PassDirection::kForward;
  auto serves = [&](const Gap& g) { return settings.part[g.marker] && Serves(plan, direction, g); };
  bool any = false;
  std::size_t stop = forward ? 0 : trial.frames - 1;
  for (const Gap& g : im.gaps) {
    if (!serves(g)) continue;
    any = true;
    stop = forward ? std::max(stop, g.last) : std::min(stop, g.first);
  }
  if (!Needed(plan, direction) || !any) return finish(!progress.Update(1.0, "done"));

  if (!progress.Update(0.0, forward ? "forward pass" : "backward pass")) return finish(true);
  gomes::SharedGain gain(plan.ukf);
  gomes::PassResult result;
  if (!gomes::RunPass(trial, plan.aux, forward ? gomes::Direction::kForward : gomes::Direction::kBackward, stop,
                      settings, gain, progress, forward ? "forward pass" : "backward pass", 0.0, 1.0, result))
    return finish(true);

  out.problems = result.counters.problems;
  out.iterations = result.counters.iterations;
  // Only the samples Fuse will take from this pass: those it estimated inside the gaps it serves, ascending.
  gomes::CompactPass(result, im.gaps, n, serves, out.samples, out.xyz, out.variance);
  progress.Update(1.0, "done");
  return finish(false);
}

PassEstimates SplitFill::RunAll(PassDirection direction, const ProgressFn& progress) const {
  std::vector<std::size_t> all(impl_->parts.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return Run(direction, all, progress);
}

PassEstimates RunFillPass(const Trial& trial, const FillOptions& options, PassDirection direction,
                          const ProgressFn& progress, const Trial* calibration) {
  // Progress over [0, 1] as before the plan was separate: 5 % for A_i, the rest for the pass.
  Progress outer(progress);
  if (!outer.Update(0.0, "auxiliary markers")) {
    PassEstimates cancelled;
    cancelled.direction = direction;
    cancelled.frames = trial.frames;
    cancelled.markers = trial.markers();
    cancelled.cancelled = true;
    return cancelled;
  }
  const SplitFill split(trial, options, calibration);
  return split.RunAll(direction, [&](double fraction, std::string_view stage) {
    return outer.Update(0.05 + 0.95 * fraction, stage);
  });
}

FillResult FuseFillPasses(const Trial& trial, const FillOptions& options,
                          const std::vector<const PassEstimates*>& given, const ProgressFn& progress,
                          const Trial* calibration) {
  CheckSplitRequest(trial, options, calibration);
  const std::vector<Gap> gaps = FindGaps(trial);
  const gomes::Plan plan = gomes::PlanPasses(trial, options, gaps);
  const std::uint64_t fingerprint = Fingerprint(trial, options, calibration);
  const std::size_t n = trial.markers();
  std::vector<const PassEstimates*> by_direction[2];
  for (const PassEstimates* p : given) {
    if (!p) continue;
    const std::string name = std::string(PassDirectionName(p->direction)) + " pass";
    CheckPass(*p, name, trial, fingerprint);
    if (Needed(plan, p->direction)) by_direction[p->direction == PassDirection::kForward ? 0 : 1].push_back(p);
  }
  // Every marker a needed pass serves is covered by exactly one pass of that direction.
  for (const PassDirection d : {PassDirection::kForward, PassDirection::kBackward}) {
    if (!Needed(plan, d)) continue;
    const auto& passes = by_direction[d == PassDirection::kForward ? 0 : 1];
    const std::string name = std::string(PassDirectionName(d)) + " pass";
    const std::string why = d == PassDirection::kForward ? "before" : "after";
    if (passes.empty())
      throw Error(ErrorKind::kInvalidOptions,
                  name + ": needed (a gap has a valid sample " + why + " it) but not given");
    std::vector<int> covered(n, 0);
    for (const PassEstimates* p : passes)
      for (std::uint32_t m : p->covers)
        if (++covered[m] == 2)
          throw Error(ErrorKind::kInvalidOptions, name + ": marker " + trial.labels[m] + " is covered twice");
    for (const Gap& g : gaps)
      if (Serves(plan, d, g) && covered[g.marker] == 0)
        throw Error(ErrorKind::kInvalidOptions, name + ": needed for marker " + trial.labels[g.marker] +
                                                    " (a gap has a valid sample " + why + " it) but no pass covers it");
  }
  const Gathered f = Gather(by_direction[0]), b = Gather(by_direction[1]);
  const gomes::PassLookup fl = gomes::LookupOf(f.samples, f.xyz, f.variance),
                          bl = gomes::LookupOf(b.samples, b.xyz, b.variance);
  return GuardedFill(trial, options, progress, calibration, [&](Trial& out, MethodContext& context) {
    if (gomes::FuseLookups(out, plan, context.gaps, plan.need_forward ? &fl : nullptr,
                           plan.need_backward ? &bl : nullptr, options.fusion_steepness, context.progress,
                           &context.sigma_mm))
      gomes::SayWhyLeft(out, context);
  });
}

FillResult FuseFillPasses(const Trial& trial, const FillOptions& options, const PassEstimates* forward,
                          const PassEstimates* backward, const ProgressFn& progress, const Trial* calibration) {
  for (const auto& [pass, slot] : {std::pair{forward, PassDirection::kForward}, {backward, PassDirection::kBackward}})
    if (pass && pass->direction != slot)
      throw Error(ErrorKind::kInvalidOptions, std::string(PassDirectionName(slot)) +
                                                  " pass: the estimates given are of the " +
                                                  std::string(PassDirectionName(pass->direction)) + " pass");
  return FuseFillPasses(trial, options, std::vector<const PassEstimates*>{forward, backward}, progress, calibration);
}

}  // namespace gapfill
