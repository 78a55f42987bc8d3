// The evaluation experiments: the paper's protocol (§4.2-4.5) with its summary tables, and real occlusions moved
// onto complete trials.
#include "gapfill/evaluation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "fill/plausibility.h"
#include "gapfill/error.h"

namespace gapfill {
namespace {

std::string Join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

// Every rule a method list breaks, as "methods: ..." messages.
void CheckMethods(const std::vector<std::string>& methods, std::vector<std::string>& errors) {
  std::vector<std::string> available;
  for (const auto& m : Methods()) available.push_back(m.name);
  for (const auto& m : methods)
    if (!FindMethod(m))
      errors.push_back("methods: unknown method '" + m + "' (available: " + Join(available, ", ") + ")");
  if (methods.empty()) errors.push_back("methods: empty list");
}

struct TimedFill {
  FillResult filled;
  double seconds = 0.0;  // wall clock of Fill
  std::string refusal;   // the message of the Error the method threw (it then filled nothing); empty if none
  bool cancelled = false;
};

// Fills `gapped` with `method` as fill number `done` of `fills`, its progress that share of `progress`.
TimedFill FillWith(const Trial& gapped, const std::string& method, const Trial* calibration, Progress& progress,
                   std::size_t done, double fills) {
  Progress part = progress.Sub(static_cast<double>(done) / fills, static_cast<double>(done + 1) / fills);
  FillOptions options;
  options.method = method;
  TimedFill out;
  const auto start = std::chrono::steady_clock::now();
  try {
    out.filled = Fill(gapped, options, [&](double f, std::string_view stage) { return part.Update(f, stage); },
                      calibration);
  } catch (const Error& e) {
    out.refusal = e.what();
    out.filled = FillResult{};
    out.filled.trial = gapped;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.cancelled = out.filled.report.cancelled || progress.cancelled();
  return out;
}

// The gaps of `filled.report` that carry an error estimate, each with the RMSE (mm) the fill made on it.
std::vector<GapEstimate> GapEstimates(const Trial& truth, const FillResult& filled) {
  std::vector<GapEstimate> out;
  const double mm = MillimetresPerUnit(truth.units);
  for (const GapReport& g : filled.report.gaps) {
    if (!std::isfinite(g.estimated_error_mm) || g.status != GapStatus::kFilled) continue;
    double sum = 0.0;
    for (std::size_t f = g.gap.first; f <= g.gap.last; ++f)
      for (int k = 0; k < 3; ++k) {
        const double e = (filled.trial.at(f, g.gap.marker)[k] - truth.at(f, g.gap.marker)[k]) * mm;
        sum += e * e;
      }
    out.push_back({g.gap.marker, g.gap.first, g.gap.last, g.method, g.estimated_error_mm,
                   std::sqrt(sum / static_cast<double>(g.gap.length()))});
  }
  return out;
}

}  // namespace

std::vector<std::string> ValidateProtocolOptions(const ProtocolOptions& options) {
  std::vector<std::string> errors;
  CheckMethods(options.methods, errors);
  auto positive = [&](const char* field, const std::vector<std::size_t>& values) {
    if (values.empty()) errors.push_back(std::string(field) + ": empty list");
    for (std::size_t v : values)
      if (v < 1) errors.push_back(std::string(field) + ": '" + std::to_string(v) + "' is not a positive integer");
  };
  positive("lengths", options.lengths);
  positive("marker_counts", options.marker_counts);
  if (options.combinations < 1) errors.push_back("combinations = 0: must be at least 1");
  return errors;
}

ProtocolResult RunProtocol(const Trial& original, std::string_view name, const ProtocolOptions& options,
                           Progress& progress) {
  if (const auto errors = ValidateProtocolOptions(options); !errors.empty())
    throw Error(ErrorKind::kInvalidOptions, Join(errors, "; "));
  const std::string trial(name);
  ProtocolResult out;
  const Trial* calibration = options.calibrate_on_original && MissingFraction(original) == 0.0 ? &original : nullptr;
  const double fills = static_cast<double>(options.lengths.size() * options.marker_counts.size() *
                                           options.combinations * options.methods.size());
  std::size_t done = 0;  // fills finished or skipped, for progress
  for (std::size_t l = 0; l < options.lengths.size(); ++l) {
    const std::size_t length = options.lengths[l];
    const std::size_t per_length = options.marker_counts.size() * options.combinations * options.methods.size();
    if (original.frames < KnockoutMinimumFrames(length, options.placement)) {
      out.notes.push_back(trial + ": skipped " + std::to_string(length) + "-frame gaps: the trial has " +
                          std::to_string(original.frames) + " frames, they need at least " +
                          std::to_string(KnockoutMinimumFrames(length, options.placement)));
      done += per_length;
      continue;
    }
    for (std::size_t count : options.marker_counts) {
      const std::size_t per_count = options.combinations * options.methods.size();
      const std::size_t count_start = done;
      for (std::size_t c = 0; c < options.combinations; ++c) {
        const std::uint64_t seed = KnockoutSeed(options.seed, trial, length, count, c);
        Trial gapped = original;
        KnockoutMask mask;
        try {
          mask = gapfill::Knockout(gapped, {length, count, options.placement, seed});
        } catch (const Error& e) {
          out.notes.push_back(trial + ": " + e.what());
          break;  // the other combinations of this configuration would fail the same way
        }
        for (const auto& method : options.methods) {
          const TimedFill fill = FillWith(gapped, method, calibration, progress, done, fills);
          if ((out.cancelled = fill.cancelled)) return out;
          if (!fill.refusal.empty())
            out.notes.push_back(trial + ": " + method + " (" + std::to_string(length) + " frames, " +
                                std::to_string(count) + " markers, seed " + std::to_string(seed) +
                                ") failed and counts as filling nothing: " + fill.refusal);
          out.runs.push_back({trial, length, count, c, seed, method, Evaluate(original, fill.filled.trial, mask),
                              fill.seconds, GapEstimates(original, fill.filled)});
          ++done;
        }
      }
      done = count_start + per_count;
    }
  }
  progress.Update(1.0, "done");
  return out;
}

double Quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < sorted.size() ? sorted[i] + frac * (sorted[i + 1] - sorted[i]) : sorted[i];
}

Summary Summarise(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.median = Quantile(v, 0.5);
  s.iqr = Quantile(v, 0.75) - Quantile(v, 0.25);
  s.min = v.front();
  s.max = v.back();
  return s;
}

ProtocolSummary SummariseProtocol(const std::vector<ProtocolRun>& runs, const std::vector<std::string>& trials,
                                  const ProtocolOptions& options, RmseReading reading) {
  const auto& methods = options.methods;
  const auto& lengths = options.lengths;
  const auto& counts = options.marker_counts;
  auto index = [](const auto& list, const auto& value) {
    return static_cast<std::size_t>(std::find(list.begin(), list.end(), value) - list.begin());
  };
  // Values in run order for each cell, then summarised: [method], [method][trial], [method][length][count], ...
  const std::size_t nm = methods.size(), nt = trials.size(), nl = lengths.size(), nc = counts.size();
  std::vector<std::vector<double>> by_method(nm), by_trial(nm * nt), by_condition(nm * nl * nc), by_length(nm * nl),
      by_count(nm * nc);
  ProtocolSummary out;
  out.time.resize(nm);
  out.estimates.resize(nm);
  std::vector<std::vector<double>> ratios(nm);
  for (const ProtocolRun& r : runs) {
    const std::size_t m = index(methods, r.method), t = index(trials, r.trial), l = index(lengths, r.length),
                      c = index(counts, r.markers);
    if (m == nm) continue;
    const double cm = (reading == RmseReading::kMarker ? r.metrics.rmse_marker_mm : r.metrics.rmse_pose_mm) / 10.0;
    by_method[m].push_back(cm);
    if (t < nt) by_trial[m * nt + t].push_back(cm);
    if (l < nl && c < nc) by_condition[(m * nl + l) * nc + c].push_back(cm);
    if (l < nl) by_length[m * nl + l].push_back(cm);
    if (c < nc) by_count[m * nc + c].push_back(cm);
    ProtocolSummary::Time& time = out.time[m];
    time.total_seconds += r.seconds;
    ++time.fills;
    time.samples += r.metrics.samples;
    time.unfilled += r.metrics.unfilled_samples;
    ProtocolSummary::Estimates& e = out.estimates[m];
    for (const GapEstimate& g : r.gaps) {
      ++e.gaps;
      ++e.chosen[g.method];
      const double ratio = g.estimated_mm / g.measured_mm;
      ratios[m].push_back(ratio);
      if (ratio >= 0.5 && ratio <= 2.0) ++e.within_factor_2;
    }
  }
  out.per_method.resize(nm);
  out.per_trial.assign(nm, std::vector<Summary>(nt));
  out.per_condition.assign(nm, std::vector<std::vector<Summary>>(nl, std::vector<Summary>(nc)));
  out.per_length.assign(nm, std::vector<Summary>(nl));
  out.per_count.assign(nm, std::vector<Summary>(nc));
  for (std::size_t m = 0; m < nm; ++m) {
    out.per_method[m] = Summarise(by_method[m]);
    for (std::size_t t = 0; t < nt; ++t) out.per_trial[m][t] = Summarise(by_trial[m * nt + t]);
    for (std::size_t l = 0; l < nl; ++l) {
      out.per_length[m][l] = Summarise(by_length[m * nl + l]);
      for (std::size_t c = 0; c < nc; ++c) out.per_condition[m][l][c] = Summarise(by_condition[(m * nl + l) * nc + c]);
    }
    for (std::size_t c = 0; c < nc; ++c) out.per_count[m][c] = Summarise(by_count[m * nc + c]);
    if (!ratios[m].empty()) {
      std::sort(ratios[m].begin(), ratios[m].end());
      out.estimates[m].median_ratio = Quantile(ratios[m], 0.5);
    }
  }
  return out;
}


std::uint64_t OcclusionSeed(std::uint64_t base, std::string_view recording_name, std::string_view trial_name,
                            std::size_t combination) {
  std::uint64_t h = SplitMix64(base ^ 0x6f63636c75646564ULL).Next();  // "occluded": apart from KnockoutSeed's
  for (std::string_view name : {recording_name, trial_name}) {
    std::uint64_t name_hash = 0xcbf29ce484222325ULL;  // FNV-1a
    for (unsigned char c : name) name_hash = (name_hash ^ c) * 0x100000001b3ULL;
    h = SplitMix64(h ^ name_hash).Next();
  }
  return SplitMix64(h ^ std::uint64_t{combination}).Next();
}

void CheckCompleteTrial(const Trial& trial) {
  if (trial.markers() == 0 || trial.frames == 0)
    throw Error(ErrorKind::kInvalidInput, "the complete trial has no marker or no frame");
  const auto missing = std::count(trial.state.begin(), trial.state.end(), SampleState::kMissing);
  if (missing > 0)
    throw Error(ErrorKind::kInvalidInput,
                "not a complete trial: " + std::to_string(missing) + " of " + std::to_string(trial.state.size()) +
                    " samples are missing (the truth of every sample a moved occlusion removes must be known)");
}

namespace {

// The recording's markers measured in at least one frame, ascending.
std::vector<std::size_t> MeasuredMarkers(const Trial& recording) {
  std::vector<std::size_t> out;
  for (std::size_t m = 0; m < recording.markers(); ++m)
    for (std::size_t f = 0; f < recording.frames; ++f)
      if (recording.present(f, m)) {
        out.push_back(m);
        break;
      }
  return out;
}

}  // namespace

void CheckNaturalGaps(const Trial& recording) {
  for (std::size_t m : MeasuredMarkers(recording))
    for (std::size_t f = 0; f < recording.frames; ++f)
      if (!recording.present(f, m)) return;
  throw Error(ErrorKind::kInvalidInput,
              "the recording has no natural gap: every marker it measures at all is measured in every frame");
}

namespace {

// MoveOcclusions without its last check: the mask may remove no sample.
MovedOcclusions MoveAnyOcclusions(const Trial& recording, const Trial& complete, std::uint64_t seed) {
  CheckCompleteTrial(complete);
  CheckNaturalGaps(recording);
  const std::size_t n = complete.markers(), frames = complete.frames;
  std::vector<std::size_t> pool = MeasuredMarkers(recording);

  SplitMix64 rng(seed);
  MovedOcclusions out;
  // Frame i of the mask is the recording's frame source_frame[i].
  std::vector<std::size_t> source_frame(std::min(frames, recording.frames));
  if (frames >= recording.frames) {
    out.offset = static_cast<std::size_t>(rng.Below(frames - recording.frames + 1));
    for (std::size_t i = 0; i < source_frame.size(); ++i) source_frame[i] = i;
  } else {
    out.joined = true;
    const std::size_t head = frames / 2;
    for (std::size_t i = 0; i < frames; ++i) source_frame[i] = i < head ? i : recording.frames - (frames - i);
  }
  // A seeded permutation of the pool (Fisher-Yates), cycled over the trial's markers.
  for (std::size_t i = pool.size(); i > 1; --i) std::swap(pool[i - 1], pool[rng.Below(i)]);
  out.source_marker.resize(n);
  for (std::size_t m = 0; m < n; ++m) out.source_marker[m] = pool[m % pool.size()];

  const std::size_t window = source_frame.size();
  out.truth = MakeEmptyTrial(complete.labels, window, complete.rate, complete.units);
  out.truth.file_labels = complete.file_labels;
  out.truth.first_frame = complete.first_frame + static_cast<std::int64_t>(out.offset);
  std::copy_n(complete.xyz.begin() + static_cast<std::ptrdiff_t>(out.offset * n * 3), window * n * 3,
              out.truth.xyz.begin());
  std::fill(out.truth.state.begin(), out.truth.state.end(), SampleState::kMeasured);

  out.mask.frames = window;
  out.mask.markers = n;
  out.mask.removed.assign(window * n, 0);
  std::vector<bool> chosen(n, false);
  for (std::size_t f = 0; f < window; ++f)
    for (std::size_t m = 0; m < n; ++m)
      if (!recording.present(source_frame[f], out.source_marker[m])) {
        out.mask.removed[f * n + m] = 1;
        chosen[m] = true;
      }
  for (std::size_t m = 0; m < n; ++m)
    if (chosen[m]) {
      out.mask.marker_indices.push_back(m);
      out.mask.labels.push_back(complete.labels[m]);
    }
  return out;
}

std::string RemovesNothing(const MovedOcclusions& moved) {
  const std::size_t frames = moved.mask.frames;
  return "the moved occlusions remove no sample: the recording's markers chosen for the trial's " +
         std::to_string(moved.mask.markers) + " markers are measured in every frame moved" +
         (moved.joined ? " (its first " + std::to_string(frames / 2) + " and last " +
                             std::to_string(frames - frames / 2) + " frames)"
                       : std::string());
}

}  // namespace

MovedOcclusions MoveOcclusions(const Trial& recording, const Trial& complete, std::uint64_t seed) {
  MovedOcclusions out = MoveAnyOcclusions(recording, complete, seed);
  if (out.mask.marker_indices.empty()) throw Error(ErrorKind::kInvalidInput, RemovesNothing(out));
  return out;
}

double OcclusionScore::coverage() const {
  return removed ? static_cast<double>(filled) / static_cast<double>(removed) : 0.0;
}

double OcclusionScore::coverage_supported() const {
  return removed_supported ? static_cast<double>(filled_supported) / static_cast<double>(removed_supported)
                           : std::numeric_limits<double>::quiet_NaN();
}

double OcclusionScore::coverage_fillable() const {
  return removed_fillable ? static_cast<double>(filled_fillable) / static_cast<double>(removed_fillable)
                          : std::numeric_limits<double>::quiet_NaN();
}

OcclusionScore ScoreOcclusions(const Trial& truth, const Trial& filled, const KnockoutMask& mask,
                               const std::vector<std::uint8_t>& beyond) {
  const std::size_t n = truth.markers();
  if (mask.frames != truth.frames || mask.markers != n || mask.removed.size() != truth.frames * n ||
      filled.frames != truth.frames || filled.markers() != n)
    throw Error(ErrorKind::kInvalidInput,
                "the truth (" + std::to_string(truth.frames) + " x " + std::to_string(n) + "), the filled trial (" +
                    std::to_string(filled.frames) + " x " + std::to_string(filled.markers()) + ") and the mask (" +
                    std::to_string(mask.frames) + " x " + std::to_string(mask.markers) +
                    ") must have the same frames x markers");
  if (!beyond.empty() && beyond.size() != truth.frames * n)
    throw Error(ErrorKind::kInvalidInput, "the samples beyond the data (" + std::to_string(beyond.size()) +
                                              ") must be one per frame x marker (" +
                                              std::to_string(truth.frames * n) + ") or none");
  const double truth_mm = MillimetresPerUnit(truth.units), filled_mm = MillimetresPerUnit(filled.units);
  OcclusionScore out;
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t s = 0; s < truth.state.size(); ++s)
    if (truth.state[s] == SampleState::kMeasured)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], truth.xyz[s * 3 + k] * truth_mm);
        hi[k] = std::max(hi[k], truth.xyz[s * 3 + k] * truth_mm);
      }
  out.diagonal_mm = lo[0] <= hi[0] ? std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0.0;
  const double limit_mm = kImplausibleShare * out.diagonal_mm;

  double sum_sq = 0.0;
  std::size_t finite = 0;
  for (std::size_t f = 0; f < truth.frames; ++f) {
    std::size_t measured = 0;  // markers still measured once the mask is applied
    for (std::size_t m = 0; m < n; ++m)
      measured += truth.state_at(f, m) == SampleState::kMeasured && !mask.removed[f * n + m];
    const bool supported = measured >= 3;
    for (std::size_t m = 0; m < n; ++m) {
      const std::size_t s = f * n + m;
      if (!mask.removed[s]) continue;
      if (truth.state[s] == SampleState::kMissing)
        throw Error(ErrorKind::kInvalidInput, "the mask removes marker " + truth.labels[m] + " at frame index " +
                                                  std::to_string(f) + ", which the truth does not have");
      const bool fillable = supported && (beyond.empty() || !beyond[s]);
      ++out.removed;
      out.removed_supported += supported;
      out.removed_fillable += fillable;
      if (filled.state[s] == SampleState::kMissing) continue;
      ++out.filled;
      out.filled_supported += supported;
      out.filled_fillable += fillable;
      double sq = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double d = filled.xyz[s * 3 + k] * filled_mm - truth.xyz[s * 3 + k] * truth_mm;
        sq += d * d;
      }
      const double error = std::sqrt(sq);
      if (!std::isfinite(error)) {
        ++out.implausible;
        out.worst_error_mm = std::numeric_limits<double>::infinity();
        continue;
      }
      if (error > limit_mm) ++out.implausible;
      out.worst_error_mm = std::max(out.worst_error_mm, error);
      sum_sq += sq;
      ++finite;
    }
  }
  out.rmse_mm = finite ? std::sqrt(sum_sq / static_cast<double>(finite)) : std::numeric_limits<double>::quiet_NaN();
  return out;
}

