// The interpolating methods' self-check (comparator_util.h SelfCheckSigma, docs/algorithm.md "Comparators: the
// self-check"): linear, spline and pattern measure their own error on stretches of the gap's length where the marker
// is measured and report it as σ; linear and spline leave the frames where 2σ exceeds 10 % of the measured volume's
// diagonal.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

// SWING goes round a circle of radius 400 mm once a second (a hand swinging about the shoulder), STILL stands 1 m
// away (so no gap is a whole-body drop-out), and HALO keeps 150 mm from SWING's centre on the same turn, 60° behind
// (a donor that moves with it, for pattern). With `more_partners`, two more markers stand still beside STILL, so
// that three or more of SWING's partners are measured on every frame and the guard's rule 6 does not apply.
// 100 Hz, 600 frames.
Trial Swing(bool more_partners = false) {
  std::vector<std::string> labels = {"SWING", "STILL", "HALO"};
  if (more_partners) labels.insert(labels.end(), {"STILL2", "STILL3"});
  Trial t = MakeEmptyTrial(labels, 600, 100.0, Units::kMillimetres);
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double a = 2.0 * M_PI * static_cast<double>(f) / 100.0;
    const Eigen::Vector3d centre(0.0, 0.0, 1000.0);
    const Eigen::Vector3d p[5] = {centre + 400.0 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0),
                                  Eigen::Vector3d(1000.0, 0.0, 0.0),
                                  centre + 150.0 * Eigen::Vector3d(std::cos(a - 1.0), std::sin(a - 1.0), 0.0),
                                  Eigen::Vector3d(1000.0, 300.0, 0.0), Eigen::Vector3d(1000.0, 0.0, 300.0)};
    for (std::size_t m = 0; m < t.markers(); ++m) {
      for (int k = 0; k < 3; ++k) t.at(f, m)[k] = p[m][k];
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  return t;
}

// The bound: 5 % of the measured volume's diagonal (2σ within 10 %).
double SigmaLimit(const Trial& t) { return 0.05 * testing::MeasuredDiagonalMm(t); }

class SelfCheck : public ::testing::TestWithParam<std::string> {
 protected:
  FillResult FillWith(const Trial& t) const {
    FillOptions o;
    o.method = GetParam();
    return Fill(t, o);
  }
};
class Refusing : public SelfCheck {};

TEST_P(SelfCheck, AShortGapIsFilledWithASigmaThatHoldsTheTruth) {
  Trial t = Swing();
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 300, 305);  // 0.06 s: a fifth of a radian of the turn
  const FillResult r = FillWith(t);
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.status, GapStatus::kFilled) << g.reason;
  ASSERT_EQ(g.sigma_mm.size(), 6u);
  for (std::size_t f = 300; f <= 305; ++f) {
    const double e = testing::MaxErrorMm(truth, r.trial, 0, f, f), s = g.sigma_mm[f - 300];
    EXPECT_LE(e, 2.0 * s + 1e-6) << "frame " << f;  // the same turn elsewhere errs alike
    EXPECT_LT(s, SigmaLimit(t));
  }
}

TEST_P(Refusing, LeavesTheFramesWhereTheMarkersOwnSamplesShowTheMethodMissesByTooMuch) {
  Trial t = Swing(/*more_partners=*/true);  // the guard's rule 6 does not apply: this is the method's own rule
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 300, 389);  // 0.9 of a turn: neither a line nor a cubic follows the circle
  const FillResult r = FillWith(t);
  const GapReport& g = r.report.gaps[0];
  ASSERT_EQ(g.sigma_mm.size(), 90u);
  const double limit = SigmaLimit(t);
  std::size_t left = 0;
  for (std::size_t f = 300; f <= 389; ++f) {
    const double s = g.sigma_mm[f - 300];
    const bool written = r.trial.state_at(f, 0) == SampleState::kFilled;
    EXPECT_EQ(written, s <= limit) << "frame " << f << ", σ " << s << " mm, bound " << limit << " mm";
    if (written) EXPECT_LE(testing::MaxErrorMm(truth, r.trial, 0, f, f), 2.0 * s + 1e-6) << "frame " << f;
    left += !written;
  }
  EXPECT_GT(left, 10u);
  EXPECT_NE(g.reason.find("interpolation across a gap this long misses this marker's own measured stretches of the "
                          "same length by more than"),
            std::string::npos)
      << g.reason;
}

TEST_P(SelfCheck, AGapLongerThanAnyMeasuredStretchHasNoSigmaAndIsLeftToTheGuard) {
  Trial t = Swing();
  for (std::size_t f = 20; f < t.frames; f += 40) testing::RemoveSamples(t, 0, f, f);  // stretches of 39 frames
  testing::RemoveSamples(t, 0, 300, 349);
  const FillResult r = FillWith(t);
  for (const GapReport& g : r.report.gaps) {
    if (g.gap.first != 300) continue;
    ASSERT_EQ(g.sigma_mm.size(), 50u);
    for (double s : g.sigma_mm) EXPECT_TRUE(std::isnan(s));
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolators, SelfCheck, ::testing::Values("linear", "spline", "pattern"));
INSTANTIATE_TEST_SUITE_P(Interpolators, Refusing, ::testing::Values("linear", "spline"));

TEST(SelfCheck, PatternReportsItsSigmaButLeavesTheDecisionToTheGuard) {
  Trial t = Swing();
  testing::RemoveSamples(t, 0, 300, 389);
  FillOptions o;
  o.method = "pattern";
  const FillResult r = Fill(t, o);
  const GapReport& g = r.report.gaps[0];
  ASSERT_EQ(g.sigma_mm.size(), 90u);
  // Only two partners (STILL and HALO) are measured, so the guard's rule 6 decides on pattern's σ: it keeps what
  // stays within the bound (the frames the guard empties lose their σ) and names the rest.
  std::size_t written = 0;
  for (std::size_t f = 300; f <= 389; ++f) {
    if (r.trial.state_at(f, 0) != SampleState::kFilled) continue;
    ++written;
    EXPECT_LE(g.sigma_mm[f - 300], SigmaLimit(t)) << "frame " << f;
  }
  EXPECT_GT(written, 0u);
  EXPECT_LT(written, 80u);
  EXPECT_NE(g.reason.find("method's own error estimate is too large"), std::string::npos) << g.reason;
}

}  // namespace
}  // namespace gapfill
