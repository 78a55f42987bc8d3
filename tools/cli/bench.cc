// gapfill bench FILES... : the experiment of §4.2-4.5 (gapfill::RunProtocol, evaluation.h) over any trials, printed
// as the paper's Tables 4-7 in cm.
// gapfill bench --masks-from RECORDING... COMPLETE... : the real-occlusion experiment (gapfill::RunOcclusions): the
// missingness of each recording moved onto each complete trial, scored per method.
// This file only parses arguments and prints.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "gapfill/error.h"
#include "gapfill/evaluation.h"
#include "gapfill/fill.h"

namespace gapfill::cli {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::size_t> SizeList(const Args& args, const std::string& name, const std::string& fallback) {
  std::vector<std::size_t> out;
  for (const auto& item : SplitList(args.get(name).value_or(fallback))) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (*end != '\0' || v < 1) Usage("--" + name + ": '" + item + "' is not a positive integer");
    out.push_back(static_cast<std::size_t>(v));
  }
  if (out.empty()) Usage("--" + name + ": empty list");
  return out;
}

// --methods a,b (every registered method when absent), checked against the registry.
std::vector<std::string> MethodsOption(const Args& args) {
  std::vector<std::string> methods;
  if (args.has("methods")) {
    methods = SplitList(*args.get("methods"));
  } else {
    for (const auto& m : Methods()) methods.push_back(m.name);
  }
  std::string available;
  for (const auto& m : Methods()) available += (available.empty() ? "" : ", ") + m.name;
  for (const auto& m : methods)
    if (!FindMethod(m)) Usage("--methods: unknown method '" + m + "' (available: " + available + ")");
  if (methods.empty()) Usage("--methods: empty list");
  return methods;
}

std::string BaseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Cell(const Summary& s) {
  if (s.n == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f (%.2f)", s.mean, s.sd);
  return buf;
}

void PrintTable(const std::string& title, const std::vector<std::string>& header,
                const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
  std::printf("\n%s\n", title.c_str());
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < header.size(); ++c)
      std::printf(c == 0 ? "%-*s" : "  %*s", static_cast<int>(width[c]), c < r.size() ? r[c].c_str() : "");
    std::printf("\n");
  };
  line(header);
  std::size_t total = 0;
  for (std::size_t w : width) total += w + 2;
  std::printf("%s\n", std::string(total - 2, '-').c_str());
  for (const auto& r : rows) line(r);
}

