// Fill()'s guard on hand-made cases whose answer is known: which filled samples KeepPlausible keeps, and why it
// removes the others (docs/algorithm.md, "What the data support").
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fill/guarded_fill.h"
#include "fill/plausibility.h"
#include "gapfill/fill.h"
#include "gapfill/trial.h"
#include "walker.h"

namespace gapfill {
namespace {

constexpr std::size_t kFrames = 1000, kGapFirst = 400, kGapLast = 599;
constexpr double kRate = 100.0;
enum Marker : std::size_t { kX, kA, kB, kC, kD, kF, kG, kWild, kMarkers };

// A body translating 1 mm per frame along x: X with six steady partners (A 50 mm away, the others about 1 m
// away, all at fixed offsets) and one marker that swings widely (never a steady partner). Everything measured.
Trial Body() {
  Trial t = MakeEmptyTrial({"X", "A", "B", "C", "D", "F", "G", "WILD"}, kFrames, kRate, Units::kMillimetres);
  const double offsets[kMarkers][3] = {{0, 0, 1000},     {50, 0, 1000},    {0, 1000, 1000}, {0, -1000, 1000},
                                       {0, 0, 0},        {1000, 0, 1000},  {-1000, 0, 1000}, {0, 0, 0}};
  for (std::size_t f = 0; f < kFrames; ++f)
    for (std::size_t m = 0; m < kMarkers; ++m) {
      double* p = t.at(f, m);
      for (int k = 0; k < 3; ++k) p[k] = offsets[m][k];
      p[0] += static_cast<double>(f);
      if (m == kWild) p[2] += 800.0 * std::sin(static_cast<double>(f) * 0.05);
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  return t;
}

void Remove(Trial& t, std::size_t m, std::size_t first, std::size_t last) {
  for (std::size_t f = first; f <= last; ++f) {
    t.state[t.sample(f, m)] = SampleState::kMissing;
    double* p = t.at(f, m);
    p[0] = p[1] = p[2] = 0.0;
  }
}

// `input` with X's gap filled by `truth` moved by dy along y.
Trial FilledX(const Trial& input, const Trial& truth, double dy) {
  Trial out = input;
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) {
    const double* q = truth.at(f, kX);
    double* p = out.at(f, kX);
    p[0] = q[0];
    p[1] = q[1] + dy;
    p[2] = q[2];
    out.state[out.sample(f, kX)] = SampleState::kFilled;
  }
  return out;
}

TEST(KeepPlausible, OnePartnerFarOutsideItsRangeCondemnsASampleTheOthersWouldPass) {
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, kGapFirst, kGapLast);
  // 80 mm off along y: 94 mm from A, whose distance never left 50 mm (tolerance 20 % of it: 10 mm), while the
  // five partners about 1 m away move by at most 80 mm, inside their 200 mm tolerance; 101 frames from either
  // anchor the speed rule allows 200 mm. A majority of partners passes it; A alone knows it is wrong.
  Trial out = FilledX(input, truth, 80.0);
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, out, codes);
  EXPECT_EQ(out.state_at(500, kX), SampleState::kMissing);
  EXPECT_EQ(codes[out.sample(500, kX)], LeftCode::kPartnerDistance);

  // The true position passes every rule.
  Trial exact = FilledX(input, truth, 0.0);
  std::vector<LeftCode> none(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, exact, none);
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) EXPECT_EQ(exact.state_at(f, kX), SampleState::kFilled) << f;
}

