// The per-sample uncertainty of gomes2021, gomes2021_rigid and rigid (GapReport::sigma_mm, docs/algorithm.md
// "Uncertainty" and "rigid") judged against the truth: on knocked-out gaps, the share of filled samples whose 3D
// error is at most 2σ must lie in a stated band.
// A σ of zero puts nearly every sample outside 2σ, a σ of infinity every sample inside, and a method that reports
// no σ has no samples to count: each of those fails.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gapfill/error.h"
#include "gapfill/evaluation.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "gapfill/knockout.h"
#include "gapfill/split_fill.h"
#include "test_data.h"
#include "walker.h"

namespace gapfill {
namespace {

// The band the 2σ share must lie in, and the 1σ share's: for a Gaussian 3D error of 1-σ distance σ_d
// the shares would be about 61 % and 99 % (Rayleigh-like), so these bands leave room for heavier tails across
// trials while rejecting a σ that is off by a factor of two either way.
constexpr double kTwoSigmaLow = 0.80, kTwoSigmaHigh = 0.99;
constexpr double kOneSigmaLow = 0.40, kOneSigmaHigh = 0.95;

struct Coverage {
  std::size_t filled = 0;     // knocked-out samples the fill wrote
  std::size_t with_sigma = 0; // of which have a finite, positive σ
  std::size_t within1 = 0, within2 = 0;
  std::vector<double> ratios;  // error / σ of each sample with a σ
  double share1() const { return with_sigma ? static_cast<double>(within1) / static_cast<double>(with_sigma) : 0.0; }
  double share2() const { return with_sigma ? static_cast<double>(within2) / static_cast<double>(with_sigma) : 0.0; }
  void Add(const Coverage& o) {
    filled += o.filled;
    with_sigma += o.with_sigma;
    within1 += o.within1;
    within2 += o.within2;
    ratios.insert(ratios.end(), o.ratios.begin(), o.ratios.end());
  }
  // The multiple of σ that covers a share q of the samples (the q-quantile of error / σ).
  double Multiple(double q) const {
    if (ratios.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> r = ratios;
    const std::size_t k = std::min(r.size() - 1, static_cast<std::size_t>(q * static_cast<double>(r.size())));
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(k), r.end());
    return r[k];
  }
};

// Counts, over the samples `mask` removed and the fill wrote, how many lie within σ and 2σ of the truth.
Coverage Score(const Trial& truth, const FillResult& result, const KnockoutMask& mask) {
  Coverage c;
  const double mm = MillimetresPerUnit(truth.units);
  for (const GapReport& r : result.report.gaps) {
    const Gap& g = r.gap;
    for (std::size_t f = g.first; f <= g.last; ++f) {
      const std::size_t s = truth.sample(f, g.marker);
      if (!mask.removed[s] || result.trial.state[s] != SampleState::kFilled) continue;
      ++c.filled;
      const double sigma = r.sigma_mm.empty() ? std::numeric_limits<double>::quiet_NaN() : r.sigma_mm[f - g.first];
      if (!std::isfinite(sigma) || !(sigma > 0.0)) continue;
      ++c.with_sigma;
      const double* a = result.trial.at(f, g.marker);
      const double* b = truth.at(f, g.marker);
      const double error = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                     (a[2] - b[2]) * (a[2] - b[2])) * mm;
      c.within1 += error <= sigma;
      c.within2 += error <= 2.0 * sigma;
      c.ratios.push_back(error / sigma);
    }
  }
  return c;
}

bool Complete(const Trial& t) {
  for (SampleState s : t.state)
    if (s == SampleState::kMissing) return false;
  return true;
}

// The paper's protocol (§4.2–4.3, as RunProtocol runs it) over the given grid: middle gaps, seeds from
// KnockoutSeed(1, name, …), the original as the calibration trial when it has no gaps of its own.
Coverage OnKnockouts(const Trial& original, const std::string& name, const std::string& method,
                     const std::vector<std::size_t>& lengths, const std::vector<std::size_t>& counts,
                     std::size_t combinations) {
  FillOptions options;
  options.method = method;
  const Trial* calibration = Complete(original) ? &original : nullptr;
  Coverage total;
  for (std::size_t length : lengths) {
    if (original.frames < KnockoutMinimumFrames(length, GapPlacement::kMiddle)) continue;
    for (std::size_t count : counts) {
      for (std::size_t k = 0; k < combinations; ++k) {
        Trial knocked = original;
        KnockoutSpec spec;
        spec.length = length;
        spec.markers = count;
        spec.placement = GapPlacement::kMiddle;
        spec.seed = KnockoutSeed(1, name, length, count, k);
        KnockoutMask mask;
        try {
          mask = Knockout(knocked, spec);
        } catch (const Error&) {
          continue;  // no placement with enough measured markers: RunProtocol skips it too
        }
        total.Add(Score(original, Fill(knocked, options, {}, calibration), mask));
      }
    }
  }
  return total;
}

void Print(const std::string& what, const std::string& method, const Coverage& c) {
  std::printf("coverage %-40s %-16s filled %7zu  with σ %7zu  ≤1σ %5.1f %%  ≤2σ %5.1f %%  error/σ q68 %.3g q95 %.3g\n",
              what.c_str(), method.c_str(), c.filled, c.with_sigma, 100.0 * c.share1(), 100.0 * c.share2(),
              c.Multiple(0.68), c.Multiple(0.95));
  std::fflush(stdout);  // the slow run's figures appear as each is measured
}

void ExpectInBand(const Coverage& c) {
  ASSERT_GT(c.filled, 0u);
  EXPECT_GE(static_cast<double>(c.with_sigma), 0.95 * static_cast<double>(c.filled)) << "samples without a σ";
  EXPECT_GE(c.share2(), kTwoSigmaLow);
  EXPECT_LE(c.share2(), kTwoSigmaHigh);
  EXPECT_GE(c.share1(), kOneSigmaLow);
  EXPECT_LE(c.share1(), kOneSigmaHigh);
}

Trial Walker() {
  synth::WalkerOptions o;
  o.frames = 1200;
  o.seed = 3;
  return synth::MakeWalker(o);
}

class Uncertainty : public ::testing::TestWithParam<std::string> {};

TEST_P(Uncertainty, TwoSigmaCoversMostKnockedOutSamplesOfAGeneratedWalker) {
  const Coverage c = OnKnockouts(Walker(), "walker", GetParam(), {60, 120, 240}, {1, 4, 8}, 2);
  Print("generated walker", GetParam(), c);
  ExpectInBand(c);
}

TEST_P(Uncertainty, TwoSigmaCoversMostKnockedOutSamplesOfSharedFullBodyTrials) {
  const auto dir = testing::SharedDataDir();
  if (!dir) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  Coverage all;
  for (const char* name : {"cmu_85_02_jumptwist.c3d", "cmu_01_01_playground_jumps.c3d", "hdm05_mm_01-02_03.c3d",
                           "hdm05_dg_06-03_03.c3d"}) {
    const Trial t = ReadTrial(testing::ReadFileBytes(*dir + "/fullbody/" + name));
    const Coverage c = OnKnockouts(t, name, GetParam(), {60, 240}, {2, 8}, 1);
    Print(name, GetParam(), c);
    all.Add(c);
  }
  ExpectInBand(all);
}

INSTANTIATE_TEST_SUITE_P(Methods, Uncertainty, ::testing::Values("gomes2021", "gomes2021_rigid", "rigid", "pca"));

TEST(Uncertainty, SplitFillsReportTheSigmaFillReports) {
  Trial t = Walker();
  KnockoutSpec spec;
  spec.length = 120;
  spec.markers = 6;
  Knockout(t, spec);
  FillOptions options;
  const FillResult whole = Fill(t, options);
  const PassEstimates f = RunFillPass(t, options, PassDirection::kForward);
  const PassEstimates b = RunFillPass(t, options, PassDirection::kBackward);
  const FillResult split = FuseFillPasses(t, options, &f, &b);
  ASSERT_EQ(whole.report.gaps.size(), split.report.gaps.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < whole.report.gaps.size(); ++i) {
    const auto& a = whole.report.gaps[i].sigma_mm;
    const auto& c = split.report.gaps[i].sigma_mm;
    ASSERT_EQ(a.size(), whole.report.gaps[i].gap.length());
    ASSERT_EQ(a.size(), c.size());
    for (std::size_t k = 0; k < a.size(); ++k, ++compared)
      EXPECT_TRUE(a[k] == c[k] || (std::isnan(a[k]) && std::isnan(c[k]))) << "gap " << i << " frame " << k;
  }
  EXPECT_GT(compared, 0u);
}

// The figures of docs/algorithm.md "Uncertainty": the whole middle-gap grid of docs/results.md on the four
// protocol trials, and a real recording's occlusions moved onto complete trials. Slow (about a thousand fills);
// run with --gtest_also_run_disabled_tests --gtest_filter='*PaperProtocol*'.
TEST(Uncertainty, DISABLED_PaperProtocolCoverage) {
  const auto dir = testing::SharedDataDir();
  if (!dir) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  const ProtocolOptions grid;
  for (const std::string method : {"gomes2021", "gomes2021_rigid", "rigid", "pca"}) {
    Coverage all;
    for (const char* name : {"cmu_85_02_jumptwist.c3d", "cmu_01_01_playground_jumps.c3d", "hdm05_mm_01-02_03.c3d",
                             "hdm05_dg_06-03_03.c3d"}) {
      const Trial t = ReadTrial(testing::ReadFileBytes(*dir + "/fullbody/" + name));
      const Coverage c = OnKnockouts(t, name, method, grid.lengths, grid.marker_counts, grid.combinations);
      Print(name, method, c);
      all.Add(c);
    }
    Print("protocol, all four", method, all);
    const Trial recording =
        ReadTrial(testing::ReadFileBytes(*dir + "/formats/numediart_qualisys_rolling_real_gaps.c3d"));
    Coverage natural;
    for (const char* name : {"cmu_85_02_jumptwist.c3d", "hdm05_mm_01-02_03.c3d", "hdm05_dg_06-03_03.c3d"}) {
      const Trial complete = ReadTrial(testing::ReadFileBytes(*dir + "/fullbody/" + name));
      const MovedOcclusions moved =
          MoveOcclusions(recording, complete, OcclusionSeed(1, "numediart_qualisys_rolling_real_gaps.c3d", name, 0));
      Trial knocked = moved.truth;
      ApplyMask(knocked, moved.mask);
      FillOptions options;
      options.method = method;
      const Coverage c = Score(moved.truth, Fill(knocked, options), moved.mask);  // no calibration, as in use
      Print(std::string("numediart occlusions on ") + name, method, c);
      natural.Add(c);
    }
    Print("numediart occlusions, all", method, natural);
    ExpectInBand(all);
  }
}

}  // namespace
}  // namespace gapfill