std::vector<std::string> ValidateOcclusionOptions(const OcclusionOptions& options) {
  std::vector<std::string> errors;
  CheckMethods(options.methods, errors);
  if (options.combinations < 1) errors.push_back("combinations = 0: must be at least 1");
  return errors;
}

OcclusionResult RunOcclusions(const Trial& recording, std::string_view recording_name, const Trial& complete,
                              std::string_view trial_name, const OcclusionOptions& options, Progress& progress) {
  if (const auto errors = ValidateOcclusionOptions(options); !errors.empty())
    throw Error(ErrorKind::kInvalidOptions, Join(errors, "; "));
  OcclusionResult out;
  const double fills = static_cast<double>(options.combinations * options.methods.size());
  std::size_t done = 0;
  for (std::size_t c = 0; c < options.combinations; ++c) {
    const std::uint64_t seed = OcclusionSeed(options.seed, recording_name, trial_name, c);
    const MovedOcclusions moved = MoveAnyOcclusions(recording, complete, seed);
    if (moved.mask.marker_indices.empty()) {  // a draw, not a defect of the files: the other moves still count
      out.notes.push_back(std::string(recording_name) + " on " + std::string(trial_name) + ", move " +
                          std::to_string(c) + ": skipped, " + RemovesNothing(moved));
      done += options.methods.size();
      continue;
    }
    Trial gapped = moved.truth;
    ApplyMask(gapped, moved.mask);
    const std::vector<std::uint8_t> beyond = BeyondTheData(gapped, FillOptions());  // FillWith's options
    for (const auto& method : options.methods) {
      const TimedFill fill = FillWith(gapped, method, nullptr, progress, done, fills);
      if ((out.cancelled = fill.cancelled)) return out;
      if (!fill.refusal.empty())
        out.notes.push_back(std::string(recording_name) + " on " + std::string(trial_name) + ": " + method +
                            " failed and counts as filling nothing: " + fill.refusal);
      out.runs.push_back({std::string(recording_name), std::string(trial_name), method, c, seed, moved.offset,
                          moved.joined, ScoreOcclusions(moved.truth, fill.filled.trial, moved.mask, beyond),
                          fill.seconds});
      ++done;
    }
  }
  progress.Update(1.0, "done");
  return out;
}