TEST(KeepPlausible, WithNoPartnerMeasuredAFillReachesOnlyPartnerlessHorizonFromTheMarkersOwnSamples) {
  const Trial truth = Body();
  Trial input = truth;
  for (std::size_t m : {kX, kA, kB, kC, kD, kF, kG}) Remove(input, m, kGapFirst, kGapLast);
  // Only WILD is measured in the gap: the frames are not a drop-out, but nothing steady ties X to the body.
  Trial out = FilledX(input, truth, 0.0);
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  FillOptions options;  // partnerless_horizon_s = 0.2: 20 frames at 100 Hz
  KeepPlausible(input, options, {}, {}, out, codes);
  EXPECT_EQ(out.state_at(kGapFirst + 9, kX), SampleState::kFilled);    // 0.1 s after its last sample
  EXPECT_EQ(out.state_at(kGapFirst + 19, kX), SampleState::kFilled);   // 0.2 s
  EXPECT_EQ(out.state_at(kGapFirst + 29, kX), SampleState::kMissing);  // 0.3 s
  EXPECT_EQ(codes[out.sample(kGapFirst + 29, kX)], LeftCode::kNoPartner);
  EXPECT_EQ(out.state_at(kGapLast - 19, kX), SampleState::kFilled);    // 0.2 s before its next sample
  EXPECT_EQ(out.state_at(kGapLast - 29, kX), SampleState::kMissing);
  EXPECT_NE(LeftCodeText(LeftCode::kNoPartner, options).find("0.2 s away (partnerless_horizon_s)"), std::string::npos);
}

// `out`'s fill of X moved by dy along y on frames [first, last].
void Shift(Trial& out, std::size_t first, std::size_t last, double dy) {
  for (std::size_t f = first; f <= last; ++f) out.at(f, kX)[1] += dy;
}

TEST(KeepPlausible, AJumpInsideAFillCutsAHoleUntilBothSidesCanBeJoined) {
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, kGapFirst, kGapLast);
  // X moves 1 mm per frame, so the speed bound is 2 mm per frame and a jump anything beyond 2 × 2 mm + 3 ε. An
  // 8 mm step up at frame 450 and back at 550 passes every partner (A: 50.6 mm of 50) and both anchors.
  Trial out = FilledX(input, truth, 0.0);
  Shift(out, 450, 549, 8.0);
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, out, codes);
  for (std::size_t f : {449, 450, 549, 550}) {
    EXPECT_EQ(out.state_at(f, kX), SampleState::kMissing) << f;
    EXPECT_EQ(codes[out.sample(f, kX)], LeftCode::kJump) << f;
  }
  // Two frames apart, 8 mm is within the bound: the hole is one frame on each side.
  for (std::size_t f : {448, 451, 500, 548, 551}) EXPECT_EQ(out.state_at(f, kX), SampleState::kFilled) << f;
}

TEST(KeepPlausible, AJumpInAGapAtTheTrialsStartCutsAHoleToo) {
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, 0, 29);
  Trial out = input;
  for (std::size_t f = 0; f <= 29; ++f) {
    for (int k = 0; k < 3; ++k) out.at(f, kX)[k] = truth.at(f, kX)[k];
    out.state[out.sample(f, kX)] = SampleState::kFilled;
  }
  Shift(out, 0, 14, 8.0);  // the jump between frames 14 and 15
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, out, codes);
  for (std::size_t f = 0; f <= 29; ++f) {
    const bool hole = f == 14 || f == 15;
    EXPECT_EQ(out.state_at(f, kX), hole ? SampleState::kMissing : SampleState::kFilled) << f;
    if (hole) EXPECT_EQ(codes[out.sample(f, kX)], LeftCode::kJump) << f;
  }
}

