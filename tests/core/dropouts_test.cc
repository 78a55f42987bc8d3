// Whole-body drop-outs (frames where no marker at all is measured: the subject walked out of the capture volume, or
// every camera lost it) at the start, in the middle and at the end of a generated walker, for every method: nothing
// is written where nothing is measured except across a brief drop-out with the marker's samples on both sides,
// where the fill is the interpolation between them; no written sample leaves the measured volume; each frame left
// is reported with the drop-out's reason. On the code before the guard, gomes2021 extrapolated through every
// drop-out and wrote all of them.
#include <cmath>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "gapfill/metrics.h"
#include "synthetic.h"
#include "walker.h"

namespace gapfill {
namespace {

constexpr std::size_t kFrames = 1200;                   // 10 s at 120 Hz
constexpr std::size_t kStartLast = 95;                  // frames 0-95: nobody there yet
constexpr std::size_t kMiddleFirst = 500, kMiddleLast = 619;  // 1 s lost in the middle
constexpr std::size_t kBriefFirst = 800, kBriefLast = 805;    // 0.05 s: brief, interpolated
constexpr std::size_t kEndFirst = 1110;                 // frames 1110-1199: gone again

Trial WalkerWithDropouts() {
  synth::WalkerOptions o;
  o.frames = kFrames;
  Trial t = synth::MakeWalker(o);
  for (std::size_t m = 0; m < t.markers(); ++m) {
    testing::RemoveSamples(t, m, 0, kStartLast);
    testing::RemoveSamples(t, m, kMiddleFirst, kMiddleLast);
    testing::RemoveSamples(t, m, kBriefFirst, kBriefLast);
    testing::RemoveSamples(t, m, kEndFirst, kFrames - 1);
  }
  // Ordinary occlusions that run into the drop-outs: the frames next to them are supported, the drop-outs not.
  testing::RemoveSamples(t, 3, kStartLast + 1, 150);   // LBHD-ish: from the start drop-out on
  testing::RemoveSamples(t, 20, 450, kMiddleFirst - 1);  // into the middle drop-out
  testing::RemoveSamples(t, 30, kMiddleLast + 1, 700);   // out of it
  testing::RemoveSamples(t, 35, 1050, kEndFirst - 1);    // into the end drop-out
  return t;
}

bool InDropout(std::size_t f) {
  return f <= kStartLast || (f >= kMiddleFirst && f <= kMiddleLast) || f >= kEndFirst;
}

class Dropouts : public ::testing::TestWithParam<std::string> {};

TEST_P(Dropouts, NothingIsWrittenWhereNothingIsMeasuredButBriefDropoutsAreInterpolated) {
  const Trial input = WalkerWithDropouts();
  const Trial truth = [] {
    synth::WalkerOptions o;
    o.frames = kFrames;
    return synth::MakeWalker(o);
  }();
  FillOptions options;
  options.method = GetParam();
  const FillResult r = Fill(input, options);
  for (std::size_t f = 0; f < input.frames; ++f)
    for (std::size_t m = 0; m < input.markers(); ++m)
      if (InDropout(f)) ASSERT_EQ(r.trial.state_at(f, m), SampleState::kMissing) << "frame " << f << " marker " << m;
  // The brief drop-out: every marker measured on both sides is interpolated between its own samples, to within
  // a few millimetres of the truth of a walk.
  for (std::size_t m = 0; m < input.markers(); ++m) {
    for (std::size_t f = kBriefFirst; f <= kBriefLast; ++f) {
      ASSERT_EQ(r.trial.state_at(f, m), SampleState::kFilled) << "frame " << f << " marker " << m;
      double e2 = 0.0;
      for (int k = 0; k < 3; ++k) e2 += std::pow(r.trial.at(f, m)[k] - truth.at(f, m)[k], 2);
      EXPECT_LT(std::sqrt(e2), 10.0) << "frame " << f << " marker " << m;
    }
  }
  const VolumeCheck check = CheckAgainstVolume(input, r.trial);
  EXPECT_EQ(check.outside, 0u);
  // Each drop-out frame of a gap is reported with the drop-out's reason.
  for (const GapReport& g : r.report.gaps)
    for (const LeftStretch& s : g.left) {
      if (!InDropout(s.first)) continue;
      const bool at_end = s.first <= kStartLast || s.first >= kEndFirst;
      EXPECT_EQ(s.reason.rfind(at_end ? "no marker at all is measured in these frames, at the trial's start or end"
                                      : "no marker at all is measured in these frames, a drop-out longer than 0.1 s",
                               0),
                0u)
          << s.first << "-" << s.last << ": " << s.reason;
    }
}

// The frames next to a drop-out, where the other markers are measured, are filled by gomes2021: the drop-out
// stops the passes, it does not cost the supported part of the gap.
TEST(Dropouts, Gomes2021FillsTheSupportedFramesNextToADropout) {
  const Trial input = WalkerWithDropouts();
  const FillResult r = Fill(input, FillOptions{});
  std::size_t filled = 0, total = 0;
  for (const auto& [m, first, last] : {std::tuple<std::size_t, std::size_t, std::size_t>{3, kStartLast + 1, 150},
                                       {20, 450, kMiddleFirst - 1},
                                       {30, kMiddleLast + 1, 700},
                                       {35, 1050, kEndFirst - 1}})
    for (std::size_t f = first; f <= last; ++f) {
      ++total;
      filled += r.trial.state_at(f, m) == SampleState::kFilled;
    }
  EXPECT_EQ(filled, total);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, Dropouts, ::testing::ValuesIn(testing::EveryMethodName()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace gapfill
