// Split fills (split_fill.h): gomes2021's two passes run apart and fused give Fill()'s result bit for bit, on
// generated and real trials, with gaps at the ends, bidirectional off, one pass only; cancellation; and inputs
// that do not belong together are refused with a message that names the pass and what differs.
#include <cstring>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "gapfill/knockout.h"
#include "gapfill/split_fill.h"
#include "body_trial.h"
#include "synthetic.h"
#include "test_data.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

void ExpectSameFill(const FillResult& split, const FillResult& whole) {
  ASSERT_EQ(split.trial.xyz.size(), whole.trial.xyz.size());
  EXPECT_EQ(std::memcmp(split.trial.xyz.data(), whole.trial.xyz.data(), whole.trial.xyz.size() * sizeof(double)), 0)
      << "coordinates differ";
  EXPECT_TRUE(split.trial.state == whole.trial.state);
  EXPECT_EQ(split.trial.labels, whole.trial.labels);
  const FillReport &a = split.report, &b = whole.report;
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.samples_missing, b.samples_missing);
  EXPECT_EQ(a.samples_filled, b.samples_filled);
  EXPECT_EQ(a.cancelled, b.cancelled);
  EXPECT_EQ(a.notes, b.notes);
  ASSERT_EQ(a.gaps.size(), b.gaps.size());
  for (std::size_t i = 0; i < a.gaps.size(); ++i) {
    EXPECT_TRUE(a.gaps[i].gap == b.gaps[i].gap);
    EXPECT_EQ(a.gaps[i].status, b.gaps[i].status);
    EXPECT_EQ(a.gaps[i].filled_samples, b.gaps[i].filled_samples);
    EXPECT_EQ(a.gaps[i].reason, b.gaps[i].reason);
    EXPECT_EQ(a.gaps[i].method, b.gaps[i].method);
  }
}

// Runs the needed passes apart, as two workers would, fuses them and compares with Fill().
FillResult SplitFill(const Trial& t, const FillOptions& o, const Trial* calibration = nullptr) {
  const SplitPasses needs = NeededPasses(t, o);
  const PassEstimates f = RunFillPass(t, o, PassDirection::kForward, {}, calibration);
  const PassEstimates b = RunFillPass(t, o, PassDirection::kBackward, {}, calibration);
  if (!needs.forward) EXPECT_TRUE(f.samples.empty());
  if (!needs.backward) EXPECT_TRUE(b.samples.empty());
  return FuseFillPasses(t, o, needs.forward ? &f : nullptr, needs.backward ? &b : nullptr, {}, calibration);
}

void ExpectSplitEqualsFill(const Trial& t, const FillOptions& o = {}) {
  ExpectSameFill(SplitFill(t, o), Fill(t, o));
}

Trial GappedBody(std::size_t frames = 480) {  // at least 302 frames
  Trial t = testing::BodyTrial(frames);
  testing::RemoveSamples(t, 3, 100, 219);
  testing::RemoveSamples(t, 4, 150, 260);   // overlaps marker 3's gap
  testing::RemoveSamples(t, 20, 300, 301);
  testing::RemoveSamples(t, 30, 200, 200);  // one frame
  return t;
}

TEST(SplitFill, FusedPassesEqualFillBitForBitOnAGeneratedTrial) {
  const Trial t = GappedBody();
  const SplitPasses needs = NeededPasses(t, FillOptions{});
  EXPECT_TRUE(needs.forward);
  EXPECT_TRUE(needs.backward);
  ExpectSplitEqualsFill(t);
}

TEST(SplitFill, FusedPassesEqualFillWithGapsAtTheStartAndTheEnd) {
  Trial t = GappedBody();
  testing::RemoveSamples(t, 7, 0, 59);                      // only backward reaches it
  testing::RemoveSamples(t, 9, t.frames - 40, t.frames - 1); // only forward reaches it
  ExpectSplitEqualsFill(t);
}

