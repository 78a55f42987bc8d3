// spline: natural cubic spline through the marker's own valid samples around each gap (Nexus Spline Fill).
#include <cmath>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

FillOptions Spline() {
  FillOptions o;
  o.method = "spline";
  return o;
}

TEST(SplineFill, FillsGapsOfASmoothCurveWithinHundredthsOfAMillimetre) {
  Trial t = testing::SmoothCurveBesideStillMarker(400);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 50, 59);    // 0.1 s
  testing::RemoveSamples(t, 0, 200, 229);  // 0.3 s
  const FillResult r = Fill(t, Spline());
  ASSERT_EQ(r.report.gaps.size(), 2u);
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled);
  EXPECT_EQ(r.report.gaps[1].status, GapStatus::kFilled);
  EXPECT_EQ(r.report.gaps[1].method, "spline");
  // The curve's fourth derivative is below 1000 mm/s⁴, so a cubic across 0.31 s errs by well under 0.05 mm.
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 50, 59), 0.01);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 200, 229), 0.05);
}

TEST(SplineFill, ReproducesStraightLineMotionExactly) {
  Trial t = MakeEmptyTrial({"LINE", "STILL"}, 100, 100.0, Units::kMillimetres);  // STILL: no whole-body drop-out
  for (std::size_t f = 0; f < t.frames; ++f) {
    double* p = t.at(f, 0);
    p[0] = 3.0 * f;
    p[1] = -2.0 * f + 10.0;
    p[2] = 1000.0;
    t.at(f, 1)[2] = 1000.0;
    t.state[t.sample(f, 0)] = t.state[t.sample(f, 1)] = SampleState::kMeasured;
  }
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 40, 64);
  testing::RemoveSamples(t, 0, 70, 72);  // a second gap inside the first one's knot window
  const FillResult r = Fill(t, Spline());
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 40, 64), 1e-9);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 70, 72), 1e-9);
}

// The comparators' "input only" rule (docs/algorithm.md, "Comparators"): a gap's knots are measured samples, never
// another gap's fill. Gap A lies in gap B's knot window; filled forward in time A comes first, and in the trial
// mirrored in time B does. B's fill must be the same both ways.
TEST(SplineFill, EstimatesEachGapFromMeasuredSamplesOnlyWhateverTheGapOrder) {
  Trial t = testing::SmoothCurveBesideStillMarker(400);
  testing::RemoveSamples(t, 0, 100, 104);  // A
  testing::RemoveSamples(t, 0, 108, 127);  // B: A's frames are among its 10 frames of knots before it
  Trial mirrored = t;
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t m = 0; m < t.markers(); ++m) {
      for (int k = 0; k < 3; ++k) mirrored.at(t.frames - 1 - f, m)[k] = t.at(f, m)[k];
      mirrored.state[mirrored.sample(t.frames - 1 - f, m)] = t.state_at(f, m);
    }
  const FillResult forward = Fill(t, Spline()), backward = Fill(mirrored, Spline());
  for (std::size_t f = 108; f <= 127; ++f) {
    ASSERT_EQ(forward.trial.state_at(f, 0), SampleState::kFilled) << f;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(forward.trial.at(f, 0)[k], backward.trial.at(t.frames - 1 - f, 0)[k], 1e-9) << "frame " << f;
  }
}

TEST(SplineFill, LeavesStartAndEndGapsMissingWithReason) {
  Trial t = testing::SmoothCurveBesideStillMarker(200);
  testing::RemoveSamples(t, 0, 0, 9);
  testing::RemoveSamples(t, 0, 190, 199);
  const FillResult r = Fill(t, Spline());
  ASSERT_EQ(r.report.gaps.size(), 2u);
  for (const auto& g : r.report.gaps) {
    EXPECT_EQ(g.status, GapStatus::kNotFilled);
    EXPECT_EQ(g.reason, "spline interpolation needs valid samples on both sides (it does not extrapolate)");
  }
  EXPECT_EQ(r.trial.state_at(5, 0), SampleState::kMissing);
  EXPECT_EQ(r.report.samples_filled, 0u);
}

TEST(SplineFill, NeedsTwoValidSamplesOnEachSide) {
  Trial t = testing::SmoothCurveBesideStillMarker(200);
  testing::RemoveSamples(t, 0, 50, 59);
  testing::RemoveSamples(t, 0, 61, 75);  // frame 60 is the only valid sample between the gaps
  const FillResult r = Fill(t, Spline());
  ASSERT_EQ(r.report.gaps.size(), 2u);
  EXPECT_EQ(r.report.gaps[0].reason,
            "spline interpolation needs at least 2 valid samples on each side within 10 frames (found 10 before, 1 "
            "after)");
  EXPECT_EQ(r.report.gaps[1].reason,
            "spline interpolation needs at least 2 valid samples on each side within 10 frames (found 1 before, 10 "
            "after)");
}

}  // namespace
}  // namespace gapfill
