// gomes2021's speed on the heaviest configuration of the paper: 14 markers missing in two 600-frame gaps, on a
// 3990-frame, 41-marker trial (hdm05_mm_01-02_03.c3d's size). By default on a generated walking figure of that
// size; `--trial=FILE` runs on a real recording instead (any format gapfill reads).
//
// Benchmarks:
//   Fill/<scale>              Fill() end to end; scale 1, 2, 4 multiplies frames and markers (and missing markers)
//   ParallelFill/<threads>    the same fill (scale 1) by ParallelFill (tools/parallel) on 1 and 2 threads: the
//                             split's passes and parts as jobs on std::thread; /1 is Fill() itself
//   SplitJobsInOneThread/<n>  every job of SplitJobs(split, n) run one after the other, and the fusion: the work
//                             the threads share, against Fill/1's (more jobs balance better but each reruns the
//                             filters of its markers' pass)
//   AuxiliaryMarkers          §3.1.1 alone
//   PassWithoutGaps           one pass over the same trial with nothing missing: filters and running statistics,
//                             no solves; twice this is what the two passes spend outside the solver
//   ForwardPassWithGaps       one pass with the gaps, with its solver counters
// Counters: problems solved, solver iterations, per fill.
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "body_trial.h"
#include "fill/gomes2021/auxiliary_markers.h"
#include "fill/gomes2021/passes.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "parallel_fill.h"

namespace {

std::optional<std::string>& TrialPath() {
  static std::optional<std::string> path;
  return path;
}

// The base trial (scale 1): the file given, or a generated figure of 3990 frames × 41 markers.
gapfill::Trial BaseTrial(std::size_t scale) {
  if (TrialPath() && scale == 1) {
    std::ifstream in(*TrialPath(), std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return gapfill::ReadTrial(bytes);
  }
  return gapfill::testing::BodyTrial(3990 * scale, scale);
}

// 14 of every 41 markers missing in two non-overlapping 600-frame gaps (in the first and second half).
gapfill::Trial WithGaps(gapfill::Trial t) {
  const std::size_t n = t.markers(), missing = (14 * n + 40) / 41;
  for (std::size_t k = 0; k < missing; ++k) {
    const std::size_t m = (k * 41 / 14 + 1) % n;  // spread over the body
    for (std::size_t start : {t.frames / 4 - 300 + 3 * k, 3 * t.frames / 4 - 300 + 5 * k})
      for (std::size_t f = start; f < start + 600 && f < t.frames; ++f) {
        double* p = t.at(f, m);
        p[0] = p[1] = p[2] = 0.0;
        t.state[t.sample(f, m)] = gapfill::SampleState::kMissing;
      }
  }
  return t;
}

void Fill(benchmark::State& state) {
  const gapfill::Trial t = WithGaps(BaseTrial(static_cast<std::size_t>(state.range(0))));
  std::size_t filled = 0;
  for (auto _ : state) {
    const gapfill::FillResult r = gapfill::Fill(t, gapfill::FillOptions{});
    filled = r.report.samples_filled;
    benchmark::DoNotOptimize(r.trial.xyz.data());
  }
  state.counters["frames"] = static_cast<double>(t.frames);
  state.counters["markers"] = static_cast<double>(t.markers());
  state.counters["filled"] = static_cast<double>(filled);
}
BENCHMARK(Fill)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void ParallelFill(benchmark::State& state) {
  const gapfill::Trial t = WithGaps(BaseTrial(1));
  const unsigned threads = static_cast<unsigned>(state.range(0));
  std::size_t filled = 0;
  for (auto _ : state) {
    const gapfill::FillResult r = gapfill::ParallelFill(t, gapfill::FillOptions{}, threads);
    filled = r.report.samples_filled;
    benchmark::DoNotOptimize(r.trial.xyz.data());
  }
  state.counters["threads"] = static_cast<double>(threads);
  state.counters["filled"] = static_cast<double>(filled);
}
BENCHMARK(ParallelFill)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void SplitJobsInOneThread(benchmark::State& state) {
  const gapfill::Trial t = WithGaps(BaseTrial(1));
  const gapfill::FillOptions o;
  std::size_t jobs = 0;
  for (auto _ : state) {
    const gapfill::SplitFill split(t, o);
    const auto list = gapfill::SplitJobs(split, static_cast<std::size_t>(state.range(0)));
    std::vector<gapfill::PassEstimates> passes;
    for (const auto& job : list) passes.push_back(split.Run(job.direction, job.parts));
    std::vector<const gapfill::PassEstimates*> given;
    for (const auto& p : passes) given.push_back(&p);
    benchmark::DoNotOptimize(gapfill::FuseFillPasses(t, o, given).trial.xyz.data());
    jobs = list.size();
  }
  state.counters["jobs"] = static_cast<double>(jobs);
}
BENCHMARK(SplitJobsInOneThread)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

void AuxiliaryMarkers(benchmark::State& state) {
  const gapfill::Trial t = WithGaps(BaseTrial(1));
  for (auto _ : state) benchmark::DoNotOptimize(gapfill::gomes::FindAuxiliaryMarkers(t, 6, 30.0));
}
BENCHMARK(AuxiliaryMarkers)->Unit(benchmark::kMillisecond);

// One forward pass through the whole trial with the default options' settings; returns its counters.
gapfill::gomes::PassCounters ForwardPass(const gapfill::Trial& t, const std::vector<std::vector<std::size_t>>& aux) {
  gapfill::gomes::UkfSettings ukf;
  ukf.dt = 1.0 / t.rate;
  gapfill::gomes::PassSettings settings;
  settings.dt = ukf.dt;
  gapfill::gomes::SharedGain gain(ukf);
  gapfill::Progress progress;
  gapfill::gomes::PassResult r;
  gapfill::gomes::RunPass(t, aux, gapfill::gomes::Direction::kForward, t.frames - 1, settings, gain, progress,
                          "forward pass", 0, 1, r);
  benchmark::DoNotOptimize(r.xyz.data());
  return r.counters;
}

void PassWithoutGaps(benchmark::State& state) {
  const gapfill::Trial t = BaseTrial(1);
  const auto aux = gapfill::gomes::FindAuxiliaryMarkers(t, 6, 30.0);
  for (auto _ : state) ForwardPass(t, aux);
}
BENCHMARK(PassWithoutGaps)->Unit(benchmark::kMillisecond);

// One forward pass with the gaps: its time is filters, statistics and solves; the counters say how many solves.
void ForwardPassWithGaps(benchmark::State& state) {
  const gapfill::Trial t = WithGaps(BaseTrial(1));
  const auto aux = gapfill::gomes::FindAuxiliaryMarkers(t, 6, 30.0);
  gapfill::gomes::PassCounters c;
  for (auto _ : state) c = ForwardPass(t, aux);
  state.counters["problems"] = static_cast<double>(c.problems);
  state.counters["iterations"] = static_cast<double>(c.iterations);
  state.counters["kalman_only"] = static_cast<double>(c.kalman_only);
  state.counters["variables"] = static_cast<double>(c.variables);
}
BENCHMARK(ForwardPassWithGaps)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--trial=", 8) == 0) TrialPath() = std::string(argv[i] + 8);
    else rest.push_back(argv[i]);
  }
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  if (benchmark::ReportUnrecognizedArguments(count, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