TEST(SplitFill, FusedPassesEqualFillWithBidirectionalOff) {
  Trial t = GappedBody();
  testing::RemoveSamples(t, 7, 0, 59);  // backward still runs, for this gap alone
  FillOptions o;
  o.bidirectional = false;
  const SplitPasses needs = NeededPasses(t, o);
  EXPECT_TRUE(needs.forward && needs.backward);
  // With bidirectional off the backward pass hands over only the start gap's samples.
  const PassEstimates b = RunFillPass(t, o, PassDirection::kBackward);
  EXPECT_EQ(b.samples.size(), 60u);
  for (std::uint32_t s : b.samples) EXPECT_EQ(s % t.markers(), 7u);
  ExpectSplitEqualsFill(t, o);
}

TEST(SplitFill, ATrialThatNeedsOnlyTheForwardPassFusesWithoutABackwardOne) {
  const Trial t = GappedBody();
  FillOptions o;
  o.bidirectional = false;
  const SplitPasses needs = NeededPasses(t, o);
  EXPECT_TRUE(needs.forward);
  EXPECT_FALSE(needs.backward);
  EXPECT_TRUE(RunFillPass(t, o, PassDirection::kBackward).samples.empty());
  const PassEstimates f = RunFillPass(t, o, PassDirection::kForward);
  ExpectSameFill(FuseFillPasses(t, o, &f, nullptr), Fill(t, o));
}

TEST(SplitFill, ATrialThatNeedsOnlyTheBackwardPassFusesWithoutAForwardOne) {
  Trial t = testing::BodyTrial(300);
  testing::RemoveSamples(t, 2, 0, 80);
  testing::RemoveSamples(t, 11, 0, 30);
  const SplitPasses needs = NeededPasses(t, FillOptions{});
  EXPECT_FALSE(needs.forward);
  EXPECT_TRUE(needs.backward);
  const PassEstimates b = RunFillPass(t, FillOptions{}, PassDirection::kBackward);
  ExpectSameFill(FuseFillPasses(t, FillOptions{}, nullptr, &b), Fill(t, FillOptions{}));
}

TEST(SplitFill, ATrialWithoutGapsNeedsNoPassAndFusesToItself) {
  const Trial t = testing::BodyTrial(100);
  const SplitPasses needs = NeededPasses(t, FillOptions{});
  EXPECT_FALSE(needs.forward || needs.backward);
  ExpectSameFill(FuseFillPasses(t, FillOptions{}, nullptr, nullptr), Fill(t, FillOptions{}));
}

TEST(SplitFill, AMarkerWithNoValidSampleIsReportedAsFillReportsIt) {
  Trial t = GappedBody();
  testing::RemoveSamples(t, 12, 0, t.frames - 1);
  const FillResult r = SplitFill(t, FillOptions{});
  ExpectSameFill(r, Fill(t, FillOptions{}));
  bool seen = false;
  for (const auto& g : r.report.gaps)
    if (g.gap.marker == 12) seen = g.status == GapStatus::kNotFilled && g.reason == "the marker has no valid sample at all";
  EXPECT_TRUE(seen);
}

TEST(SplitFill, MaxGapFramesAndFusionSteepnessApplyAtTheFusion) {
  const Trial t = GappedBody();
  FillOptions pass_options;
  const PassEstimates f = RunFillPass(t, pass_options, PassDirection::kForward);
  const PassEstimates b = RunFillPass(t, pass_options, PassDirection::kBackward);
  FillOptions fuse_options;
  fuse_options.max_gap_frames = 100;
  fuse_options.fusion_steepness = 4.0;
  ExpectSameFill(FuseFillPasses(t, fuse_options, &f, &b), Fill(t, fuse_options));
}