// A rigid cluster turning about z while it moves 1 mm per frame along x: X 40 mm above the plane of its three
// partners A, B, C (Z up), every sample measured. `height(f)` is X's height above that plane.
enum ClusterMarker : std::size_t { kTop, kP, kQ, kR, kClusterMarkers };
template <typename Height>
Trial Cluster(Height height) {
  Trial t = MakeEmptyTrial({"X", "A", "B", "C"}, kFrames, kRate, Units::kMillimetres);
  for (std::size_t f = 0; f < kFrames; ++f) {
    const double turn = 0.003 * static_cast<double>(f), c = std::cos(turn), s = std::sin(turn);
    const double local[kClusterMarkers][3] = {{30, 30, height(f)}, {0, 0, 0}, {100, 0, 0}, {0, 100, 0}};
    for (std::size_t m = 0; m < kClusterMarkers; ++m) {
      double* p = t.at(f, m);
      p[0] = static_cast<double>(f) + c * local[m][0] - s * local[m][1];
      p[1] = s * local[m][0] + c * local[m][1];
      p[2] = 1000.0 + local[m][2];
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  return t;
}

// `input` with X's gap [kGapFirst, kGapLast] filled by its mirror image through the partners' plane (z = 1000).
Trial MirroredTop(const Trial& input, const Trial& truth) {
  Trial out = input;
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) {
    const double* q = truth.at(f, kTop);
    double* p = out.at(f, kTop);
    p[0] = q[0];
    p[1] = q[1];
    p[2] = 2000.0 - q[2];
    out.state[out.sample(f, kTop)] = SampleState::kFilled;
  }
  return out;
}

TEST(KeepPlausible, AMirrorImageThroughThePartnersIsLeftThoughEveryDistanceMatches) {
  const Trial truth = Cluster([](std::size_t) { return 40.0; });
  Trial input = truth;
  Remove(input, kTop, kGapFirst, kGapLast);
  // 80 mm below the truth, at exactly its distances from A, B and C, inside the volume, and 40 mm from their
  // plane, beyond 2.5 % of the volume's diagonal (about 1.1 m: 28 mm). Of the other rules only the speed rule (at
  // most about 2.5 mm per frame from either anchor) would leave anything, some 40 frames at each end of the gap.
  Trial out = MirroredTop(input, truth);
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, out, codes);
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) {
    EXPECT_EQ(out.state_at(f, kTop), SampleState::kMissing) << f;
    EXPECT_EQ(codes[out.sample(f, kTop)], LeftCode::kMirrored) << f;
  }
  EXPECT_NE(LeftCodeText(LeftCode::kMirrored, FillOptions{}).find("mirror image"), std::string::npos);

  // The true position passes.
  Trial exact = FilledX(input, truth, 0.0);
  std::vector<LeftCode> none(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, exact, none);
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) EXPECT_EQ(exact.state_at(f, kTop), SampleState::kFilled) << f;
}

// Fills X's gap in `truth` with its mirror image and expects the guard to leave none of it as one (and to keep
// the middle of the gap).
void ExpectNoMirrorImageLeft(const Trial& truth) {
  Trial input = truth;
  Remove(input, kTop, kGapFirst, kGapLast);
  Trial out = MirroredTop(input, truth);
  std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, {}, {}, out, codes);
  for (std::size_t f = kGapFirst; f <= kGapLast; ++f) EXPECT_NE(codes[out.sample(f, kTop)], LeftCode::kMirrored) << f;
  EXPECT_EQ(out.state_at(500, kTop), SampleState::kFilled);
}

TEST(KeepPlausible, AMirrorImageNearThePartnersPlaneIsLeftToTheOtherRules) {
  // X 20 mm above the plane: its mirror image is 40 mm off, within twice the reach (2 × 28 mm), an error of the
  // size the other rules leave to the method's σ.
  ExpectNoMirrorImageLeft(Cluster([](std::size_t) { return 20.0; }));
}

TEST(KeepPlausible, ASideTheTrialMeasuredTheMarkerOnIsNoMirrorImage) {
  // X passes through its partners' plane and back in the frames measured (40 mm above to 40 mm below): neither
  // side is the body's, so the fill below the plane stays.
  ExpectNoMirrorImageLeft(Cluster([](std::size_t f) { return 40.0 * std::cos(0.01 * static_cast<double>(f)); }));
}

// A method standing in for one that estimates its error: it writes the true position of every missing sample
// (moved by dy along y) with the σ it is given, so that only the σ (and the move) decides what the guard keeps.
FillMethod TruthWithSigma(const Trial& truth, double sigma_mm, double dy = 0.0) {
  return [&truth, sigma_mm, dy](Trial& out, MethodContext& ctx) {
    for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
      const Gap& g = ctx.gaps[i];
      for (std::size_t f = g.first; f <= g.last; ++f) {
        const double* q = truth.at(f, g.marker);
        double* p = out.at(f, g.marker);
        for (int k = 0; k < 3; ++k) p[k] = q[k];
        p[1] += dy;
        out.state[out.sample(f, g.marker)] = SampleState::kFilled;
      }
      ctx.sigma_mm[i].assign(g.length(), sigma_mm);
    }
  };
}