OcclusionSummary SummariseOcclusions(const std::vector<const OcclusionRun*>& runs) {
  OcclusionSummary s;
  double rmse = 0.0, coverage = 0.0, supported = 0.0, fillable = 0.0, seconds = 0.0;
  std::size_t with_supported = 0, with_fillable = 0;
  for (const OcclusionRun* r : runs) {
    ++s.fills;
    if (std::isfinite(r->score.rmse_mm)) {
      rmse += r->score.rmse_mm;
      ++s.fills_with_rmse;
    }
    coverage += r->score.coverage();
    if (r->score.removed_supported) {
      supported += r->score.coverage_supported();
      ++with_supported;
    }
    if (r->score.removed_fillable) {
      fillable += r->score.coverage_fillable();
      ++with_fillable;
    }
    s.implausible += r->score.implausible;
    s.worst_error_mm = std::max(s.worst_error_mm, r->score.worst_error_mm);
    seconds += r->seconds;
    s.max_seconds = std::max(s.max_seconds, r->seconds);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.mean_rmse_mm = s.fills_with_rmse ? rmse / static_cast<double>(s.fills_with_rmse) : nan;
  s.mean_coverage = s.fills ? coverage / static_cast<double>(s.fills) : nan;
  s.mean_coverage_supported = with_supported ? supported / static_cast<double>(with_supported) : nan;
  s.mean_coverage_fillable = with_fillable ? fillable / static_cast<double>(with_fillable) : nan;
  s.mean_seconds = s.fills ? seconds / static_cast<double>(s.fills) : nan;
  return s;
}

}  // namespace gapfill
