// What every comparator method (spline, pattern, rigid, pca, auto) must do alike: stop when asked, fill the same
// trial the same wherever it stands in the room, and beat linear interpolation on a shared full-body recording.
#include <cmath>
#include <ostream>
#include <string>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "synthetic.h"
#include "walker.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

struct Comparator {
  std::string method;
  double shared_bound_mm;  // RMSE bound on the CMU jump-and-twist, 20 × 30-frame knock-outs (about 1.5 × measured)
};
void PrintTo(const Comparator& c, std::ostream* os) { *os << c.method; }  // stable test names for ctest

// Measured (mm) with the C3D reader of the c3d branch (docs/algorithm.md, "Comparators"): linear 61.6, spline 35.9, pattern
// 39.5, rigid 7.5, pca 15.5, auto 12.2.
const Comparator kComparators[] = {
    {"spline", 55.0}, {"pattern", 60.0}, {"rigid", 12.0}, {"pca", 25.0}, {"auto", 18.0},
};

class EveryComparator : public ::testing::TestWithParam<Comparator> {
 protected:
  FillOptions Options() const {
    FillOptions o;
    o.method = GetParam().method;
    o.auto_methods = "linear,spline,pattern,rigid,pca";  // without gomes2021, which is not part of these tests
    return o;
  }
};

TEST_P(EveryComparator, StopsWhenProgressAsksAndReturnsInputUnchanged) {
  Trial t = testing::RigidClusterTrial(300, 5);
  testing::RemoveSamples(t, 0, 100, 159);
  testing::RemoveSamples(t, 3, 200, 209);
  const FillResult r = Fill(t, Options(), [](double, std::string_view) { return false; });
  EXPECT_TRUE(r.report.cancelled);
  EXPECT_EQ(r.trial.state, t.state);
  EXPECT_EQ(r.trial.xyz, t.xyz);
}

TEST_P(EveryComparator, FillsEveryGapItCanOfARigidCluster) {
  Trial t = testing::RigidClusterTrial(300, 5);
  testing::RemoveSamples(t, 0, 100, 159);
  testing::RemoveSamples(t, 3, 200, 209);
  const FillResult r = Fill(t, Options());
  EXPECT_EQ(r.report.samples_filled, 70u);
  EXPECT_EQ(r.report.method, GetParam().method);
}

TEST_P(EveryComparator, FillsTheTrialMovedInTheRoomAsItFillsItWhereItWas) {
  // Where a trial stands is no information: moved by a constant, it must be filled the same (moved by that
  // constant) with the same σ, up to rounding. A threshold or a floor in absolute coordinates would break this, as
  // would a decision that follows rounding.
  synth::WalkerOptions w;
  w.frames = 1200;
  w.seed = 5;
  Trial t = synth::MakeWalker(w);
  synth::AddOcclusionGaps(t, 5);
  const double shift[3] = {1234.5, -777.25, 310.0};
  Trial moved = t;
  for (std::size_t s = 0; s < moved.state.size(); ++s)
    if (moved.state[s] != SampleState::kMissing)
      for (int k = 0; k < 3; ++k) moved.xyz[3 * s + k] += shift[k];
  const FillResult a = Fill(t, Options()), b = Fill(moved, Options());
  ASSERT_GT(a.report.samples_filled, 100u);
  EXPECT_EQ(b.report.samples_filled, a.report.samples_filled);
  ASSERT_EQ(b.report.gaps.size(), a.report.gaps.size());
  double worst_mm = 0.0, worst_sigma = 0.0;
  for (std::size_t s = 0; s < t.state.size(); ++s) {
    ASSERT_EQ(b.trial.state[s], a.trial.state[s]) << "sample " << s;
    if (a.trial.state[s] != SampleState::kFilled) continue;
    for (int k = 0; k < 3; ++k)
      worst_mm = std::max(worst_mm, std::abs(b.trial.xyz[3 * s + k] - shift[k] - a.trial.xyz[3 * s + k]));
  }
  for (std::size_t i = 0; i < a.report.gaps.size(); ++i) {
    const std::vector<double>& sa = a.report.gaps[i].sigma_mm;
    const std::vector<double>& sb = b.report.gaps[i].sigma_mm;
    ASSERT_EQ(sb.size(), sa.size());
    for (std::size_t k = 0; k < sa.size(); ++k)
      if (std::isfinite(sa[k])) worst_sigma = std::max(worst_sigma, std::abs(sb[k] - sa[k]) / sa[k]);
  }
  EXPECT_LT(worst_mm, 1e-6);
  EXPECT_LT(worst_sigma, 1e-6);
}

TEST_P(EveryComparator, BeatsLinearOnASharedFullBodyTrial) {
  GAPFILL_REQUIRE_SHARED_TRIAL(t, "fullbody/cmu_85_02_jumptwist.c3d");
  testing::ExpectBeatsLinearOnKnockouts(t, Options(), GetParam().shared_bound_mm);
}

INSTANTIATE_TEST_SUITE_P(Comparators, EveryComparator, ::testing::ValuesIn(kComparators),
                         [](const ::testing::TestParamInfo<Comparator>& info) { return info.param.method; });

}  // namespace
}  // namespace gapfill
