#include "comparator_checks.h"

#include "portable_random.h"

#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include "gtest/gtest.h"
#include "synthetic.h"

namespace gapfill::testing {

std::vector<std::string> EveryMethodName() {
  std::vector<std::string> names;
  for (const MethodInfo& m : Methods()) names.push_back(m.name);
  return names;
}

std::vector<std::vector<double>> RunMethodAlone(const FillOptions& options, Trial& trial, ProgressFn progress_fn) {
  const std::vector<Gap> gaps = FindGaps(trial);
  std::vector<std::string> reasons(gaps.size()), chosen(gaps.size()), notes;
  std::vector<std::vector<LeftStretch>> stretches(gaps.size());
  std::vector<double> estimates(gaps.size());
  std::vector<std::vector<double>> sigmas(gaps.size());
  Progress progress(std::move(progress_fn), 0.0);  // every update reaches the callback
  MethodContext ctx{options, nullptr, gaps, reasons, stretches, chosen, estimates, sigmas, notes, progress};
  FindMethod(options.method)->run(trial, ctx);
  return sigmas;
}

double RmseOverGaps(const Trial& filled, const Trial& truth, const std::vector<Gap>& gaps) {
  double sum = 0.0;
  std::size_t count = 0;
  for (const Gap& g : gaps)
    for (std::size_t f = g.first; f <= g.last; ++f, ++count)
      for (int k = 0; k < 3; ++k) sum += std::pow(filled.at(f, g.marker)[k] - truth.at(f, g.marker)[k], 2);
  return std::sqrt(sum / static_cast<double>(count));
}

double MaxErrorMm(const Trial& truth, const Trial& filled, std::size_t marker, std::size_t first, std::size_t last) {
  const double mm = MillimetresPerUnit(truth.units);
  double worst = 0.0;
  for (std::size_t f = first; f <= last; ++f) {
    if (filled.state_at(f, marker) != SampleState::kFilled) return std::numeric_limits<double>::infinity();
    const double* a = truth.at(f, marker);
    const double* b = filled.at(f, marker);
    worst = std::max(worst, mm * std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                           (a[2] - b[2]) * (a[2] - b[2])));
  }
  return worst;
}

double MeasuredDiagonalMm(const Trial& t) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t m = 0; m < t.markers(); ++m)
      if (t.present(f, m))
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], t.at(f, m)[k]);
          hi[k] = std::max(hi[k], t.at(f, m)[k]);
        }
  if (!(lo[0] <= hi[0])) return 0.0;
  return MillimetresPerUnit(t.units) * std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

Trial LowRankTrial(std::size_t frames, std::size_t markers, std::size_t components, std::uint64_t seed) {
  std::vector<std::string> labels;
  for (std::size_t m = 0; m < markers; ++m) labels.push_back("L" + std::to_string(m + 1));
  Trial t = MakeEmptyTrial(labels, frames, 100.0, Units::kMillimetres);
  PortableRandom rng(seed);
  std::vector<double> mixing(markers * 3 * components), offset(markers * 3);
  for (auto& a : mixing) a = rng.Uniform(-60.0, 60.0);
  for (auto& o : offset) o = rng.Uniform(-150.0, 150.0);
  for (std::size_t f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / 100.0;
    for (std::size_t m = 0; m < markers; ++m) {
      double* q = t.at(f, m);
      for (std::size_t k = 0; k < 3; ++k) {
        q[k] = offset[m * 3 + k];
        for (std::size_t c = 0; c < components; ++c)
          q[k] += mixing[(m * 3 + k) * components + c] * std::sin((0.7 + 0.9 * c) * s + 0.5 * c);
      }
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  return t;
}

KnockoutResult MeasureOnKnockouts(const Trial& trial, const FillOptions& options, std::size_t length,
                                  std::size_t runs, std::uint64_t seed) {
  PortableRandom rng(seed);
  const double mm = MillimetresPerUnit(trial.units);
  KnockoutResult result;
  double squared = 0.0;
  for (std::size_t r = 0; r < runs; ++r) {
    Trial gapped = trial;
    const std::size_t marker = rng.Index(0, trial.markers() - 1), first = rng.Index(1, trial.frames - length - 1), last = first + length - 1;
    RemoveSamples(gapped, marker, first, last);
    const FillResult filled = Fill(gapped, options);
    for (std::size_t f = first; f <= last; ++f) {
      if (filled.trial.state_at(f, marker) != SampleState::kFilled) {
        ++result.unfilled;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const double e = mm * (filled.trial.at(f, marker)[k] - trial.at(f, marker)[k]);
        squared += e * e;
      }
      ++result.samples;
    }
  }
  result.rmse_mm = result.samples ? std::sqrt(squared / static_cast<double>(result.samples)) : 0.0;
  return result;
}

void ExpectBeatsLinearOnKnockouts(const Trial& trial, const FillOptions& options, double bound_mm) {
  FillOptions linear;
  linear.method = "linear";
  const KnockoutResult m = MeasureOnKnockouts(trial, options, 30, 20);
  const KnockoutResult baseline = MeasureOnKnockouts(trial, linear, 30, 20);
  // Fill()'s guard may leave a few samples: on cmu_85_02 spline's 30-frame curve through a foot marker during the
  // jump left its partners' distances by more than three tolerances (21 of 600 samples, 203 mm from the truth on
  // average), and those stay missing.
  EXPECT_LE(m.unfilled, 600u / 20) << options.method;
  EXPECT_LT(m.rmse_mm, baseline.rmse_mm) << options.method;
  EXPECT_LT(m.rmse_mm, bound_mm) << options.method;
  ::testing::Test::RecordProperty("rmse_mm_30_frames", std::to_string(m.rmse_mm));
}

}  // namespace gapfill::testing
