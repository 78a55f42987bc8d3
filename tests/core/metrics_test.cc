// Evaluate (§4.5): both RMSE readings on hand-computed cases, the penalty for unfilled samples, units, errors.
#include "gapfill/metrics.h"

#include <cmath>

#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gtest/gtest.h"
#include "walker.h"

namespace gapfill {
namespace {

// 2 markers × 3 frames; truth positions (10 f + m, 20 f, 30 m), all measured.
Trial Truth(Units units = Units::kMillimetres) {
  Trial t = MakeEmptyTrial({"A", "B"}, 3, 100.0, units);
  for (std::size_t f = 0; f < 3; ++f)
    for (std::size_t m = 0; m < 2; ++m) {
      double* p = t.at(f, m);
      p[0] = 10.0 * f + m;
      p[1] = 20.0 * f;
      p[2] = 30.0 * m;
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  return t;
}

KnockoutMask MaskOf(const Trial& t, std::initializer_list<std::pair<std::size_t, std::size_t>> frame_marker) {
  KnockoutMask mask;
  mask.frames = t.frames;
  mask.markers = t.markers();
  mask.removed.assign(t.frames * t.markers(), 0);
  for (auto [f, m] : frame_marker) mask.removed[f * t.markers() + m] = 1;
  return mask;
}

void Offset(Trial& t, std::size_t f, std::size_t m, double dx, double dy, double dz) {
  double* p = t.at(f, m);
  p[0] += dx;
  p[1] += dy;
  p[2] += dz;
  t.state[t.sample(f, m)] = SampleState::kFilled;
}

void Unfill(Trial& t, std::size_t f, std::size_t m) {
  double* p = t.at(f, m);
  p[0] = p[1] = p[2] = 0.0;
  t.state[t.sample(f, m)] = SampleState::kMissing;
}

std::string ErrorOf(const Trial& truth, const Trial& filled, const KnockoutMask& mask) {
  try {
    Evaluate(truth, filled, mask);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    return e.what();
  }
  return "no error";
}

TEST(Evaluate, PoseAndMarkerRmseOnAHandComputedCase) {
  const Trial truth = Truth();
  Trial filled = truth;
  Offset(filled, 1, 0, 3, 4, 0);  // |e|² = 25
  Offset(filled, 1, 1, 0, 0, 5);  // 25
  Offset(filled, 2, 0, 1, 2, 2);  // 9
  const Metrics m = Evaluate(truth, filled, MaskOf(truth, {{1, 0}, {1, 1}, {2, 0}}));
  // e_1² = 50, e_2² = 9: pose = sqrt((50 + 9) / 2 frames), marker = sqrt(59 / 3 samples).
  EXPECT_DOUBLE_EQ(m.rmse_pose_mm, std::sqrt(59.0 / 2.0));
  EXPECT_DOUBLE_EQ(m.rmse_marker_mm, std::sqrt(59.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.max_error_mm, 5.0);
  EXPECT_EQ(m.samples, 3u);
  EXPECT_EQ(m.frames, 2u);
  EXPECT_EQ(m.unfilled_samples, 0u);
}

TEST(Evaluate, PoseIsSqrtNTimesMarkerWhenNMarkersMissInEveryFrame) {
  const Trial truth = Truth();
  Trial filled = truth;
  for (std::size_t f = 0; f < 3; ++f)
    for (std::size_t k = 0; k < 2; ++k) Offset(filled, f, k, 2.0, 0, 0);
  const Metrics m = Evaluate(truth, filled, MaskOf(truth, {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {2, 1}}));
  EXPECT_DOUBLE_EQ(m.rmse_marker_mm, 2.0);
  EXPECT_DOUBLE_EQ(m.rmse_pose_mm, 2.0 * std::sqrt(2.0));
}

TEST(Evaluate, UnfilledSampleGetsThePerAxisMaximumOfTheFilledOnes) {
  const Trial truth = Truth();
  Trial filled = truth;
  Offset(filled, 1, 0, 3, 4, 0);  // squared per axis (9, 16, 0)
  Offset(filled, 1, 1, 0, 1, 5);  // (0, 1, 25)
  Unfill(filled, 2, 0);           // penalised with (max 9, max 16, max 25) = 50
  const Metrics m = Evaluate(truth, filled, MaskOf(truth, {{1, 0}, {1, 1}, {2, 0}}));
  EXPECT_EQ(m.unfilled_samples, 1u);
  EXPECT_FALSE(m.penalty_from_bounding_box);
  EXPECT_DOUBLE_EQ(m.penalty_sq_mm2[0], 9.0);
  EXPECT_DOUBLE_EQ(m.penalty_sq_mm2[1], 16.0);
  EXPECT_DOUBLE_EQ(m.penalty_sq_mm2[2], 25.0);
  // e_1² = 25 + 26 = 51, e_2² = 50.
  EXPECT_DOUBLE_EQ(m.rmse_pose_mm, std::sqrt(101.0 / 2.0));
  EXPECT_DOUBLE_EQ(m.rmse_marker_mm, std::sqrt(101.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.max_error_mm, std::sqrt(26.0));  // over estimated samples only
}

TEST(Evaluate, NothingFilledIsPenalisedByTheDistanceToTheFarthestFaceOfTheBodysBox) {
  const Trial truth = Truth();  // frame 1: A (10, 20, 0), B (11, 20, 30)
  Trial filled = truth;
  Unfill(filled, 1, 1);  // B: farthest faces x 10 (1), y 20 (0), z 0 (900)
  const Metrics m = Evaluate(truth, filled, MaskOf(truth, {{1, 1}}));
  EXPECT_TRUE(m.penalty_from_bounding_box);
  EXPECT_EQ(m.unfilled_samples, 1u);
  EXPECT_DOUBLE_EQ(m.rmse_marker_mm, std::sqrt(901.0));
  EXPECT_DOUBLE_EQ(m.rmse_pose_mm, std::sqrt(901.0));
  EXPECT_EQ(m.max_error_mm, 0.0);
}

TEST(Evaluate, OneMarkerTrialUsesTheWholeTrialsBoxSoNothingFilledNeverScoresZero) {
  Trial truth = MakeEmptyTrial({"A"}, 3, 100.0, Units::kMillimetres);
  for (std::size_t f = 0; f < 3; ++f) {
    truth.at(f, 0)[0] = 10.0 * f;  // x 0, 10, 20
    truth.state[f] = SampleState::kMeasured;
  }
  Trial filled = truth;
  Unfill(filled, 1, 0);  // x = 10: farthest faces 0 and 20, both 100
  EXPECT_DOUBLE_EQ(Evaluate(truth, filled, MaskOf(truth, {{1, 0}})).rmse_marker_mm, 10.0);
}

TEST(Evaluate, ConvertsEachTrialsUnitsToMillimetres) {
  const Trial truth = Truth();
  Trial filled = truth;
  Offset(filled, 1, 0, 3, 4, 0);
  ConvertUnits(filled, Units::kCentimetres);
  const Metrics m = Evaluate(truth, filled, MaskOf(truth, {{1, 0}}));
  EXPECT_NEAR(m.rmse_marker_mm, 5.0, 1e-12);
  Trial truth_m = truth;
  ConvertUnits(truth_m, Units::kMetres);
  EXPECT_NEAR(Evaluate(truth_m, filled, MaskOf(truth, {{1, 0}})).rmse_marker_mm, 5.0, 1e-12);
}

TEST(Evaluate, RejectsMismatchedInputsSayingWhat) {
  const Trial truth = Truth();
  Trial other = truth;
  other.labels[1] = "C";
  EXPECT_EQ(ErrorOf(truth, other, MaskOf(truth, {{1, 0}})), "marker 2 is C in the filled trial but B in the truth");
  EXPECT_EQ(ErrorOf(truth, truth, MaskOf(truth, {})), "the mask removes no sample");
  Trial short_trial = MakeEmptyTrial({"A", "B"}, 2, 100.0, Units::kMillimetres);
  EXPECT_EQ(ErrorOf(truth, short_trial, MaskOf(truth, {{1, 0}})),
            "the filled trial has 2 frames x 2 markers, the truth has 3 x 2");
  EXPECT_EQ(ErrorOf(short_trial, truth, MaskOf(truth, {{1, 0}})),
            "the mask is for 3 frames x 2 markers, the truth has 2 x 2");
  Trial holed = truth;
  Unfill(holed, 2, 1);
  EXPECT_EQ(ErrorOf(holed, truth, MaskOf(truth, {{2, 1}})),
            "the mask removes marker B at frame index 2, which the truth does not have");
}

TEST(Evaluate, LinearFillOfTheWalkerGrowsWorseWithGapLength) {
  synth::WalkerOptions o;
  o.frames = 1500;
  const Trial truth = synth::MakeWalker(o);
  FillOptions linear;
  linear.method = "linear";
  double previous = 0.0;
  for (std::size_t length : {10, 60, 240}) {
    Trial gapped = truth;
    const KnockoutMask mask = Knockout(gapped, {length, 4, GapPlacement::kMiddle, 11});
    const Metrics m = Evaluate(truth, Fill(gapped, linear).trial, mask);
    EXPECT_EQ(m.samples, 2 * length * 4);
    // Fill()'s guard leaves the samples where the straight line leaves the body (700 of 1920 at 240 frames, two
    // seconds of walking), never most of them.
    EXPECT_LT(m.unfilled_samples, m.samples / 2);
    EXPECT_GT(m.rmse_marker_mm, previous) << length;
    EXPECT_LT(m.rmse_marker_mm, 1000.0);
    previous = m.rmse_marker_mm;
  }
  // Edge gaps: linear cannot fill them, so every sample is penalised from the body's bounding box.
  Trial gapped = truth;
  const KnockoutMask mask = Knockout(gapped, {60, 2, GapPlacement::kEdge, 3});
  const Metrics m = Evaluate(truth, Fill(gapped, linear).trial, mask);
  EXPECT_EQ(m.unfilled_samples, 120u);
  EXPECT_TRUE(m.penalty_from_bounding_box);
  EXPECT_GT(m.rmse_marker_mm, 300.0);  // the far faces of a 1.7 m tall body
  EXPECT_LT(m.rmse_marker_mm, 2000.0);
}

}  // namespace
}  // namespace gapfill
