// Fill(): the guarantees every method gets, options, progress and cancellation. Uses `linear`, the simplest method.
#include "gapfill/fill.h"

#include <cstring>

#include "gapfill/error.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

FillOptions Linear() {
  FillOptions o;
  o.method = "linear";
  return o;
}

TEST(Fill, LinearFillsMiddleGapsAndReportsEdgeGapsWithReason) {
  Trial t = testing::SmoothCurveBesideStillMarker(200);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 0, 9);
  testing::RemoveSamples(t, 0, 100, 104);
  const FillResult r = Fill(t, Linear());
  ASSERT_EQ(r.report.gaps.size(), 2u);
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kNotFilled);
  EXPECT_EQ(r.report.gaps[0].reason, "linear interpolation needs valid samples on both sides");
  EXPECT_EQ(r.report.gaps[1].status, GapStatus::kFilled);
  EXPECT_EQ(r.report.samples_filled, 5u);
  EXPECT_EQ(r.trial.state_at(102, 0), SampleState::kFilled);
  EXPECT_NEAR(r.trial.at(102, 0)[0], truth.at(102, 0)[0], 1.0);  // 5 frames of a slow curve: within 1 mm
  for (std::size_t f = 0; f < 200; ++f)
    if (t.state_at(f, 0) == SampleState::kMeasured)
      EXPECT_EQ(std::memcmp(r.trial.at(f, 0), t.at(f, 0), 3 * sizeof(double)), 0);
}

TEST(Fill, ValidationNamesFieldValueAndRule) {
  FillOptions o = Linear();
  o.max_auxiliary_markers = 0;
  o.pca_variance = 1.5;
  const auto errors = ValidateOptions(o);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "max_auxiliary_markers = 0: must be at least 1");
  EXPECT_EQ(errors[1], "pca_variance = 1.5: must be in (0, 1]");
  try {
    Fill(testing::SmoothCurveTrial(10), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
  }
}

TEST(Fill, SetOptionParsesAndRejectsWithMessage) {
  FillOptions o;
  SetOption(o, "max_auxiliary_markers", "4");
  EXPECT_EQ(o.max_auxiliary_markers, 4);
  SetOption(o, "bidirectional", "false");
  EXPECT_FALSE(o.bidirectional);
  EXPECT_EQ(GetOption(o, "auxiliary_distance_sd_mm"), "30");
  try {
    SetOption(o, "max_auxiliary_markers", "six");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "option max_auxiliary_markers: 'six' is not an integer");
  }
  EXPECT_THROW(SetOption(o, "no_such_option", "1"), Error);
  for (const auto& info : OptionTable()) EXPECT_EQ(GetOption(FillOptions{}, info.name), info.default_value);
}

TEST(Fill, CancellationReturnsInputUnchanged) {
  Trial t = testing::RigidClusterTrial(300, 4);
  for (std::size_t m = 0; m < 4; ++m) testing::RemoveSamples(t, m, 50 + m, 60 + m);
  int calls = 0;
  const FillResult r = Fill(t, Linear(), [&](double, std::string_view) { return ++calls < 1; });
  EXPECT_TRUE(r.report.cancelled);
  EXPECT_EQ(r.trial.state, t.state);
  EXPECT_GE(calls, 1);
}

TEST(Fill, MaxGapFramesLeavesLongGapsMissingWithReason) {
  Trial t = testing::SmoothCurveTrial(100);
  testing::RemoveSamples(t, 0, 20, 29);
  FillOptions o = Linear();
  o.max_gap_frames = 5;
  const FillResult r = Fill(t, o);
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kNotFilled);
  EXPECT_EQ(r.report.gaps[0].reason, "longer than max_gap_frames (10 > 5 frames)");
  EXPECT_EQ(r.trial.at(25, 0)[0], 0.0);
}

TEST(Fill, MarkerWithoutAnySampleStaysMissingWithReason) {
  Trial t = testing::RigidClusterTrial(40, 3);
  testing::RemoveSamples(t, 1, 0, 39);
  const FillResult r = Fill(t, Linear());
  ASSERT_EQ(r.report.gaps.size(), 1u);
  EXPECT_EQ(r.report.gaps[0].reason, "the marker has no valid sample at all");
}

}  // namespace
}  // namespace gapfill
