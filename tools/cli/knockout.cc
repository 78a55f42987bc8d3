// gapfill knockout IN -o OUT --length L --markers N --where middle|edge --seed S --mask M.json
// gapfill eval --truth T --filled F --mask M.json [--json]
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <iterator>

#include "cli.h"
#include "gapfill/error.h"
#include "gapfill/formats.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"

namespace gapfill::cli {

std::uint64_t SeedOption(const Args& args, std::uint64_t fallback) {
  const auto v = args.get("seed");
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  const unsigned long long s = std::strtoull(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || (*v)[0] == '-' || errno == ERANGE)
    Usage("--seed: '" + *v + "' is not an integer in [0, 2^64)");
  return s;
}

GapPlacement PlacementOption(const Args& args) {
  const std::string where = args.get("where").value_or("middle");
  if (where == "middle") return GapPlacement::kMiddle;
  if (where == "edge") return GapPlacement::kEdge;
  Usage("--where: '" + where + "' is not middle or edge");
}

namespace {

// True when `bytes`, read back, has every sample of `mask` missing: the gaps survived the writer.
bool KeepsGaps(const std::vector<std::uint8_t>& bytes, const KnockoutMask& mask) {
  Trial back;
  try {
    back = ReadTrial(bytes);
  } catch (const Error&) {
    return false;
  }
  if (back.frames != mask.frames || back.markers() != mask.markers) return false;
  for (std::size_t s = 0; s < mask.removed.size(); ++s)
    if (mask.removed[s] && back.state[s] != SampleState::kMissing) return false;
  return true;
}

// Writes the knocked-out trial and checks that the removed samples read back as missing. A C3D written over its
// source file keeps the source's bytes for every sample that is not kFilled (c3d.h), so it cannot hold the new
// gaps; then a new C3D is written instead, without the source's other data, and a note says so.
void WriteGapped(const Trial& trial, const KnockoutMask& mask, const std::string& path) {
  const auto format = OutputFormatFor(path, trial);
  if (!format) Usage(path + ": unknown output extension (use .c3d, .csv, .tsv or .trc)");
  std::string problem = "the written file does not read back with the removed samples missing";
  auto attempt = [&](const Trial& t, std::vector<std::uint8_t>& bytes) {
    try {
      bytes = WriteTrial(t, *format);
    } catch (const Error& e) {
      problem = e.what();
      return false;
    }
    return KeepsGaps(bytes, mask);
  };
  std::vector<std::uint8_t> bytes;
  bool ok = attempt(trial, bytes);
  if (!ok && *format == FileFormat::kC3d && !trial.source.bytes.empty()) {
    Trial fresh = trial;
    fresh.source.bytes.clear();
    ok = attempt(fresh, bytes);
    if (ok)
      std::fprintf(stderr, "gapfill: %s: note: wrote a new C3D with the markers only (a C3D written over its "
                   "source keeps every sample that was not filled, so it could not hold the new gaps)\n",
                   path.c_str());
  }
  if (!ok) throw Failure(kCannotWrite, path, problem);
  WriteTextFile(path, std::string(bytes.begin(), bytes.end()));
}

std::size_t PositiveOption(const Args& args, const std::string& name) {
  const long v = args.integer(name, -1);
  if (!args.has(name)) Usage("missing --" + name);
  if (v < 1) Usage("--" + name + ": must be at least 1");
  return static_cast<std::size_t>(v);
}

}  // namespace

int Knockout(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(argv, {"output", "length", "markers", "where", "seed", "mask"}, {});
  if (args.positional.size() != 1) Usage("knockout takes exactly one input FILE");
  KnockoutSpec spec;
  spec.length = PositiveOption(args, "length");
  spec.markers = PositiveOption(args, "markers");
  spec.placement = PlacementOption(args);
  spec.seed = SeedOption(args, 1);
  const std::string out = args.require("output"), mask_path = args.require("mask");
  Trial trial = ReadTrialFile(args.positional[0]);
  KnockoutMask mask;
  try {
    mask = gapfill::Knockout(trial, spec);
  } catch (const Error& e) {
    throw Failure(kUsage, args.positional[0], e.what());
  }
  WriteGapped(trial, mask, out);
  WriteTextFile(mask_path, MaskToJson(mask));
  std::printf("removed %zu samples of %zu markers (", mask.removed_samples(), mask.marker_indices.size());
  for (std::size_t i = 0; i < mask.labels.size(); ++i) std::printf("%s%s", i ? ", " : "", mask.labels[i].c_str());
  std::printf(") over frame indices");
  for (std::size_t i = 0; i < mask.windows.size(); ++i)
    std::printf("%s %zu-%zu", i ? "," : "", mask.windows[i].first, mask.windows[i].last);
  std::printf("\n");
  return kOk;
}

int Eval(const std::vector<std::string>& argv) {
  const Args args = ParseArgs(argv, {"truth", "filled", "mask"}, {"json"});
  if (!args.positional.empty()) Usage("eval takes no positional arguments (use --truth, --filled, --mask)");
  const std::string truth_path = args.require("truth"), filled_path = args.require("filled");
  const std::string mask_path = args.require("mask");
  const Trial truth = ReadTrialFile(truth_path);
  const Trial filled = ReadTrialFile(filled_path);
  const auto bytes = ReadBytes(mask_path);
  KnockoutMask mask;
  try {
    mask = MaskFromJson(std::string(bytes.begin(), bytes.end()), truth.frames, truth.markers());
  } catch (const Error& e) {
    throw Failure(kBadInput, mask_path, e.what());
  }
  for (std::size_t i = 0; i < mask.labels.size(); ++i)
    if (mask.labels[i] != truth.labels[mask.marker_indices[i]])
      throw Failure(kBadInput, mask_path,
                    "the mask's marker " + std::to_string(mask.marker_indices[i]) + " is " + mask.labels[i] +
                        " but the truth's is " + truth.labels[mask.marker_indices[i]] + " (a mask of another trial?)");
  Metrics m;
  try {
    m = Evaluate(truth, filled, mask);
  } catch (const Error& e) {
    throw Failure(kBadInput, filled_path, e.what());
  }
  if (args.has("json")) {
    const Json doc = {{"rmse_marker_mm", m.rmse_marker_mm},
                      {"rmse_pose_mm", m.rmse_pose_mm},
                      {"max_error_mm", m.max_error_mm},
                      {"samples", m.samples},
                      {"frames", m.frames},
                      {"unfilled_samples", m.unfilled_samples},
                      {"penalty_sq_mm2", m.penalty_sq_mm2},
                      {"penalty_from_bounding_box", m.penalty_from_bounding_box}};
    std::cout << WriteJsonLine(doc) << "\n";
    return kOk;
  }
  std::printf("rmse per marker: %.3f mm   (sqrt of the mean squared error over removed samples)\n", m.rmse_marker_mm);
  std::printf("rmse per pose:   %.3f mm   (squared errors summed over a frame's removed markers, mean over frames)\n",
              m.rmse_pose_mm);
  std::printf("max error:       %.3f mm   (over filled samples)\n", m.max_error_mm);
  std::printf("samples:         %zu removed in %zu frames, %zu left unfilled\n", m.samples, m.frames,
              m.unfilled_samples);
  if (m.unfilled_samples)
    std::printf("penalty:         %s\n",
                m.penalty_from_bounding_box
                    ? "nothing was filled: unfilled samples scored by the distance to the far faces of the body's box at that frame"
                    : "unfilled samples scored with the largest squared error per axis of the filled ones");
  return kOk;
}

}  // namespace gapfill::cli