void PrintProtocol(const ProtocolResult& result, const std::vector<std::string>& files,
                   const ProtocolOptions& options, RmseReading reading, const std::string& metric) {
  const auto& methods = options.methods;
  const ProtocolSummary s = SummariseProtocol(result.runs, files, options, reading);
  const char* where = options.placement == GapPlacement::kMiddle ? "gaps in the middle" : "gaps at the start or end";
  std::printf("gapfill bench: %zu trials, %zu runs per method, %s, seed %llu; RMSE %s (rmse_%s_mm) in cm\n",
              files.size(), result.runs.size() / methods.size(), where,
              static_cast<unsigned long long>(options.seed), metric == "marker" ? "per marker" : "per pose",
              metric.c_str());

  // Table 4: summary per method.
  {
    std::vector<std::string> header{"Statistic"};
    header.insert(header.end(), methods.begin(), methods.end());
    std::vector<std::vector<std::string>> rows;
    const char* names[] = {"Mean", "Median", "SD", "IQR", "Min", "Max"};
    for (int k = 0; k < 6; ++k) {
      std::vector<std::string> row{names[k]};
      for (const Summary& x : s.per_method) {
        const double v[] = {x.mean, x.median, x.sd, x.iqr, x.min, x.max};
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.2f", v[k]);
        row.push_back(x.n ? buf : "-");
      }
      rows.push_back(row);
    }
    PrintTable(std::string("Table 4. Summary of the performance per method, ") + where + " (RMSE in cm)", header, rows);
  }
  // Table 5: per trial.
  {
    std::vector<std::string> header{"Method"};
    header.insert(header.end(), files.begin(), files.end());
    std::vector<std::vector<std::string>> rows;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::vector<std::string> row{methods[m]};
      for (const Summary& x : s.per_trial[m]) row.push_back(Cell(x));
      rows.push_back(row);
    }
    PrintTable(std::string("Table 5. Performance per trial, ") + where + ": mean (SD) of RMSE in cm", header, rows);
  }
  std::vector<std::string> nheader;
  for (std::size_t n : options.marker_counts) nheader.push_back("n = " + std::to_string(n));
  if (options.placement == GapPlacement::kMiddle) {
    // Table 6: gap length × number of missing markers, per method.
    std::vector<std::string> header{"l", "Method"};
    header.insert(header.end(), nheader.begin(), nheader.end());
    std::vector<std::vector<std::string>> rows;
    for (std::size_t l = 0; l < options.lengths.size(); ++l)
      for (std::size_t m = 0; m < methods.size(); ++m) {
        std::vector<std::string> row{std::to_string(options.lengths[l]), methods[m]};
        for (const Summary& x : s.per_condition[m][l]) row.push_back(Cell(x));
        rows.push_back(row);
      }
    PrintTable("Table 6. Performance per condition (l: gap length in frames, n: missing markers): mean (SD) of RMSE "
               "in cm",
               header, rows);
  } else {
    // Table 7: start/end gaps, one block per method, with averages over each row and column.
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::vector<std::string> header{"l"};
      header.insert(header.end(), nheader.begin(), nheader.end());
      header.push_back("Average");
      std::vector<std::vector<std::string>> rows;
      for (std::size_t l = 0; l < options.lengths.size(); ++l) {
        std::vector<std::string> row{std::to_string(options.lengths[l])};
        for (const Summary& x : s.per_condition[m][l]) row.push_back(Cell(x));
        row.push_back(Cell(s.per_length[m][l]));
        rows.push_back(row);
      }
      std::vector<std::string> avg{"Average"};
      for (const Summary& x : s.per_count[m]) avg.push_back(Cell(x));
      avg.push_back(Cell(s.per_method[m]));
      rows.push_back(avg);
      PrintTable("Table 7. " + methods[m] + ", gaps at the start or end (l: gap length in frames, n: missing "
                 "markers): mean (SD) of RMSE in cm",
                 header, rows);
    }
  }
  // Time and unfilled samples per method.
  {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const ProtocolSummary::Time& t = s.time[m];
      char a[32], b[32], c[48];
      std::snprintf(a, sizeof a, "%.3f", t.total_seconds);
      std::snprintf(b, sizeof b, "%.4f", t.fills ? t.total_seconds / t.fills : 0.0);
      std::snprintf(c, sizeof c, "%zu of %zu", t.unfilled, t.samples);
      rows.push_back({methods[m], std::to_string(t.fills), a, b, c});
    }
    PrintTable("Time per method (wall clock of Fill) and samples left unfilled (penalised as in §4.5)",
               {"Method", "Fills", "Total s", "Mean s", "Unfilled samples"}, rows);
  }
  // Per-gap error estimates (auto): which method each gap got, and how close its estimate came to the error made.
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const ProtocolSummary::Estimates& e = s.estimates[m];
    if (e.gaps == 0) continue;
    std::vector<std::vector<std::string>> rows;
    for (const auto& [name, k] : e.chosen) {
      char share[32];
      std::snprintf(share, sizeof share, "%.1f %%", 100.0 * static_cast<double>(k) / static_cast<double>(e.gaps));
      rows.push_back({name, std::to_string(k), share});
    }
    PrintTable("Gaps per chosen method (" + methods[m] + ")", {"Chosen", "Gaps", "Share"}, rows);
    std::printf("%s estimates: %zu of %zu gaps (%.1f %%) within a factor of 2 of the measured per-gap RMSE; median "
                "estimate/measured %.2f\n",
                methods[m].c_str(), e.within_factor_2, e.gaps,
                100.0 * static_cast<double>(e.within_factor_2) / static_cast<double>(e.gaps), e.median_ratio);
  }
  for (const auto& n : result.notes) std::printf("note: %s\n", n.c_str());
}

