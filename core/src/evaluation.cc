// The evaluation experiments: the paper's protocol (§4.2-4.5) and its summary tables.
#include "gapfill/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "gapfill/error.h"

namespace gapfill {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

// Fills `gapped` with `method`, its progress a part of `progress`. A method that throws Error fills nothing; its
// message is returned in `refusal`.
FillResult FillWith(const Trial& gapped, const std::string& method, const Trial* calibration, Progress& progress,
                    std::string& refusal) {
  FillOptions options;
  options.method = method;
  FillResult filled;
  try {
    filled = Fill(gapped, options, [&](double f, std::string_view stage) { return progress.Update(f, stage); },
                  calibration);
  } catch (const Error& e) {
    refusal = e.what();
    filled = FillResult{};
    filled.trial = gapped;
  }
  return filled;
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
          Progress part = progress.Sub(static_cast<double>(done) / fills, static_cast<double>(done + 1) / fills);
          const auto start = std::chrono::steady_clock::now();
          std::string refusal;
          const FillResult filled = FillWith(gapped, method, calibration, part, refusal);
          const double seconds = SecondsSince(start);
          if (filled.report.cancelled || progress.cancelled()) {
            out.cancelled = true;
            return out;
          }
          if (!refusal.empty())
            out.notes.push_back(trial + ": " + method + " (" + std::to_string(length) + " frames, " +
                                std::to_string(count) + " markers, seed " + std::to_string(seed) +
                                ") failed and counts as filling nothing: " + refusal);
          out.runs.push_back({trial, length, count, c, seed, method, Evaluate(original, filled.trial, mask), seconds,
                              GapEstimates(original, filled)});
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

}  // namespace gapfill