TEST(GuardedFill, LeavesSamplesWhoseOwnSigmaPutsTwoSigmaBeyondTheVolumesMarginWhereTooFewPartnersCheckThem) {
  const Trial truth = Body();
  Trial input = truth;
  for (std::size_t m : {kX, kA, kB, kC, kD}) Remove(input, m, kGapFirst, kGapLast);
  // Two of X's partners (F, G) are measured in the gap: their distances cannot pin X down. The measured volume:
  // x from -1000 to 2000, y ±1000, z 0 to 1800 mm; diagonal 3.9 m, margin 390 mm. A σ of 250 mm puts 2σ beyond
  // it; 150 mm does not; an infinite σ never passes.
  for (double sigma : {250.0, std::numeric_limits<double>::infinity()}) {
    const FillResult r = GuardedFill(input, FillOptions{}, {}, nullptr, TruthWithSigma(truth, sigma));
    const GapReport& x = r.report.gaps[0];
    ASSERT_EQ(x.gap.marker, kX);
    EXPECT_EQ(x.filled_samples, 0u) << sigma;
    EXPECT_EQ(x.status, GapStatus::kNotFilled);
    EXPECT_NE(x.reason.find("2σ exceeds 10 % of the diagonal"), std::string::npos) << x.reason;
  }
  const FillResult kept = GuardedFill(input, FillOptions{}, {}, nullptr, TruthWithSigma(truth, 150.0));
  EXPECT_EQ(kept.report.gaps[0].filled_samples, kGapLast - kGapFirst + 1);

  // With three partners measured (A back in the gap), one of them with a narrow range (A, 50 mm away: the 1 m
  // partners' ranges are 400 mm wide), their distances check the sample, and σ does not decide.
  Trial checked = truth;
  for (std::size_t m : {kX, kB, kC, kD}) Remove(checked, m, kGapFirst, kGapLast);
  const FillResult pinned = GuardedFill(checked, FillOptions{}, {}, nullptr, TruthWithSigma(truth, 250.0));
  EXPECT_EQ(pinned.report.gaps[0].filled_samples, kGapLast - kGapFirst + 1);
}

TEST(GuardedFill, LeavesSamplesWhoseOwnSigmaPutsTwoSigmaBeyondTheMarginWhereNoPartnerMeasuredChecksThemClosely) {
  // X swinging 300 mm up and down: all six of its partners are measured in the gap, but the distance ranges the
  // trial allows them are wider than 5 % of the measured volume's diagonal (x -1000 to 2000, y ±1000, z -800 to
  // 1300 mm: 4.17 m, so 209 mm). Passing their distances then confines a sample that closely in no direction,
  // and the method's own σ decides, as where fewer than three partners are measured: 250 mm puts 2σ beyond the
  // margin, 150 mm does not.
  auto swinging = [](bool with_a) {
    Trial t = Body();
    for (std::size_t f = 0; f < kFrames; ++f)
      for (std::size_t m : {kX, kA})
        if (m == kX || with_a) t.at(f, m)[2] += 300.0 * std::sin(0.02 * static_cast<double>(f));
    return t;
  };
  const Trial truth = swinging(false);
  Trial input = truth;
  Remove(input, kX, kGapFirst, kGapLast);
  const std::size_t gap = kGapLast - kGapFirst + 1;
  const FillResult r = GuardedFill(input, FillOptions{}, {}, nullptr, TruthWithSigma(truth, 250.0));
  const GapReport& x = r.report.gaps[0];
  ASSERT_EQ(x.gap.marker, kX);
  EXPECT_EQ(x.filled_samples, 0u);
  EXPECT_NE(x.reason.find("none of the marker's steadiest partners measured there has a distance range narrower "
                          "than 5 % of the diagonal of the trial's measured volume"),
            std::string::npos)
      << x.reason;
  EXPECT_EQ(GuardedFill(input, FillOptions{}, {}, nullptr, TruthWithSigma(truth, 150.0)).report.samples_filled, gap);

  // auto guards its candidates without this reading (a candidate's sample there still disagrees with the others).
  {
    Trial out = truth;
    for (std::size_t f = kGapFirst; f <= kGapLast; ++f) out.state[out.sample(f, kX)] = SampleState::kFilled;
    std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
    KeepPlausible(input, FillOptions{}, {x.gap}, {std::vector<double>(gap, 250.0)}, out, codes,
                  /*sigma_where_partners_loose=*/false);
    std::size_t kept = 0;
    for (std::size_t f = kGapFirst; f <= kGapLast; ++f) kept += out.state_at(f, kX) == SampleState::kFilled;
    EXPECT_EQ(kept, gap);
  }

  // A swinging with X keeps their distance at 50 mm: one partner with a narrow range, and σ does not decide.
  const Trial with_a = swinging(true);
  Trial checked = with_a;
  Remove(checked, kX, kGapFirst, kGapLast);
  EXPECT_EQ(GuardedFill(checked, FillOptions{}, {}, nullptr, TruthWithSigma(with_a, 250.0)).report.samples_filled,
            gap);
}

