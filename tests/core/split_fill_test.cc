// Split fills (split_fill.h): gomes2021's two passes run apart, and each pass run part by part, fused give Fill()'s
// result bit for bit, on generated and real trials, with gaps at the ends, bidirectional off, one pass only;
// cancellation; and inputs that do not belong together are refused with a message that names the pass and what
// differs.
#include <algorithm>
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
#include "same_fill.h"
#include "synthetic.h"
#include "test_data.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

using testing::ExpectSameFill;

// Runs the needed passes apart, as two workers would, fuses them and compares with Fill().
FillResult FuseApart(const Trial& t, const FillOptions& o, const Trial* calibration = nullptr) {
  const SplitPasses needs = NeededPasses(t, o);
  const PassEstimates f = RunFillPass(t, o, PassDirection::kForward, {}, calibration);
  const PassEstimates b = RunFillPass(t, o, PassDirection::kBackward, {}, calibration);
  if (!needs.forward) EXPECT_TRUE(f.samples.empty());
  if (!needs.backward) EXPECT_TRUE(b.samples.empty());
  return FuseFillPasses(t, o, needs.forward ? &f : nullptr, needs.backward ? &b : nullptr, {}, calibration);
}

// Runs every part of every pass on its own (in reverse order, backward first: order must not matter) and fuses
// them all.
FillResult FuseByParts(const Trial& t, const FillOptions& o, const Trial* calibration = nullptr) {
  const SplitFill split(t, o, calibration);
  std::vector<PassEstimates> runs;
  for (PassDirection d : {PassDirection::kBackward, PassDirection::kForward})
    for (std::size_t k = split.parts().size(); k-- > 0;) runs.push_back(split.Run(d, {k}));
  std::vector<const PassEstimates*> passes;
  for (const PassEstimates& r : runs) passes.push_back(&r);
  return FuseFillPasses(t, o, passes, {}, calibration);
}

void ExpectSplitEqualsFill(const Trial& t, const FillOptions& o = {}) {
  const FillResult whole = Fill(t, o);
  ExpectSameFill(FuseApart(t, o), whole);
  ExpectSameFill(FuseByParts(t, o), whole);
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
  const FillResult r = FuseApart(t, FillOptions{});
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
  ExpectSameFill(FuseApart(t, o, &calibration), Fill(t, o, {}, &calibration));
  ExpectSameFill(FuseByParts(t, o, &calibration), Fill(t, o, {}, &calibration));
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

// The message of the invalid-options Error that `call` throws (and fails the test when it throws none).
template <typename Call>
std::string InvalidOptionsMessage(Call call) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    return e.what();
  }
  ADD_FAILURE() << "expected an error";
  return "";
}

