// One pass (§3.2 frame by frame, §3.3) and the sigmoid fusion weight (§4.3).
#include "fill/gomes2021/passes.h"

#include <cmath>

#include "fill/gomes2021/auxiliary_markers.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill::gomes {
namespace {

TEST(FusionWeight, IsZeroAtTheGapsStartOneAtItsEndHalfInTheMiddleAndMonotone) {
  for (double steepness : {1.0, 10.0, 40.0}) {
    const Gap g{0, 100, 200};  // 101 frames: frame 150 is the middle
    EXPECT_EQ(BackwardWeight(100, g, steepness), 0.0);
    EXPECT_EQ(BackwardWeight(200, g, steepness), 1.0);
    EXPECT_NEAR(BackwardWeight(150, g, steepness), 0.5, 1e-15);
    for (std::size_t f = 100; f < 200; ++f) EXPECT_LT(BackwardWeight(f, g, steepness), BackwardWeight(f + 1, g, steepness));
  }
  EXPECT_EQ(BackwardWeight(7, Gap{0, 7, 7}, 10.0), 0.5);  // a one-frame gap: both passes alike
  // Steeper means closer to a step: at a quarter of the gap the backward pass weighs less.
  EXPECT_LT(BackwardWeight(125, Gap{0, 100, 200}, 40.0), BackwardWeight(125, Gap{0, 100, 200}, 1.0));
}

struct PassFixture {
  Trial truth = testing::RigidClusterTrial(400, 7);
  Trial trial = truth;
  std::vector<std::vector<std::size_t>> aux;
  UkfSettings ukf;
  PassSettings settings;
  PassFixture() {
    ukf.dt = settings.dt = 1.0 / truth.rate;
    aux = FindAuxiliaryMarkers(truth, 6, 30.0);
  }
  double Error(const PassResult& r, std::size_t f, std::size_t m) const {
    const std::size_t s = f * trial.markers() + m;
    double e = 0.0;
    for (int k = 0; k < 3; ++k) e += std::pow(r.xyz[3 * s + k] - truth.at(f, m)[k], 2);
    return std::sqrt(e);
  }
};

TEST(Pass, ForwardFillsEveryGapWithAValidSampleBeforeIt) {
  PassFixture p;
  testing::RemoveSamples(p.trial, 0, 0, 30);     // touches the start: forward cannot reach it
  testing::RemoveSamples(p.trial, 1, 100, 180);
  testing::RemoveSamples(p.trial, 2, 150, 399);  // touches the end
  SharedGain gain(p.ukf);
  Progress progress;
  PassResult r;
  ASSERT_TRUE(RunPass(p.trial, p.aux, Direction::kForward, 399, p.settings, gain, progress, "forward pass", 0, 1, r));
  const std::size_t n = p.trial.markers();
  for (std::size_t f = 0; f <= 30; ++f) EXPECT_EQ(r.estimated[f * n + 0], 0);
  for (std::size_t f = 100; f <= 180; ++f) {
    EXPECT_EQ(r.estimated[f * n + 1], 1);
    EXPECT_LT(p.Error(r, f, 1), 1.0) << f;
  }
  for (std::size_t f = 150; f < 400; ++f) {
    EXPECT_EQ(r.estimated[f * n + 2], 1);
    EXPECT_LT(p.Error(r, f, 2), 1.0) << f;
  }
  for (std::size_t s = 0; s < p.trial.state.size(); ++s)
    if (p.trial.state[s] == SampleState::kMeasured) EXPECT_EQ(r.estimated[s], 0);
}

TEST(Pass, BackwardFillsTheGapAtTheStartAndNeedsNoCompleteFrame) {
  PassFixture p;
  // Staggered gaps so that no frame is complete.
  const std::size_t n = p.trial.markers();
  for (std::size_t m = 0; m < n; ++m) testing::RemoveSamples(p.trial, m, m * 50, m * 50 + 60);  // 0-60, 50-110, ..., 300-360
  testing::RemoveSamples(p.trial, 6, 0, 20);
  SharedGain gain(p.ukf);
  Progress progress;
  PassResult r;
  ASSERT_TRUE(RunPass(p.trial, p.aux, Direction::kBackward, 0, p.settings, gain, progress, "backward pass", 0, 1, r));
  for (std::size_t s = 0; s < p.trial.state.size(); ++s)
    if (p.trial.state[s] == SampleState::kMissing) {
      EXPECT_EQ(r.estimated[s], 1) << "frame " << s / n << " marker " << s % n;
      EXPECT_LT(p.Error(r, s / n, s % n), 1.0) << "frame " << s / n << " marker " << s % n;
    }
}

TEST(Pass, StopsWhenProgressSaysSo) {
  PassFixture p;
  testing::RemoveSamples(p.trial, 1, 100, 180);
  SharedGain gain(p.ukf);
  int calls = 0;
  Progress progress([&](double, std::string_view stage) {
    EXPECT_EQ(stage, "forward pass");
    return ++calls < 10;
  }, 0.0);
  PassResult r;
  EXPECT_FALSE(RunPass(p.trial, p.aux, Direction::kForward, 399, p.settings, gain, progress, "forward pass", 0, 1, r));
  EXPECT_EQ(calls, 10);
  EXPECT_EQ(r.counters.frames, 9u);
}

}  // namespace
}  // namespace gapfill::gomes