TEST(GuardedFill, LeavesASampleWhoseCheckedSigmaIsTooLargeWhereOnePartnerIsFarOutsideItsRange) {
  // Every partner of X is measured, A (50 mm away, tolerance 10 mm: allowed 40-60 mm) among them, so rule 6's σ
  // bound does not apply. X moved 55 mm along y is 74 mm from A: beyond A's range by more than twice the tolerance
  // (70 mm), not by three (80 mm, the gross rule), and the five partners about 1 m away pass it (a majority).
  // The measured volume: x -1000 to 2000, y ±1000, z -800 to 1000 mm: diagonal 4.03 m, σ's bound 202 mm. Frame
  // 500 lies 101 frames from either anchor, where the speed rule allows 200 mm.
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, kGapFirst, kGapLast);
  FillOptions rigid;
  rigid.method = "rigid";  // a σ checked on the trial's data
  auto written = [&](const FillOptions& o, double sigma, double dy) {
    const FillResult r = GuardedFill(input, o, {}, nullptr, TruthWithSigma(truth, sigma, dy));
    return r.trial.state_at(500, kX) == SampleState::kFilled;
  };
  // The method says 2σ may exceed the margin, and A says the sample is off: it goes, and the report says why.
  EXPECT_FALSE(written(rigid, 250.0, 55.0));
  const GapReport left = GuardedFill(input, rigid, {}, nullptr, TruthWithSigma(truth, 250.0, 55.0)).report.gaps[0];
  EXPECT_NE(left.reason.find("its distance to one of the marker's steadiest partners leaves the range the trial "
                             "measured by more than twice the tolerance"),
            std::string::npos)
      << left.reason;
  EXPECT_TRUE(written(rigid, 150.0, 55.0));        // the method vouches for it
  EXPECT_TRUE(written(rigid, 250.0, 40.0));        // 64 mm from A: within twice the tolerance
  EXPECT_TRUE(written(FillOptions{}, 250.0, 55.0));  // gomes2021's σ: a solver's variance
}

TEST(GuardedFill, LeavesAShortStretchBetweenSamplesItLeftAsImplausible) {
  // Two of X's partners measured in the gap, so that σ decides (rule 6): 250 mm puts 2σ beyond the margin on every
  // frame but two stretches, frames 500-507 (0.08 s) and 540-551 (0.12 s), where the method says 150 mm. The
  // first is no longer than 0.1 s, with samples the guard left on both sides: it goes with them. The second stays.
  const Trial truth = Body();
  Trial input = truth;
  for (std::size_t m : {kX, kA, kB, kC, kD}) Remove(input, m, kGapFirst, kGapLast);
  const FillMethod method = [&truth](Trial& out, MethodContext& ctx) {
    for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
      const Gap& g = ctx.gaps[i];
      ctx.sigma_mm[i].assign(g.length(), 250.0);
      for (std::size_t f = g.first; f <= g.last; ++f) {
        const double* q = truth.at(f, g.marker);
        double* p = out.at(f, g.marker);
        for (int k = 0; k < 3; ++k) p[k] = q[k];
        out.state[out.sample(f, g.marker)] = SampleState::kFilled;
        if ((500 <= f && f <= 507) || (540 <= f && f <= 551)) ctx.sigma_mm[i][f - g.first] = 150.0;
      }
    }
  };
  const FillResult r = GuardedFill(input, FillOptions{}, {}, nullptr, method);
  const GapReport& x = r.report.gaps[0];
  ASSERT_EQ(x.gap.marker, kX);
  EXPECT_EQ(x.filled_samples, 12u);
  for (std::size_t f = 540; f <= 551; ++f) EXPECT_EQ(r.trial.state_at(f, kX), SampleState::kFilled) << f;
  bool island_named = false;
  for (const LeftStretch& s : x.left)
    if (s.first == 500 && s.last == 507)
      island_named = s.reason.find("a stretch of at most 0.1 s between frames where the estimate failed") == 0;
  EXPECT_TRUE(island_named) << x.reason;
}

