// Fill(): the one entry point. It owns the guarantees every method gets for free: validation, measured samples
// bit-identical, nothing non-finite or implausible written (plausibility.h), one report entry per gap saying which
// frames were left and why, cancellation leaves the input unchanged.
#include "gapfill/fill.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "gapfill/error.h"
#include "guarded_fill.h"
#include "plausibility.h"

namespace gapfill {
namespace {

double NowMs() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

// A gap's reason from its stretches left: each reason once, in the order it first applies, after every stretch it
// left ("frames 449-450, 469-470 and 519-520: …"), the reasons joined by "; ".
std::string LeftReasons(const std::vector<LeftStretch>& left) {
  std::vector<std::pair<const std::string*, std::vector<const LeftStretch*>>> by_reason;
  for (const LeftStretch& s : left) {
    auto it = std::find_if(by_reason.begin(), by_reason.end(), [&](const auto& e) { return *e.first == s.reason; });
    if (it == by_reason.end()) it = by_reason.insert(by_reason.end(), {&s.reason, {}});
    it->second.push_back(&s);
  }
  std::vector<std::string> parts;
  for (const auto& [reason, stretches] : by_reason) {
    std::vector<std::string> spans;
    for (const LeftStretch* s : stretches)
      spans.push_back(std::to_string(s->first) + (s->last > s->first ? "-" + std::to_string(s->last) : ""));
    const bool one_frame = spans.size() == 1 && stretches[0]->first == stretches[0]->last;
    std::string list = spans.back();
    if (spans.size() > 1) {
      spans.pop_back();
      list = Join(spans, ", ") + " and " + list;
    }
    parts.push_back((one_frame ? "frame " : "frames ") + list + ": " + *reason);
  }
  return Join(parts, "; ");
}

}  // namespace

std::string_view GapStatusName(GapStatus status) {
  switch (status) {
    case GapStatus::kFilled: return "filled";
    case GapStatus::kPartlyFilled: return "partly filled";
    case GapStatus::kNotFilled: return "not filled";
  }
  return "unknown";
}

Progress::Progress(ProgressFn fn, double interval_ms) : fn_(std::move(fn)), interval_ms_(interval_ms) {}

bool Progress::Update(double fraction, std::string_view stage) {
  if (cancelled_) return false;
  const double whole = begin_ + (end_ - begin_) * std::clamp(fraction, 0.0, 1.0);
  if (parent_) {
    if (!parent_->Update(whole, stage)) cancelled_ = true;
    return !cancelled_;
  }
  if (!fn_) return true;
  const double now = NowMs();
  if (now - last_ms_ < interval_ms_ && fraction < 1.0) return true;
  last_ms_ = now;
  if (!fn_(whole, stage)) cancelled_ = true;
  return !cancelled_;
}

Progress Progress::Sub(double begin, double end) {
  Progress p;
  p.parent_ = this;
  p.begin_ = begin;
  p.end_ = end;
  return p;
}

bool RunJobsInOrder(const std::vector<double>& weights, const Job& job, const ProgressFn& progress) {
  double total = 0.0, done = 0.0;
  for (double w : weights) total += w;
  bool stop = false;
  for (std::size_t k = 0; k < weights.size() && !stop; ++k) {
    job(k, [&](double fraction, std::string_view stage) {
      if (stop) return false;
      if (progress && !progress(total > 0.0 ? (done + weights[k] * std::clamp(fraction, 0.0, 1.0)) / total : 0.0,
                                stage))
        stop = true;
      return !stop;
    });
    done += weights[k];
  }
  return !stop;
}

void CheckFillRequest(const Trial& input, const FillOptions& options, const Trial* calibration) {
  const auto errors = ValidateOptions(options);
  if (!errors.empty()) throw Error(ErrorKind::kInvalidOptions, Join(errors, "; "));
  if (calibration && calibration->labels != input.labels)
    throw Error(ErrorKind::kInvalidOptions, "calibration trial: its marker labels differ from the trial's");
}

FillResult Fill(const Trial& input, const FillOptions& options, const ProgressFn& progress_fn,
                const Trial* calibration, const JobRunner& jobs) {
  CheckFillRequest(input, options, calibration);
  return GuardedFill(input, options, progress_fn, calibration, FindMethod(options.method)->run, jobs);
}

FillResult GuardedFill(const Trial& input, const FillOptions& options, const ProgressFn& progress_fn,
                       const Trial* calibration, const FillMethod& run, const JobRunner& jobs) {
  const double start = NowMs();
  FillResult result{input, {}};
  Trial& out = result.trial;
  FillReport& report = result.report;
  report.method = options.method;
  const std::vector<Gap> gaps = FindGaps(input);
  for (const auto& g : gaps) report.samples_missing += g.length();

  std::vector<std::string> reasons(gaps.size()), chosen(gaps.size());
  std::vector<std::vector<LeftStretch>> stretches(gaps.size());
  std::vector<double> estimates(gaps.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<double>> sigmas(gaps.size());
  Progress progress(progress_fn);
  MethodContext context{options,   calibration, gaps,         reasons,  stretches, chosen,
                        estimates, sigmas,      report.notes, progress};
  if (jobs) context.jobs = jobs;
  if (!gaps.empty()) run(out, context);
  if (progress.cancelled()) {
    result.trial = input;
    report = FillReport{};
    report.method = options.method;
    report.cancelled = true;
    report.seconds = (NowMs() - start) / 1000.0;
    return result;
  }

  // The guarantees. A method that changed a measured sample has a bug; the sample is restored all the same.
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  for (std::size_t s = 0; s < input.state.size(); ++s) {
    double* p = &out.xyz[s * 3];
    if (input.state[s] != SampleState::kMissing) {
      if (std::memcmp(p, &input.xyz[s * 3], 3 * sizeof(double)) != 0 || out.state[s] != input.state[s]) {
        std::memcpy(p, &input.xyz[s * 3], 3 * sizeof(double));
        out.state[s] = input.state[s];
      }
      continue;
    }
    if (out.state[s] == SampleState::kMeasured) out.state[s] = SampleState::kFilled;
    if (out.state[s] == SampleState::kMissing) p[0] = p[1] = p[2] = 0.0;
  }
  KeepPlausible(input, options, gaps, sigmas, out, codes);  // non-finite estimates included
  std::vector<std::string> long_gap(gaps.size());
  if (options.max_gap_frames > 0) {
    for (std::size_t i = 0; i < gaps.size(); ++i) {
      const Gap& g = gaps[i];
      if (g.length() <= static_cast<std::size_t>(options.max_gap_frames)) continue;
      for (std::size_t f = g.first; f <= g.last; ++f) {
        out.state[out.sample(f, g.marker)] = SampleState::kMissing;
        codes[out.sample(f, g.marker)] = LeftCode::kMaxGapFrames;
        double* p = out.at(f, g.marker);
        p[0] = p[1] = p[2] = 0.0;
      }
      long_gap[i] = "longer than max_gap_frames (" + std::to_string(g.length()) + " > " +
                    std::to_string(options.max_gap_frames) + " frames)";
    }
  }

  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const Gap& g = gaps[i];
    GapReport r;
    r.gap = g;
    r.method = chosen[i].empty() ? options.method : chosen[i];
    r.estimated_error_mm = estimates[i];
    if (sigmas[i].size() == g.length()) r.sigma_mm = std::move(sigmas[i]);
    // Why each frame left is left: the guard's code, else the method's stretch, else the method's reason.
    auto why = [&](std::size_t f) -> std::string {
      const LeftCode code = codes[out.sample(f, g.marker)];
      if (code == LeftCode::kMaxGapFrames) return long_gap[i];
      if (code != LeftCode::kNone && code != LeftCode::kMethod) return LeftCodeText(code, options);
      for (const LeftStretch& s : stretches[i])
        if (s.first <= f && f <= s.last && !s.reason.empty()) return s.reason;
      if (!reasons[i].empty()) return reasons[i];
      if (g.length() == input.frames) return "the marker has no valid sample at all";
      return "the method could not estimate it";
    };
    for (std::size_t f = g.first; f <= g.last; ++f) {
      if (out.state_at(f, g.marker) == SampleState::kFilled) {
        ++r.filled_samples;
        continue;
      }
      if (!r.sigma_mm.empty()) r.sigma_mm[f - g.first] = std::numeric_limits<double>::quiet_NaN();
      ExtendLeft(r.left, f, why(f));
    }
    r.status = r.filled_samples == g.length() ? GapStatus::kFilled
               : r.filled_samples == 0        ? GapStatus::kNotFilled
                                              : GapStatus::kPartlyFilled;
    if (r.status == GapStatus::kNotFilled && r.left.size() == 1) {
      r.reason = r.left.front().reason;
    } else {
      r.reason = LeftReasons(r.left);
    }
    report.samples_filled += r.filled_samples;
    report.gaps.push_back(std::move(r));
  }
  progress.Update(1.0, "done");
  report.seconds = (NowMs() - start) / 1000.0;
  return result;
}

}  // namespace gapfill
