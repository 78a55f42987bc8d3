// gapfill bench FILES... : the experiment of §4.2-4.5 over any trials. For every file × gap length × number of
// missing markers × combination: knock out (Knockout, seed from KnockoutSeed), fill with every method (Fill),
// score against the original (Evaluate, unfilled samples penalised), and print the paper's Tables 4-7 in cm.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli.h"
#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gapfill/metrics.h"

namespace gapfill::cli {
namespace {

// One gap of a run whose method estimates its own error (auto): its choice, its estimate and the measured RMSE.
struct GapEstimate {
  std::size_t marker, first, last;
  std::string method;
  double estimated_mm, measured_mm;  // measured: RMSE over the gap's samples against the truth, mm
};

struct Run {
  std::string file;
  std::size_t length, markers, combination;
  std::uint64_t seed;
  std::string method;
  Metrics metrics;
  double seconds;
  std::vector<GapEstimate> gaps;  // empty unless the method reported error estimates
};

// The gaps of `report` that carry an error estimate, each with the RMSE (mm) the fill made on it.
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

std::string BaseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct Summary {
  std::size_t n = 0;
  double mean = 0, median = 0, sd = 0, iqr = 0, min = 0, max = 0;
};

// Quantile by linear interpolation between order statistics (numpy's default, as a Python script would get).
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
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;  // sample SD (n − 1)
  s.median = Quantile(v, 0.5);
  s.iqr = Quantile(v, 0.75) - Quantile(v, 0.25);
  s.min = v.front();
  s.max = v.back();
  return s;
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

}  // namespace

int Bench(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(
      argv, {"methods", "lengths", "markers", "combos", "where", "seed", "json", "metric", "calibration"}, {});
  if (args.positional.empty()) Usage("bench needs at least one trial FILE");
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
  const auto lengths = SizeList(args, "lengths", "60,120,240,600");
  const auto counts = SizeList(args, "markers", "1,2,4,6,8,10,12,14");
  const long combos = args.integer("combos", 4);
  if (combos < 1) Usage("--combos: must be at least 1");
  const GapPlacement placement = PlacementOption(args);
  const std::uint64_t base_seed = SeedOption(args, 1);
  const std::string metric = args.get("metric").value_or("marker");
  if (metric != "marker" && metric != "pose") Usage("--metric: '" + metric + "' is not marker or pose");
  const std::string calibration = args.get("calibration").value_or("original");
  if (calibration != "original" && calibration != "none")
    Usage("--calibration: '" + calibration + "' is not original or none");

  std::vector<Run> runs;
  std::vector<std::string> notes, files;
  for (const auto& path : args.positional) {
    const Trial truth = ReadTrialFile(path);
    const std::string name = BaseName(path);
    files.push_back(name);
    std::fprintf(stderr, "gapfill bench: %s (%zu frames, %zu markers)\n", name.c_str(), truth.frames,
                 truth.markers());
    // §4.3: the original sequence (fully labelled, no gaps) is the calibration trial; a trial that has gaps of
    // its own cannot serve, so methods then calibrate on the knocked-out trial itself.
    const Trial* calib = calibration == "original" && MissingFraction(truth) == 0.0 ? &truth : nullptr;
    for (std::size_t length : lengths) {
      if (truth.frames < KnockoutMinimumFrames(length, placement)) {
        notes.push_back(name + ": skipped " + std::to_string(length) + "-frame gaps: the trial has " +
                        std::to_string(truth.frames) + " frames, they need at least " +
                        std::to_string(KnockoutMinimumFrames(length, placement)));
        continue;
      }
      for (std::size_t count : counts)
        for (std::size_t c = 0; c < static_cast<std::size_t>(combos); ++c) {
          const std::uint64_t seed = KnockoutSeed(base_seed, name, length, count, c);
          Trial gapped = truth;
          KnockoutMask mask;
          try {
            mask = gapfill::Knockout(gapped, {length, count, placement, seed});
          } catch (const Error& e) {
            notes.push_back(name + ": " + e.what());
            break;  // the other combinations of this configuration would fail the same way
          }
          for (const auto& method : methods) {
            FillOptions options;
            options.method = method;
            const auto start = std::chrono::steady_clock::now();
            FillResult filled;
            try {
              filled = Fill(gapped, options, {}, calib);
            } catch (const Error& e) {  // a method refusing this trial: say so, and score it as filling nothing
              notes.push_back(name + ": " + method + " (" + std::to_string(length) + " frames, " +
                                std::to_string(count) + " markers, seed " + std::to_string(seed) +
                                ") failed and counts as filling nothing: " + e.what());
              filled.trial = gapped;
            }
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            runs.push_back({name, length, count, c, seed, method, Evaluate(truth, filled.trial, mask), seconds,
                            GapEstimates(truth, filled)});
          }
        }
    }
  }

  auto value_cm = [&](const Run& r) {
    return (metric == "marker" ? r.metrics.rmse_marker_mm : r.metrics.rmse_pose_mm) / 10.0;
  };
  auto select = [&](auto keep) {
    std::map<std::string, std::vector<double>> by_method;
    for (const Run& r : runs)
      if (keep(r)) by_method[r.method].push_back(value_cm(r));
    return by_method;
  };
  const char* where = placement == GapPlacement::kMiddle ? "gaps in the middle" : "gaps at the start or end";
  std::printf("gapfill bench: %zu trials, %zu runs per method, %s, seed %llu; RMSE %s (rmse_%s_mm) in cm\n",
              files.size(), methods.empty() ? 0 : runs.size() / methods.size(), where,
              static_cast<unsigned long long>(base_seed), metric == "marker" ? "per marker" : "per pose",
              metric.c_str());

  // Table 4: summary per method.
  {
    const auto all = select([](const Run&) { return true; });
    std::vector<std::string> header{"Statistic"};
    std::vector<Summary> s;
    for (const auto& m : methods) {
      header.push_back(m);
      auto it = all.find(m);
      s.push_back(Summarise(it == all.end() ? std::vector<double>{} : it->second));
    }
    std::vector<std::vector<std::string>> rows;
    const char* names[] = {"Mean", "Median", "SD", "IQR", "Min", "Max"};
    for (int k = 0; k < 6; ++k) {
      std::vector<std::string> row{names[k]};
      for (const Summary& x : s) {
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
    for (const auto& f : files) header.push_back(f);
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : methods) {
      std::vector<std::string> row{m};
      for (const auto& f : files) {
        const auto sel = select([&](const Run& r) { return r.file == f && r.method == m; });
        row.push_back(sel.empty() ? "-" : Cell(Summarise(sel.begin()->second)));
      }
      rows.push_back(row);
    }
    PrintTable(std::string("Table 5. Performance per trial, ") + where + ": mean (SD) of RMSE in cm", header, rows);
  }
  std::vector<std::string> nheader;
  for (std::size_t n : counts) nheader.push_back("n = " + std::to_string(n));
  if (placement == GapPlacement::kMiddle) {
    // Table 6: gap length × number of missing markers, per method.
    std::vector<std::string> header{"l", "Method"};
    header.insert(header.end(), nheader.begin(), nheader.end());
    std::vector<std::vector<std::string>> rows;
    for (std::size_t l : lengths)
      for (const auto& m : methods) {
        std::vector<std::string> row{std::to_string(l), m};
        for (std::size_t n : counts) {
          const auto sel = select([&](const Run& r) { return r.length == l && r.markers == n && r.method == m; });
          row.push_back(sel.empty() ? "-" : Cell(Summarise(sel.begin()->second)));
        }
        rows.push_back(row);
      }
    PrintTable("Table 6. Performance per condition (l: gap length in frames, n: missing markers): mean (SD) of RMSE "
               "in cm",
               header, rows);
  } else {
    // Table 7: start/end gaps, one block per method, with averages over each row and column.
    for (const auto& m : methods) {
      std::vector<std::string> header{"l"};
      header.insert(header.end(), nheader.begin(), nheader.end());
      header.push_back("Average");
      std::vector<std::vector<std::string>> rows;
      auto cell = [&](auto keep) {
        const auto sel = select([&](const Run& r) { return r.method == m && keep(r); });
        return sel.empty() ? std::string("-") : Cell(Summarise(sel.begin()->second));
      };
      for (std::size_t l : lengths) {
        std::vector<std::string> row{std::to_string(l)};
        for (std::size_t n : counts) row.push_back(cell([&](const Run& r) { return r.length == l && r.markers == n; }));
        row.push_back(cell([&](const Run& r) { return r.length == l; }));
        rows.push_back(row);
      }
      std::vector<std::string> avg{"Average"};
      for (std::size_t n : counts) avg.push_back(cell([&](const Run& r) { return r.markers == n; }));
      avg.push_back(cell([](const Run&) { return true; }));
      rows.push_back(avg);
      PrintTable("Table 7. " + m + ", gaps at the start or end (l: gap length in frames, n: missing markers): mean "
                 "(SD) of RMSE in cm",
                 header, rows);
    }
  }
  // Time and unfilled samples per method.
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : methods) {
      double seconds = 0;
      std::size_t fills = 0, samples = 0, unfilled = 0;
      for (const Run& r : runs)
        if (r.method == m) {
          seconds += r.seconds;
          ++fills;
          samples += r.metrics.samples;
          unfilled += r.metrics.unfilled_samples;
        }
      char a[32], b[32], c[48];
      std::snprintf(a, sizeof a, "%.3f", seconds);
      std::snprintf(b, sizeof b, "%.4f", fills ? seconds / fills : 0.0);
      std::snprintf(c, sizeof c, "%zu of %zu", unfilled, samples);
      rows.push_back({m, std::to_string(fills), a, b, c});
    }
    PrintTable("Time per method (wall clock of Fill) and samples left unfilled (penalised as in §4.5)",
               {"Method", "Fills", "Total s", "Mean s", "Unfilled samples"}, rows);
  }
  // Per-gap error estimates (auto): which method each gap got, and how close its estimate came to the error made.
  for (const auto& m : methods) {
    std::size_t total = 0, within = 0;
    std::map<std::string, std::size_t> chosen;
    std::vector<double> ratios;
    for (const Run& r : runs)
      if (r.method == m)
        for (const GapEstimate& g : r.gaps) {
          ++total;
          ++chosen[g.method];
          const double ratio = g.estimated_mm / g.measured_mm;
          ratios.push_back(ratio);
          if (ratio >= 0.5 && ratio <= 2.0) ++within;
        }
    if (total == 0) continue;
    std::vector<std::vector<std::string>> rows;
    for (const auto& [name, k] : chosen) {
      char share[32];
      std::snprintf(share, sizeof share, "%.1f %%", 100.0 * static_cast<double>(k) / static_cast<double>(total));
      rows.push_back({name, std::to_string(k), share});
    }
    PrintTable("Gaps per chosen method (" + m + ")", {"Chosen", "Gaps", "Share"}, rows);
    std::sort(ratios.begin(), ratios.end());
    std::printf("%s estimates: %zu of %zu gaps (%.1f %%) within a factor of 2 of the measured per-gap RMSE; median "
                "estimate/measured %.2f\n",
                m.c_str(), within, total, 100.0 * static_cast<double>(within) / static_cast<double>(total),
                Quantile(ratios, 0.5));
  }
  for (const auto& s : notes) std::printf("note: %s\n", s.c_str());