TEST(GuardedFill, AMarkerSeenOnTooFewFramesIsFilledOnlyWithinTheHorizonHoweverSmallItsSigma) {
  // Six measured frames: too few to know X's steady partners, as a ghost label seen for a moment. Nothing ties a
  // fill to the body beyond partnerless_horizon_s (20 frames), whatever the method says of its error.
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, 6, kFrames - 1);
  const FillResult r = GuardedFill(input, FillOptions{}, {}, nullptr, TruthWithSigma(truth, 5.0));
  EXPECT_EQ(r.report.samples_filled, 20u);
  EXPECT_NE(r.report.gaps[0].reason.find("on too few frames to know where it belongs"), std::string::npos)
      << r.report.gaps[0].reason;
}

TEST(GuardedFill, NamesEachReasonOnceWithEveryStretchItLeft) {
  // A method that writes the truth with two 8 mm steps in it (frames 450–469 and 520–539 raised): four jumps,
  // so four holes of two frames, all for the same reason, which the gap's reason names once.
  const Trial truth = Body();
  Trial input = truth;
  Remove(input, kX, kGapFirst, kGapLast);
  const FillMethod stepped = [&truth](Trial& out, MethodContext& ctx) {
    for (const Gap& g : ctx.gaps)
      for (std::size_t f = g.first; f <= g.last; ++f) {
        const double* q = truth.at(f, g.marker);
        double* p = out.at(f, g.marker);
        for (int k = 0; k < 3; ++k) p[k] = q[k];
        if ((450 <= f && f <= 469) || (520 <= f && f <= 539)) p[1] += 8.0;
        out.state[out.sample(f, g.marker)] = SampleState::kFilled;
      }
  };
  const FillResult r = GuardedFill(input, FillOptions{}, {}, nullptr, stepped);
  const GapReport& x = r.report.gaps[0];
  ASSERT_EQ(x.left.size(), 4u);
  const std::size_t holes[4][2] = {{449, 450}, {469, 470}, {519, 520}, {539, 540}};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(x.left[k].first, holes[k][0]);
    EXPECT_EQ(x.left[k].last, holes[k][1]);
    EXPECT_EQ(x.left[k].reason, x.left[0].reason);
  }
  EXPECT_EQ(x.status, GapStatus::kPartlyFilled);
  EXPECT_EQ(x.reason, "frames 449-450, 469-470, 519-520 and 539-540: " + x.left[0].reason);
}