TEST(SplitFill, FusedPassesEqualFillWithACalibrationTrial) {
  const Trial calibration = testing::BodyTrial(240, 1, 120.0, 0.2, 11);
  const Trial t = GappedBody();
  FillOptions o;
  ExpectSameFill(SplitFill(t, o, &calibration), Fill(t, o, {}, &calibration));
  // Estimates made with the trial's own A_i do not fuse as a calibrated fill.
  const PassEstimates f = RunFillPass(t, o, PassDirection::kForward);
  const PassEstimates b = RunFillPass(t, o, PassDirection::kBackward, {}, &calibration);
  try {
    FuseFillPasses(t, o, &f, &b, {}, &calibration);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "forward pass: it ran on other samples, another calibration or other gomes2021 options "
                           "than this fill's");
  }
}

TEST(SplitFill, PassEstimatesHoldOnlyTheSamplesInsideGaps) {
  const Trial t = GappedBody();
  std::size_t missing = 0;
  for (const Gap& g : FindGaps(t)) missing += g.length();
  for (PassDirection d : {PassDirection::kForward, PassDirection::kBackward}) {
    const PassEstimates p = RunFillPass(t, FillOptions{}, d);
    EXPECT_EQ(p.direction, d);
    EXPECT_EQ(p.frames, t.frames);
    EXPECT_EQ(p.markers, t.markers());
    EXPECT_EQ(p.samples.size(), missing) << PassDirectionName(d);  // every gap here is reachable both ways
    EXPECT_EQ(p.xyz.size(), 3 * p.samples.size());
    EXPECT_GT(p.problems, 0u);
    EXPECT_GE(p.iterations, p.problems);
    for (std::size_t i = 0; i < p.samples.size(); ++i) {
      EXPECT_EQ(t.state[p.samples[i]], SampleState::kMissing);
      if (i) EXPECT_LT(p.samples[i - 1], p.samples[i]);
    }
  }
}

TEST(SplitFill, FusedPassesEqualFillOnARealTrialWithItsOwnGaps) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "formats/c3dorg_s01_Eb015pi_intel_int.c3d");
  const Trial t = ReadTrial(testing::ReadFileBytes(path));
  ASSERT_FALSE(FindGaps(t).empty());
  ExpectSplitEqualsFill(t);
  FillOptions o;
  o.bidirectional = false;
  ExpectSplitEqualsFill(t, o);
}

TEST(SplitFill, FusedPassesEqualFillOnARealFullBodyTrialWithKnockedOutGaps) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "fullbody/hdm05_mm_01-02_03.c3d");
  Trial t = ReadTrial(testing::ReadFileBytes(path));
  Knockout(t, KnockoutSpec{240, 6, GapPlacement::kMiddle, 3});
  ExpectSplitEqualsFill(t);
  Trial edge = ReadTrial(testing::ReadFileBytes(path));
  Knockout(edge, KnockoutSpec{120, 4, GapPlacement::kEdge, 5});
  ExpectSplitEqualsFill(edge);
}

TEST(SplitFill, ACancelledPassReturnsNothingAndIsRefusedByTheFusion) {
  const Trial t = GappedBody();
  const ProgressFn stop = [](double, std::string_view) { return false; };
  const PassEstimates f = RunFillPass(t, FillOptions{}, PassDirection::kForward, stop);
  EXPECT_TRUE(f.cancelled);
  EXPECT_TRUE(f.samples.empty());
  EXPECT_TRUE(f.xyz.empty());
  const PassEstimates b = RunFillPass(t, FillOptions{}, PassDirection::kBackward);
  try {
    FuseFillPasses(t, FillOptions{}, &f, &b);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    EXPECT_STREQ(e.what(), "forward pass: it was cancelled; run it again");
  }
}

TEST(SplitFill, ACancelledFusionReturnsTheTrialUnchanged) {
  const Trial t = GappedBody();
  const PassEstimates f = RunFillPass(t, FillOptions{}, PassDirection::kForward);
  const PassEstimates b = RunFillPass(t, FillOptions{}, PassDirection::kBackward);
  const FillResult r = FuseFillPasses(t, FillOptions{}, &f, &b, [](double, std::string_view) { return false; });
  EXPECT_TRUE(r.report.cancelled);
  EXPECT_TRUE(r.trial.state == t.state);
  EXPECT_EQ(std::memcmp(r.trial.xyz.data(), t.xyz.data(), t.xyz.size() * sizeof(double)), 0);
}