  if (auto json_path = args.get("json")) {
    std::ostringstream o;
    o << "{\n  \"placement\": \"" << GapPlacementName(placement) << "\",\n  \"metric\": \"" << metric
      << "\",\n  \"seed\": \"" << base_seed << "\",\n  \"calibration\": \"" << calibration << "\",\n  \"runs\": [";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      o << (i ? "," : "") << "\n    {\"file\": " << JsonString(r.file) << ", \"length\": " << r.length
        << ", \"markers\": " << r.markers << ", \"combination\": " << r.combination << ", \"seed\": \"" << r.seed
        << "\", \"method\": " << JsonString(r.method) << ", \"rmse_marker_mm\": "
        << JsonNumber(r.metrics.rmse_marker_mm) << ", \"rmse_pose_mm\": " << JsonNumber(r.metrics.rmse_pose_mm)
        << ", \"max_error_mm\": " << JsonNumber(r.metrics.max_error_mm) << ", \"samples\": " << r.metrics.samples
        << ", \"unfilled_samples\": " << r.metrics.unfilled_samples << ", \"seconds\": " << JsonNumber(r.seconds);
      if (!r.gaps.empty()) {
        o << ", \"gaps\": [";
        for (std::size_t k = 0; k < r.gaps.size(); ++k) {
          const GapEstimate& g = r.gaps[k];
          o << (k ? ", " : "") << "{\"marker\": " << g.marker << ", \"first\": " << g.first << ", \"last\": " << g.last
            << ", \"method\": " << JsonString(g.method) << ", \"estimated_error_mm\": " << JsonNumber(g.estimated_mm)
            << ", \"rmse_mm\": " << JsonNumber(g.measured_mm) << "}";
        }
        o << "]";
      }
      o << "}";
    }
    o << (runs.empty() ? "" : "\n  ") << "],\n  \"notes\": [";
    for (std::size_t i = 0; i < notes.size(); ++i) o << (i ? ", " : "") << JsonString(notes[i]);
    o << "]\n}\n";
    WriteTextFile(*json_path, o.str());
  }
  return kOk;
}

}  // namespace gapfill::cli