std::string ProtocolJson(const ProtocolResult& result, const ProtocolOptions& options, const std::string& metric,
                         const std::string& calibration) {
  Json runs = Json::array();
  for (const ProtocolRun& r : result.runs) {
    Json run = {{"file", r.trial},
                {"length", r.length},
                {"markers", r.markers},
                {"combination", r.combination},
                {"seed", std::to_string(r.seed)},
                {"method", r.method},
                {"rmse_marker_mm", r.metrics.rmse_marker_mm},
                {"rmse_pose_mm", r.metrics.rmse_pose_mm},
                {"max_error_mm", r.metrics.max_error_mm},
                {"samples", r.metrics.samples},
                {"unfilled_samples", r.metrics.unfilled_samples},
                {"seconds", r.seconds}};
    if (!r.gaps.empty()) {
      Json gaps = Json::array();
      for (const GapEstimate& g : r.gaps)
        gaps.push_back({{"marker", g.marker},
                        {"first", g.first},
                        {"last", g.last},
                        {"method", g.method},
                        {"estimated_error_mm", g.estimated_mm},
                        {"rmse_mm", g.measured_mm}});
      run["gaps"] = std::move(gaps);
    }
    runs.push_back(std::move(run));
  }
  const Json doc = {{"placement", std::string(GapPlacementName(options.placement))},
                    {"metric", metric},
                    {"seed", std::to_string(options.seed)},
                    {"calibration", calibration},
                    {"runs", runs},
                    {"notes", result.notes}};
  return WriteJson(doc, {"runs"});
}


// A length in mm for a table: one decimal up to 10^5 mm, then three significant digits (a fill 10^12 m away).
std::string Millimetres(double v) {
  if (std::isnan(v)) return "-";
  if (!std::isfinite(v)) return "non-finite";
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 1e5 ? "%.1f" : "%.3g", v);
  return buf;
}

std::string Percent(double share) {
  if (std::isnan(share)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100.0 * share);
  return buf;
}

std::vector<std::string> OcclusionColumns(const OcclusionSummary& s) {
  char mean_s[32], max_s[32];
  std::snprintf(mean_s, sizeof mean_s, "%.3f", s.mean_seconds);
  std::snprintf(max_s, sizeof max_s, "%.3f", s.max_seconds);
  return {std::to_string(s.fills),
          Millimetres(s.mean_rmse_mm),
          Percent(s.mean_coverage),
          Percent(s.mean_coverage_supported),
          Percent(s.mean_coverage_fillable),
          std::to_string(s.implausible),
          Millimetres(s.worst_error_mm),
          mean_s,
          max_s};
}