TEST(PinnedByPartners, MarksTheSamplesThatThreeMeasuredPartnersWithNarrowRangesConfine) {
  // Body() stretched along x to 12 m: X's six partners keep fixed distances (50 mm and 1 m), so each one's allowed
  // range is the guard's tolerance on either side, at most 400 mm wide, under 5 % of the measured volume's
  // diagonal (about 600 mm).
  auto stretched = [] {
    Trial t = Body();
    for (std::size_t f = 0; f < kFrames; ++f)
      for (std::size_t m = 0; m < kMarkers; ++m) t.at(f, m)[0] += 9.0 * static_cast<double>(f);
    return t;
  };
  auto marked = [](const std::vector<std::uint8_t>& pinned, std::size_t m, std::size_t first, std::size_t last) {
    std::size_t n = 0;
    for (std::size_t f = first; f <= last; ++f) n += pinned[f * kMarkers + m];
    return n;
  };
  const std::size_t gap = kGapLast - kGapFirst + 1;
  {
    Trial input = stretched();
    Remove(input, kX, kGapFirst, kGapLast);
    const std::vector<std::uint8_t> pinned = PinnedByPartners(input);
    ASSERT_EQ(pinned.size(), kFrames * kMarkers);
    EXPECT_EQ(marked(pinned, kX, kGapFirst, kGapLast), gap);
    EXPECT_EQ(marked(pinned, kX, 0, kGapFirst - 1) + marked(pinned, kX, kGapLast + 1, kFrames - 1), 0u);  // measured
  }
  {
    // Three of them measured in the first half of the gap, two in the second.
    Trial input = stretched();
    Remove(input, kX, kGapFirst, kGapLast);
    for (std::size_t m : {kD, kF, kG}) Remove(input, m, kGapFirst, kGapLast);
    Remove(input, kC, kGapFirst + gap / 2, kGapLast);
    const std::vector<std::uint8_t> pinned = PinnedByPartners(input);
    EXPECT_EQ(marked(pinned, kX, kGapFirst, kGapFirst + gap / 2 - 1), gap / 2);
    EXPECT_EQ(marked(pinned, kX, kGapFirst + gap / 2, kGapLast), 0u);
  }
  {
    // X swinging 300 mm up and down on the body as it is (1 m along x): its distances to the six vary by hundreds
    // of millimetres, and their ranges are wider than 5 % of the diagonal (about 200 mm). Measured, they check
    // X less closely than that, and pin nothing.
    Trial input = Body();
    for (std::size_t f = 0; f < kFrames; ++f) input.at(f, kX)[2] += 300.0 * std::sin(0.02 * static_cast<double>(f));
    Remove(input, kX, kGapFirst, kGapLast);
    EXPECT_EQ(marked(PinnedByPartners(input), kX, kGapFirst, kGapLast), 0u);
  }
}

TEST(BeyondTheData, MarksWhatNoFillMayWriteWhateverItsEstimate) {
  FillOptions options;  // partnerless_horizon_s = 0.2 (20 frames), dropout_interpolation_s = 0.1 (10 frames)
  auto marked = [](const std::vector<std::uint8_t>& beyond, std::size_t m, std::size_t first, std::size_t last) {
    std::size_t n = 0;
    for (std::size_t f = first; f <= last; ++f) n += beyond[f * kMarkers + m];
    return n;
  };
  {
    // X's partners all hidden in its gap (only WILD measured): the gap's frames beyond 20 of X's own samples.
    Trial input = Body();
    for (std::size_t m : {kX, kA, kB, kC, kD, kF, kG}) Remove(input, m, kGapFirst, kGapLast);
    const std::vector<std::uint8_t> beyond = BeyondTheData(input, options);
    ASSERT_EQ(beyond.size(), kFrames * kMarkers);
    EXPECT_EQ(marked(beyond, kX, kGapFirst, kGapFirst + 19), 0u);
    EXPECT_EQ(marked(beyond, kX, kGapFirst + 20, kGapLast - 20), kGapLast - kGapFirst + 1 - 40);
    EXPECT_EQ(marked(beyond, kX, kGapLast - 19, kGapLast), 0u);
    EXPECT_EQ(marked(beyond, kWild, 0, kFrames - 1), 0u);  // measured throughout
  }
  {
    // One partner back in the gap ties X to the body on every frame.
    Trial input = Body();
    for (std::size_t m : {kX, kB, kC, kD, kF, kG}) Remove(input, m, kGapFirst, kGapLast);
    EXPECT_EQ(marked(BeyondTheData(input, options), kX, 0, kFrames - 1), 0u);
  }
  {
    // A marker seen on six frames (its partners unknown) beyond the horizon, and one never measured: everywhere.
    Trial input = Body();
    Remove(input, kX, 6, kFrames - 1);
    Remove(input, kA, 0, kFrames - 1);
    const std::vector<std::uint8_t> beyond = BeyondTheData(input, options);
    EXPECT_EQ(marked(beyond, kX, 6, 25), 0u);
    EXPECT_EQ(marked(beyond, kX, 26, kFrames - 1), kFrames - 26);
    EXPECT_EQ(marked(beyond, kA, 0, kFrames - 1), kFrames);
  }
  {
    // Whole-body drop-outs: at the start and a long one inside are marked for every marker; a brief one inside,
    // which rule 1 interpolates, is not, even where it falls 50 frames into a longer gap of X (the interpolation
    // joins whatever the guard kept on either side).
    Trial input = Body();
    for (std::size_t m = 0; m < kMarkers; ++m) {
      Remove(input, m, 0, 4);
      Remove(input, m, 100, 109);
      Remove(input, m, 200, 211);
      Remove(input, m, 650, 655);
    }
    Remove(input, kX, 600, 699);
    const std::vector<std::uint8_t> beyond = BeyondTheData(input, options);
    for (std::size_t m = 0; m < kMarkers; ++m) {
      EXPECT_EQ(marked(beyond, m, 0, 4), 5u) << m;
      EXPECT_EQ(marked(beyond, m, 100, 109), 0u) << m;
      EXPECT_EQ(marked(beyond, m, 200, 211), 12u) << m;
      EXPECT_EQ(marked(beyond, m, 650, 655), 0u) << m;
    }
    EXPECT_EQ(marked(beyond, kX, 600, 699), 0u);  // its partners are measured around the drop-out
  }
}