std::string FuseError(const Trial& t, const FillOptions& o, const PassEstimates* f, const PassEstimates* b) {
  return InvalidOptionsMessage([&] { FuseFillPasses(t, o, f, b); });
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

// The parts: each marker with a gap in exactly one; a pass over some parts covers their markers and estimates
// only their gap samples, exactly as the whole pass does; any grouping of parts fuses to Fill().
TEST(SplitFill, PartsAreIndependentChunksOfAPass) {
  Trial t = GappedBody();
  testing::RemoveSamples(t, 35, 120, 180);
  const SplitFill split(t, FillOptions{});
  ASSERT_GE(split.parts().size(), 3u) << "the test needs a trial with several parts";
  std::vector<int> seen(t.markers(), 0);
  std::size_t gap_samples = 0;
  for (const SplitPart& p : split.parts()) {
    for (std::uint32_t m : p.markers) ++seen[m];
    gap_samples += p.gap_samples;
  }
  std::size_t missing = 0;
  for (const Gap& g : FindGaps(t)) {
    missing += g.length();
    EXPECT_EQ(seen[g.marker], 1) << "marker " << g.marker;
  }
  EXPECT_EQ(gap_samples, missing);
  for (PassDirection d : {PassDirection::kForward, PassDirection::kBackward}) {
    const PassEstimates whole = split.RunAll(d);
    for (std::size_t k = 0; k < split.parts().size(); ++k) {
      const PassEstimates part = split.Run(d, {k});
      EXPECT_EQ(part.covers, split.parts()[k].markers);
      EXPECT_EQ(part.samples.size(), split.parts()[k].gap_samples);  // every gap here is reachable both ways
      for (std::size_t i = 0; i < part.samples.size(); ++i) {
        const auto at = std::lower_bound(whole.samples.begin(), whole.samples.end(), part.samples[i]);
        ASSERT_TRUE(at != whole.samples.end() && *at == part.samples[i]);
        const std::size_t w = static_cast<std::size_t>(at - whole.samples.begin());
        EXPECT_EQ(std::memcmp(&part.xyz[3 * i], &whole.xyz[3 * w], 3 * sizeof(double)), 0)
            << PassDirectionName(d) << " pass, part " << k << ", sample " << part.samples[i];
      }
    }
  }
  // Odd parts forward in one run and even ones in another; the backward pass whole.
  std::vector<std::size_t> odd, even;
  for (std::size_t k = 0; k < split.parts().size(); ++k) (k % 2 ? odd : even).push_back(k);
  const PassEstimates f1 = split.Run(PassDirection::kForward, odd), f2 = split.Run(PassDirection::kForward, even);
  const PassEstimates b = split.RunAll(PassDirection::kBackward);
  ExpectSameFill(FuseFillPasses(t, FillOptions{}, {&f2, &b, &f1}), Fill(t, FillOptions{}));
}

std::string FuseListError(const Trial& t, const std::vector<const PassEstimates*>& passes) {
  return InvalidOptionsMessage([&] { FuseFillPasses(t, FillOptions{}, passes); });
}

TEST(SplitFill, RefusesPartsMissingOrGivenTwice) {
  const Trial t = GappedBody();
  const SplitFill split(t, FillOptions{});
  ASSERT_GE(split.parts().size(), 2u);
  const PassEstimates b = split.RunAll(PassDirection::kBackward);
  const PassEstimates f0 = split.Run(PassDirection::kForward, {0});
  const PassEstimates all = split.RunAll(PassDirection::kForward);
  const std::string first_of_1 = t.labels[split.parts()[1].markers.front()];
  EXPECT_EQ(FuseListError(t, {&f0, &b}),
            "forward pass: needed for marker " + first_of_1 +
                " (a gap has a valid sample before it) but no pass covers it");
  EXPECT_EQ(FuseListError(t, {&f0, &all, &b}),
            "forward pass: marker " + t.labels[split.parts()[0].markers.front()] + " is covered twice");
  PassEstimates stray = f0;  // one more sample, of a marker it does not cover
  std::size_t extra = all.samples.size();
  for (std::size_t i = 0; i < all.samples.size(); ++i)
    if (all.samples[i] > f0.samples.back() &&
        !std::binary_search(f0.covers.begin(), f0.covers.end(), all.samples[i] % t.markers())) {
      extra = i;
      break;
    }
  ASSERT_LT(extra, all.samples.size());
  stray.samples.push_back(all.samples[extra]);
  stray.xyz.insert(stray.xyz.end(), &all.xyz[3 * extra], &all.xyz[3 * extra] + 3);
  stray.variance.push_back(all.variance[extra]);
  const std::uint32_t s = all.samples[extra];
  EXPECT_EQ(FuseListError(t, {&stray, &b}), "forward pass: entry " + std::to_string(f0.samples.size()) +
                                                " (sample " + std::to_string(s) + ") is of marker " +
                                                t.labels[s % t.markers()] + ", which it does not cover");
  PassEstimates short_variances = f0;  // variances are one per sample, or none at all
  short_variances.variance.pop_back();
  EXPECT_EQ(FuseListError(t, {&short_variances, &b}),
            "forward pass: " + std::to_string(f0.samples.size()) + " samples but " +
                std::to_string(f0.samples.size() - 1) + " variances (1 per sample, or none)");
  EXPECT_EQ(InvalidOptionsMessage([&] { split.Run(PassDirection::kForward, {0, 0}); }), "parts: part 0 is listed twice");
  const std::string count = std::to_string(split.parts().size());
  EXPECT_EQ(InvalidOptionsMessage([&] { split.Run(PassDirection::kForward, {split.parts().size()}); }),
            "parts: " + count + " is not a part (this fill has " + count + ", numbered from 0)");
}

TEST(SplitFill, APreparedSplitKnowsWhatItWasPreparedFor) {
  const Trial t = GappedBody();
  const Trial copy = t;
  const SplitFill split(t, FillOptions{});
  EXPECT_TRUE(split.PreparedFor(t, FillOptions{}, nullptr));
  EXPECT_FALSE(split.PreparedFor(copy, FillOptions{}, nullptr));  // another object, even with the same samples
  FillOptions other;
  other.ukf_alpha = 0.5;
  EXPECT_FALSE(split.PreparedFor(t, other, nullptr));
  FillOptions fusion_only;  // options the passes do not read
  fusion_only.fusion_steepness = 3.0;
  fusion_only.max_gap_frames = 10;
  EXPECT_TRUE(split.PreparedFor(t, fusion_only, nullptr));
  EXPECT_FALSE(split.PreparedFor(t, FillOptions{}, &copy));
}

}  // namespace
}  // namespace gapfill
