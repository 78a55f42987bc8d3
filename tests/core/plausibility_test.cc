// Fill()'s guard on hand-made cases whose answer is known: which filled samples KeepPlausible keeps, and why it
// removes the others (docs/algorithm.md, "What the data support").
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fill/plausibility.h"
#include "gapfill/fill.h"
#include "gapfill/trial.h"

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
  KeepPlausible(input, FillOptions{}, out, codes);
  EXPECT_EQ(out.state_at(500, kX), SampleState::kMissing);
  EXPECT_EQ(codes[out.sample(500, kX)], LeftCode::kPartnerDistance);

  // The true position passes every rule.
  Trial exact = FilledX(input, truth, 0.0);
  std::vector<LeftCode> none(input.state.size(), LeftCode::kNone);
  KeepPlausible(input, FillOptions{}, exact, none);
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
  KeepPlausible(input, options, out, codes);
  EXPECT_EQ(out.state_at(kGapFirst + 9, kX), SampleState::kFilled);    // 0.1 s after its last sample
  EXPECT_EQ(out.state_at(kGapFirst + 19, kX), SampleState::kFilled);   // 0.2 s
  EXPECT_EQ(out.state_at(kGapFirst + 29, kX), SampleState::kMissing);  // 0.3 s
  EXPECT_EQ(codes[out.sample(kGapFirst + 29, kX)], LeftCode::kNoPartner);
  EXPECT_EQ(out.state_at(kGapLast - 19, kX), SampleState::kFilled);    // 0.2 s before its next sample
  EXPECT_EQ(out.state_at(kGapLast - 29, kX), SampleState::kMissing);
  EXPECT_NE(LeftCodeText(LeftCode::kNoPartner, options).find("0.2 s away (partnerless_horizon_s)"), std::string::npos);
}

}  // namespace
}  // namespace gapfill
