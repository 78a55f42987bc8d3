// gapfill-synth: writes the synthetic walker (walker.h) as a trial file.
//   gapfill-synth [--frames N] [--rate R] [--seed S] [--markers M] [--gaps] -o OUT.c3d|.csv|.trc|.tsv
// --markers M (41-1000) adds cluster markers fixed to the body segments (AddClusterMarkers), for big trials.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "../cli/cli.h"
#include "gapfill/error.h"
#include "walker.h"

namespace {

constexpr const char* kUsage =
    "gapfill-synth [--frames N] [--rate R] [--seed S] [--markers M] [--gaps] -o OUT   (OUT: .c3d, .csv, .trc or .tsv)";

int Run(const std::vector<std::string>& argv) {
  using namespace gapfill;
  const cli::Args args = cli::ParseArgs(argv, {"frames", "rate", "seed", "markers", "output"}, {"gaps", "help"});
  if (args.has("help")) {
    std::printf("usage: %s\n", kUsage);
    return cli::kOk;
  }
  if (!args.positional.empty()) cli::Usage("unexpected argument '" + args.positional[0] + "'");
  synth::WalkerOptions o;
  const long frames = args.integer("frames", static_cast<long>(o.frames));
  const long seed = args.integer("seed", static_cast<long>(o.seed));
  if (frames < 1) cli::Usage("--frames: must be at least 1");
  if (seed < 0) cli::Usage("--seed: must not be negative");
  o.frames = static_cast<std::size_t>(frames);
  o.rate = args.number("rate", o.rate);
  o.seed = static_cast<std::uint64_t>(seed);
  const std::string out = args.require("output");
  Trial trial = synth::MakeWalker(o);
  if (args.has("gaps")) synth::AddOcclusionGaps(trial, o.seed);
  if (args.has("markers")) {
    const long markers = args.integer("markers", 41);
    if (markers < 41 || markers > 1000) cli::Usage("--markers: must be in [41, 1000] (the walker has 41)");
    synth::AddClusterMarkers(trial, static_cast<std::size_t>(markers), o.seed);
  }
  cli::WriteTrialFile(trial, out);
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const gapfill::cli::Failure& f) {
    if (f.file.empty()) std::fprintf(stderr, "gapfill-synth: %s\n", f.what());
    else std::fprintf(stderr, "gapfill-synth: %s: %s\n", f.file.c_str(), f.what());
    if (f.status == gapfill::cli::kUsage) std::fprintf(stderr, "usage: %s\n", kUsage);
    return f.status;
  } catch (const gapfill::Error& e) {
    std::fprintf(stderr, "gapfill-synth: %s\n", e.what());
    return gapfill::cli::kUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gapfill-synth: internal error: %s\n", e.what());
    return 1;
  }
}