// The message of the Error FuseFillPasses throws (and fails the test when it throws none).
std::string FuseError(const Trial& t, const FillOptions& o, const PassEstimates* f, const PassEstimates* b) {
  try {
    FuseFillPasses(t, o, f, b);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    return e.what();
  }
  ADD_FAILURE() << "expected an error";
  return "";
}

TEST(SplitFill, RefusesPassesThatDoNotBelongToTheTrialOrOptions) {
  const Trial t = GappedBody();
  const PassEstimates f = RunFillPass(t, FillOptions{}, PassDirection::kForward);
  const PassEstimates b = RunFillPass(t, FillOptions{}, PassDirection::kBackward);

  EXPECT_EQ(FuseError(t, FillOptions{}, &b, &f), "forward pass: the estimates given are of the backward pass");
  EXPECT_EQ(FuseError(t, FillOptions{}, nullptr, &b),
            "forward pass: needed (a gap has a valid sample before it) but not given");
  EXPECT_EQ(FuseError(t, FillOptions{}, &f, nullptr),
            "backward pass: needed (a gap has a valid sample after it) but not given");

  const Trial shorter = GappedBody(400);
  EXPECT_EQ(FuseError(shorter, FillOptions{}, &f, &b),
            "forward pass: it ran on a trial of 480 frames × 41 markers; this one has 400 × 41");

  Trial other = t;  // same size, one more sample missing
  testing::RemoveSamples(other, 25, 50, 60);
  EXPECT_EQ(FuseError(other, FillOptions{}, &f, &b),
            "forward pass: it ran on other samples, another calibration or other gomes2021 options than this fill's");

  FillOptions fewer;
  fewer.max_auxiliary_markers = 4;
  EXPECT_EQ(FuseError(t, fewer, &f, &b),
            "forward pass: it ran on other samples, another calibration or other gomes2021 options than this fill's");
  const PassEstimates f4 = RunFillPass(t, fewer, PassDirection::kForward);
  EXPECT_EQ(FuseError(t, fewer, &f4, &b),
            "backward pass: it ran on other samples, another calibration or other gomes2021 options than this fill's");
}

TEST(SplitFill, RefusesEstimatesOutsideTheGaps) {
  const Trial t = GappedBody();
  const PassEstimates b = RunFillPass(t, FillOptions{}, PassDirection::kBackward);
  PassEstimates f = RunFillPass(t, FillOptions{}, PassDirection::kForward);
  PassEstimates unordered = f;
  std::swap(unordered.samples[0], unordered.samples[1]);
  EXPECT_EQ(FuseError(t, FillOptions{}, &unordered, &b), "forward pass: samples are not in ascending order (at entry 1)");
  PassEstimates measured = f;
  measured.samples[0] = 0;  // frame 0, marker 0: measured
  EXPECT_EQ(FuseError(t, FillOptions{}, &measured, &b),
            "forward pass: entry 0 (sample 0) is not a missing sample of the trial");
  PassEstimates short_xyz = f;
  short_xyz.xyz.pop_back();
  EXPECT_EQ(FuseError(t, FillOptions{}, &short_xyz, &b),
            "forward pass: " + std::to_string(f.samples.size()) + " samples but " +
                std::to_string(3 * f.samples.size() - 1) + " coordinates (3 per sample)");
}

TEST(SplitFill, RunsGomes2021OnlyAndValidatesOptionsAsFillDoes) {
  const Trial t = GappedBody();
  FillOptions linear;
  linear.method = "linear";
  try {
    RunFillPass(t, linear, PassDirection::kForward);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    EXPECT_STREQ(e.what(), "split fills run gomes2021's passes; method = linear has none");
  }
  FillOptions bad;
  bad.max_auxiliary_markers = 0;
  try {
    NeededPasses(t, bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), ValidateOptions(bad).front());
  }
}

}  // namespace
}  // namespace gapfill
