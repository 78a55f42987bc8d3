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
