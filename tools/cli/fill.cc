// gapfill fill IN -o OUT [--method NAME] [--set name=value ...] [--calibration FILE] [--report FILE.json] [-j N]
// (several inputs, a folder or -o OUTDIR/: a batch, batch.cc)
#include <cstdio>
#include <map>

#include "batch.h"
#include "cli.h"
#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "parallel_fill.h"

namespace gapfill::cli {
namespace {

std::string ReportJson(const std::string& input, const Trial& t, const FillReport& r) {
  Json gaps = Json::array();
  for (const GapReport& g : r.gaps) {
    Json left = Json::array();
    for (const LeftStretch& s : g.left) left.push_back({{"first", s.first}, {"last", s.last}, {"reason", s.reason}});
    Json gap = {{"marker", t.labels[g.gap.marker]},
                {"first", g.gap.first},
                {"last", g.gap.last},
                {"method", g.method},
                {"status", std::string(GapStatusName(g.status))},
                {"filled_samples", g.filled_samples},
                {"reason", g.reason},
                {"estimated_error_mm", g.estimated_error_mm},
                {"left", left}};
    if (!g.sigma_mm.empty()) gap["sigma_mm"] = g.sigma_mm;  // one value per frame of the gap; NaN is written null
    gaps.push_back(std::move(gap));
  }
  const Json doc = {{"input", input},
                    {"method", r.method},
                    {"samples_missing", r.samples_missing},
                    {"samples_filled", r.samples_filled},
                    {"seconds", r.seconds},
                    {"notes", r.notes},
                    {"gaps", gaps}};
  return WriteJson(doc, {"gaps"});
}

}  // namespace

int FillCommand(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(argv, {"output", "method", "set", "calibration", "report", "j", "manifest", "shard"},
                              {"force"});
  if (args.positional.empty()) Usage("fill takes an input FILE, or several files and folders with -o OUTDIR");
  const std::string output = args.require("output");
  FillOptions options;
  if (auto m = args.get("method")) options.method = *m;
  if (args.has("set")) {
    for (const std::string& kv : args.options.at("set")) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) Usage("--set takes name=value, not '" + kv + "'");
      try {
        SetOption(options, kv.substr(0, eq), kv.substr(eq + 1));
      } catch (const Error& e) {
        Usage(e.what());
      }
    }
  }
  const auto errors = ValidateOptions(options);
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
    Usage(all);
  }
  if (IsBatch(args)) return FillBatch(args, options);
  const Trial input = ReadTrialFile(args.positional[0]);
  std::optional<Trial> calibration;
  if (auto c = args.get("calibration")) calibration = ReadTrialFile(*c);
  FillResult result;
  try {
    result = ParallelFill(input, options, JobsOption(args), {}, calibration ? &*calibration : nullptr);
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::kInvalidOptions) Usage(e.what());
    throw;
  }
  WriteTrialFile(result.trial, output);
  if (auto report = args.get("report")) WriteTextFile(*report, ReportJson(args.positional[0], input, result.report));

  const FillReport& r = result.report;
  std::size_t filled = 0, partly = 0, not_filled = 0;
  struct Left {
    std::size_t samples = 0, gaps = 0;
  };
  std::map<std::string, Left> left;  // per reason: the samples left for it and the gaps they are in
  for (const auto& g : r.gaps) {
    filled += g.status == GapStatus::kFilled;
    partly += g.status == GapStatus::kPartlyFilled;
    not_filled += g.status == GapStatus::kNotFilled;
    std::map<std::string, std::size_t> in_gap;
    for (const LeftStretch& s : g.left) in_gap[s.reason] += s.last - s.first + 1;
    for (const auto& [reason, samples] : in_gap) {
      left[reason].samples += samples;
      ++left[reason].gaps;
    }
  }
  std::printf("%s -> %s (%s)\n", args.positional[0].c_str(), output.c_str(), r.method.c_str());
  std::printf("  gaps:      %zu found, %zu filled, %zu partly filled, %zu not filled\n", r.gaps.size(), filled,
              partly, not_filled);
  std::printf("  samples:   %zu of %zu missing samples filled, %zu left\n", r.samples_filled, r.samples_missing,
              r.samples_missing - r.samples_filled);
  for (const auto& [reason, l] : left)
    std::printf("  left:      %zu sample%s in %zu gap%s: %s\n", l.samples, l.samples == 1 ? "" : "s", l.gaps,
                l.gaps == 1 ? "" : "s", reason.c_str());
  for (const auto& n : r.notes) std::printf("  note:      %s\n", n.c_str());
  std::printf("  time:      %.3f s\n", r.seconds);
  return kOk;
}

}  // namespace gapfill::cli