void PrintOcclusions(const OcclusionResult& result, const std::vector<std::string>& recordings,
                     const std::vector<std::string>& trials, const OcclusionOptions& options) {
  std::printf("gapfill bench --masks-from: %zu recordings x %zu complete trials x %zu moves, %zu methods, seed %llu; "
              "errors in mm; implausible: a filled sample farther from the truth than %.0f %% of the diagonal of "
              "the truth's box, or not finite\n",
              recordings.size(), trials.size(), options.combinations, options.methods.size(),
              static_cast<unsigned long long>(options.seed), 100.0 * kImplausibleShare);
  const std::vector<std::string> columns{"Fills",         "RMSE mm",     "Coverage %", "Coverage >=3 %",
                                         "Of fillable %", "Implausible", "Worst mm",   "Mean s",
                                         "Max s"};
  auto select = [&](auto keep) {
    std::vector<const OcclusionRun*> out;
    for (const OcclusionRun& r : result.runs)
      if (keep(r)) out.push_back(&r);
    return out;
  };
  {
    std::vector<std::string> header{"Method"};
    header.insert(header.end(), columns.begin(), columns.end());
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : options.methods) {
      std::vector<std::string> row{m};
      const auto cols = OcclusionColumns(SummariseOcclusions(select([&](const OcclusionRun& r) { return r.method == m; })));
      row.insert(row.end(), cols.begin(), cols.end());
      rows.push_back(row);
    }
    PrintTable("Real occlusions per method: RMSE over the filled removed samples (mean over fills), coverage of the "
               "removed samples (all; in frames where at least 3 markers are still measured; of those, the ones the "
               "guard's rules of what the data support let a fill write), implausible samples (total), worst error, "
               "seconds per fill",
               header, rows);
  }
  {
    std::vector<std::string> header{"Recording", "Trial", "Method"};
    header.insert(header.end(), columns.begin(), columns.end());
    std::vector<std::vector<std::string>> rows;
    for (const auto& rec : recordings)
      for (const auto& trial : trials)
        for (const auto& m : options.methods) {
          const auto runs = select(
              [&](const OcclusionRun& r) { return r.recording == rec && r.trial == trial && r.method == m; });
          if (runs.empty()) continue;
          std::vector<std::string> row{rec, trial, m};
          const auto cols = OcclusionColumns(SummariseOcclusions(runs));
          row.insert(row.end(), cols.begin(), cols.end());
          rows.push_back(row);
        }
    PrintTable("Real occlusions per recording x complete trial x method", header, rows);
  }
  for (const auto& n : result.notes) std::printf("note: %s\n", n.c_str());
}

std::string OcclusionJson(const OcclusionResult& result, const OcclusionOptions& options) {
  Json runs = Json::array();
  for (const OcclusionRun& r : result.runs) {
    const OcclusionScore& s = r.score;
    runs.push_back({{"recording", r.recording},
                    {"trial", r.trial},
                    {"combination", r.combination},
                    {"seed", std::to_string(r.seed)},
                    {"offset", r.offset},
                    {"joined", r.joined},
                    {"method", r.method},
                    {"removed", s.removed},
                    {"filled", s.filled},
                    {"removed_supported", s.removed_supported},
                    {"filled_supported", s.filled_supported},
                    {"removed_fillable", s.removed_fillable},
                    {"filled_fillable", s.filled_fillable},
                    {"coverage", s.coverage()},
                    {"coverage_supported", s.coverage_supported()},
                    {"coverage_fillable", s.coverage_fillable()},
                    {"implausible", s.implausible},
                    {"rmse_mm", s.rmse_mm},
                    {"worst_error_mm", s.worst_error_mm},
                    {"diagonal_mm", s.diagonal_mm},
                    {"seconds", r.seconds}});
  }
  const Json doc = {{"experiment", "real-occlusions"},
                    {"seed", std::to_string(options.seed)},
                    {"combinations", options.combinations},
                    {"implausible_share", kImplausibleShare},
                    {"runs", runs},
                    {"notes", result.notes}};
  return WriteJson(doc, {"runs"});
}

