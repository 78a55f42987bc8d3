// gapfill info FILE [--json]
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "gapfill/gaps.h"

namespace gapfill::cli {

int Info(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(argv, {}, {"json"});
  if (args.positional.size() != 1) Usage("info takes exactly one FILE");
  const std::string& path = args.positional[0];
  const Trial t = ReadTrialFile(path);
  const auto gaps = FindGaps(t);
  std::vector<const PointChannel*> others;
  for (const auto& p : t.source.points)
    if (p.kind != PointKind::kMarker) others.push_back(&p);

  if (args.has("json")) {
    Json other_points = Json::array(), gap_rows = Json::array();
    for (const PointChannel* p : others)
      other_points.push_back({{"label", p->label}, {"kind", std::string(PointKindName(p->kind))}});
    for (const Gap& g : gaps)
      gap_rows.push_back({{"marker", t.labels[g.marker]}, {"marker_index", g.marker}, {"first", g.first}, {"last", g.last}});
    const Json doc = {{"file", path},
                      {"format", std::string(FormatName(t.source.format))},
                      {"variant", t.source.variant},
                      {"markers", t.labels},
                      {"file_labels", t.file_labels},
                      {"other_points", other_points},
                      {"frames", t.frames},
                      {"declared_frames", t.source.declared_frames},
                      {"first_frame", t.first_frame},
                      {"rate", t.rate},
                      {"units", std::string(UnitsName(t.units))},
                      {"analog_channels", t.source.analog_channels},
                      {"analog_rate", t.source.analog_rate},
                      {"missing_fraction", MissingFraction(t)},
                      {"notes", t.source.notes},
                      {"gaps", gap_rows}};
    std::cout << WriteJson(doc, {"gaps"});
    return kOk;
  }

  std::printf("%s\n", path.c_str());
  std::printf("  format:       %s%s%s\n", std::string(FormatName(t.source.format)).c_str(),
              t.source.variant.empty() ? "" : ", ", t.source.variant.c_str());
  std::printf("  markers:      %zu", t.markers());
  if (!others.empty()) std::printf(" (and %zu points that are not markers)", others.size());
  std::printf("\n  frames:       %zu (first frame %lld)", t.frames, static_cast<long long>(t.first_frame));
  if (t.source.declared_frames != t.frames) std::printf(", header declares %llu", static_cast<unsigned long long>(t.source.declared_frames));
  std::printf("\n  rate:         %g Hz\n  units:        %s\n", t.rate, std::string(UnitsName(t.units)).c_str());
  if (t.source.analog_channels)
    std::printf("  analog:       %zu channels at %g Hz\n", t.source.analog_channels, t.source.analog_rate);
  std::printf("  missing:      %.2f %% of marker samples, %zu gaps\n", 100.0 * MissingFraction(t), gaps.size());
  for (const auto& n : t.source.notes) std::printf("  note:         %s\n", n.c_str());
  if (!others.empty()) {
    std::printf("  not markers: ");
    for (std::size_t i = 0; i < others.size(); ++i)
      std::printf("%s %s (%s)", i ? "," : "", others[i]->label.c_str(),
                  std::string(PointKindName(others[i]->kind)).c_str());
    std::printf("\n");
  }
  if (!gaps.empty()) {
    std::printf("  gaps (marker: first-last frame index, length):\n");
    for (const auto& g : gaps)
      std::printf("    %s: %zu-%zu (%zu)\n", t.labels[g.marker].c_str(), g.first, g.last, g.length());
  }
  return kOk;
}

int Convert(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(argv, {"output"}, {});
  if (args.positional.size() != 1) Usage("convert takes exactly one input FILE");
  const Trial t = ReadTrialFile(args.positional[0]);
  WriteTrialFile(t, args.require("output"));
  return kOk;
}

}  // namespace gapfill::cli