TEST(BeyondTheData, NoMethodWritesASampleItMarks) {
  // A walker with realistic gaps, a knee hidden for a second while its partners are measured, a marker seen on 8
  // frames (a ghost label), a brief whole-body drop-out inside the knee's gap and a long one of 30 frames: each
  // method's guarded output keeps none of the samples BeyondTheData marks, and the knee's gap, which the data
  // support, is filled (by gomes2021 and auto; rigid finds no donor present throughout it, pattern and pca keep
  // their own conditions).
  synth::WalkerOptions w;
  w.frames = 600;
  w.seed = 3;
  Trial input = synth::MakeWalker(w);
  synth::AddOcclusionGaps(input, w.seed);
  const std::size_t n = input.markers(), ghost = 1;
  Remove(input, ghost, 8, w.frames - 1);
  for (std::size_t m = 0; m < n; ++m) {
    Remove(input, m, 450, 479);
    Remove(input, m, 150, 154);  // brief: interpolated, here from the knee's fill around it
  }
  std::size_t knee = 0;
  while (input.labels[knee] != "LKNE") ++knee;
  Remove(input, knee, 100, 219);
  const std::vector<std::uint8_t> beyond = BeyondTheData(input, FillOptions{});
  for (std::size_t f = 100; f <= 219; ++f) EXPECT_FALSE(beyond[f * n + knee]) << f;
  // The ghost beyond 0.2 s (24 frames at 120 Hz) of its samples but for the brief drop-out, and the long drop-out
  // (longer than 0.1 s).
  for (std::size_t f = 8 + 24; f < w.frames; ++f)
    if (f < 150 || f > 154) EXPECT_TRUE(beyond[f * n + ghost]) << f;
  for (std::size_t f = 450; f <= 479; ++f)
    for (std::size_t m = 0; m < n; ++m) EXPECT_TRUE(beyond[f * n + m]) << f << " " << m;
  for (const MethodInfo& method : Methods()) {
    FillOptions o;
    o.method = method.name;
    const FillResult r = Fill(input, o);
    std::size_t written = 0;
    for (std::size_t s = 0; s < beyond.size(); ++s) written += beyond[s] && r.trial.state[s] != SampleState::kMissing;
    EXPECT_EQ(written, 0u) << method.name;
    if (method.name == "gomes2021" || method.name == "auto")
      for (std::size_t f : {152, 160}) EXPECT_EQ(r.trial.state_at(f, knee), SampleState::kFilled) << method.name;
  }
}

}  // namespace
}  // namespace gapfill