// bench --masks-from RECORDING (repeatable) COMPLETE... [--methods] [--seed] [--combos] [--json].
int BenchOcclusions(const Args& args) {
  for (const char* grid : {"lengths", "markers", "where", "metric", "calibration"})
    if (args.has(grid))
      Usage(std::string("--") + grid + " does not apply with --masks-from: the recordings' own gaps replace the "
            "knockout grid, and no calibration trial is used");
  if (args.positional.empty()) Usage("bench --masks-from needs at least one complete trial FILE");
  OcclusionOptions options;
  options.methods = MethodsOption(args);
  const long combos = args.integer("combos", 1);
  if (combos < 1) Usage("--combos: must be at least 1");
  options.combinations = static_cast<std::size_t>(combos);
  options.seed = SeedOption(args, 1);

  // Every input is read and checked before the first fill, so a bad file fails at once, not hours in.
  std::vector<Trial> recordings, trials;
  std::vector<std::string> recording_names, trial_names;
  auto read_all = [](const std::vector<std::string>& paths, void (*check)(const Trial&), std::vector<Trial>& read,
                     std::vector<std::string>& names) {
    for (const auto& path : paths) {
      read.push_back(ReadTrialFile(path));
      names.push_back(BaseName(path));
      try {
        check(read.back());
      } catch (const Error& e) {
        throw Failure(kBadInput, path, e.what());
      }
    }
  };
  read_all(args.options.at("masks-from"), CheckNaturalGaps, recordings, recording_names);
  read_all(args.positional, CheckCompleteTrial, trials, trial_names);
  OcclusionResult all;
  for (std::size_t i = 0; i < recordings.size(); ++i)
    for (std::size_t j = 0; j < trials.size(); ++j) {
      std::fprintf(stderr, "gapfill bench: %s on %s (%zu frames, %zu markers)\n", recording_names[i].c_str(),
                   trial_names[j].c_str(), trials[j].frames, trials[j].markers());
      Progress progress;
      OcclusionResult one;
      try {
        one = RunOcclusions(recordings[i], recording_names[i], trials[j], trial_names[j], options, progress);
      } catch (const Error& e) {
        throw Failure(kBadInput, args.options.at("masks-from")[i] + " on " + args.positional[j], e.what());
      }
      all.runs.insert(all.runs.end(), one.runs.begin(), one.runs.end());
      all.notes.insert(all.notes.end(), one.notes.begin(), one.notes.end());
    }
  PrintOcclusions(all, recording_names, trial_names, options);
  if (auto json_path = args.get("json")) WriteTextFile(*json_path, OcclusionJson(all, options));
  return kOk;
}

}  // namespace

int Bench(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(
      argv, {"methods", "lengths", "markers", "combos", "where", "seed", "json", "metric", "calibration", "masks-from"},
      {});
  if (args.has("masks-from")) return BenchOcclusions(args);
  if (args.positional.empty()) Usage("bench needs at least one trial FILE");
  ProtocolOptions options;
  options.methods = MethodsOption(args);
  options.lengths = SizeList(args, "lengths", "60,120,240,600");
  options.marker_counts = SizeList(args, "markers", "1,2,4,6,8,10,12,14");
  const long combos = args.integer("combos", 4);
  if (combos < 1) Usage("--combos: must be at least 1");
  options.combinations = static_cast<std::size_t>(combos);
  options.placement = PlacementOption(args);
  options.seed = SeedOption(args, 1);
  const std::string metric = args.get("metric").value_or("marker");
  if (metric != "marker" && metric != "pose") Usage("--metric: '" + metric + "' is not marker or pose");
  const std::string calibration = args.get("calibration").value_or("original");
  if (calibration != "original" && calibration != "none")
    Usage("--calibration: '" + calibration + "' is not original or none");
  options.calibrate_on_original = calibration == "original";

  ProtocolResult all;
  std::vector<std::string> files;
  for (const auto& path : args.positional) {
    const Trial original = ReadTrialFile(path);
    const std::string name = BaseName(path);
    files.push_back(name);
    std::fprintf(stderr, "gapfill bench: %s (%zu frames, %zu markers)\n", name.c_str(), original.frames,
                 original.markers());
    Progress progress;
    ProtocolResult one = RunProtocol(original, name, options, progress);
    all.runs.insert(all.runs.end(), one.runs.begin(), one.runs.end());
    all.notes.insert(all.notes.end(), one.notes.begin(), one.notes.end());
  }
  PrintProtocol(all, files, options, metric == "marker" ? RmseReading::kMarker : RmseReading::kPose, metric);
  if (auto json_path = args.get("json")) WriteTextFile(*json_path, ProtocolJson(all, options, metric, calibration));
  return kOk;
}

}  // namespace gapfill::cli
