// The evaluation experiment, run once in core for the CLI's `gapfill bench` and the page's "Validate": the paper's
// protocol (§4.2-4.5): artificial gaps knocked out of a trial, every method, RMSE against the original, summarised
// as in Tables 4-7. It does not print: it returns its runs and notes, and reports progress through
// gapfill::Progress (cancellable between fills and inside each fill).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"
#include "gapfill/trial.h"

namespace gapfill {

// ---------------------------------------------------------------------------------------------------------------
// The paper's protocol, §4
// ---------------------------------------------------------------------------------------------------------------

enum class RmseReading { kMarker, kPose };  // Metrics::rmse_marker_mm or Metrics::rmse_pose_mm (metrics.h)

struct ProtocolOptions {
  std::vector<std::string> methods;                          // registered names (Methods()), in table order
  std::vector<std::size_t> lengths{60, 120, 240, 600};       // l, frames per gap (§4.2)
  std::vector<std::size_t> marker_counts{1, 2, 4, 6, 8, 10, 12, 14};  // n, markers losing the gap(s) (§4.2)
  std::size_t combinations = 4;                              // knockouts per (l, n)
  GapPlacement placement = GapPlacement::kMiddle;
  std::uint64_t seed = 1;                                    // base of KnockoutSeed
  // §4.3: the original sequence (fully labelled, no gaps) is the calibration trial. A trial with gaps of its own
  // cannot serve, so methods then calibrate on the knocked-out trial itself; false: never use the original.
  bool calibrate_on_original = true;
};

// Every rule the options break, one message each naming the field, its value and the rule
// ("methods: unknown method 'nosuch' (available: ...)"). Empty when valid.
std::vector<std::string> ValidateProtocolOptions(const ProtocolOptions& options);

// One gap of a run whose method estimates its own error (auto): its choice, its estimate, the error it made.
struct GapEstimate {
  std::size_t marker = 0, first = 0, last = 0;
  std::string method;
  double estimated_mm = 0.0;
  double measured_mm = 0.0;  // RMSE over the gap's samples against the truth, mm
};

struct ProtocolRun {
  std::string trial;         // the name the trial was given (the CLI: the file's base name)
  std::size_t length = 0, markers = 0, combination = 0;
  std::uint64_t seed = 0;    // KnockoutSeed(options.seed, trial, length, markers, combination)
  std::string method;
  Metrics metrics;           // Evaluate(original, filled, mask): unfilled samples penalised as in §4.5
  double seconds = 0.0;      // wall clock of Fill
  std::vector<GapEstimate> gaps;  // empty unless the method reported error estimates
};

struct ProtocolResult {
  std::vector<ProtocolRun> runs;   // by length, then markers, then combination, then method (options order)
  std::vector<std::string> notes;  // what was skipped and why (a trial too short, a method refusing a trial)
  bool cancelled = false;          // the progress callback asked to stop; `runs` holds the fills finished
};

// Runs the protocol on one trial (`name` seeds the knockouts, so the same trial gets the same gaps whatever else
// is run): for every length × marker count × combination, knock out (Knockout, seed from KnockoutSeed), fill with
// every method, score against `original` (Evaluate). A length the trial is too short for, or a knockout that
// finds no placement, is skipped with a note; a method that throws Error counts as filling nothing, with a note.
// Throws Error(kInvalidOptions) when ValidateProtocolOptions fails.
ProtocolResult RunProtocol(const Trial& original, std::string_view name, const ProtocolOptions& options,
                           Progress& progress);

// The summary statistics of the paper's tables over a set of values (RMSE in cm, say).
struct Summary {
  std::size_t n = 0;  // 0: no values, every other field 0
  double mean = 0, median = 0, sd = 0, iqr = 0, min = 0, max = 0;  // sd: sample SD (n − 1); 0 when n = 1
};
Summary Summarise(std::vector<double> values);
// Quantile q of ascending `sorted` (not empty) by linear interpolation between order statistics (numpy's default).
double Quantile(const std::vector<double>& sorted, double q);

// Tables 4-7 and the time and estimate summaries, over runs of one or several trials. Every Summary is of the
// chosen RMSE reading in cm. Indices: [method] in options.methods order, [trial] in `trials` order, [length] and
// [count] in options.lengths and options.marker_counts order.
struct ProtocolSummary {
  std::vector<Summary> per_method;                               // Table 4
  std::vector<std::vector<Summary>> per_trial;                   // Table 5: [method][trial]
  std::vector<std::vector<std::vector<Summary>>> per_condition;  // Tables 6, 7: [method][length][count]
  std::vector<std::vector<Summary>> per_length;                  // Table 7's last column: [method][length]
  std::vector<std::vector<Summary>> per_count;                   // Table 7's last row: [method][count]

  struct Time {
    std::size_t fills = 0;
    double total_seconds = 0.0;
    std::size_t samples = 0, unfilled = 0;  // removed samples, and those left unfilled (penalised)
  };
  std::vector<Time> time;  // [method]

  // For a method that estimates its errors (auto): which method each gap got, and how its estimates compare with
  // the errors measured. gaps == 0 for a method without estimates.
  struct Estimates {
    std::size_t gaps = 0, within_factor_2 = 0;  // estimate/measured in [0.5, 2]
    std::map<std::string, std::size_t> chosen;  // gaps per chosen method
    double median_ratio = 0.0;                  // median of estimate/measured
  };
  std::vector<Estimates> estimates;  // [method]
};
ProtocolSummary SummariseProtocol(const std::vector<ProtocolRun>& runs, const std::vector<std::string>& trials,
                                  const ProtocolOptions& options, RmseReading reading);

}  // namespace gapfill
