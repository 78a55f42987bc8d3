// gomes2021_rigid end to end through Fill(): gomes2021 with the fourth (rigid-body) principle, on generated trials
// where the rigid assumption holds (rigid clusters), and the pass with the fourth principle on.
#include <cmath>
#include <vector>

#include "fill/gomes2021/auxiliary_markers.h"
#include "fill/gomes2021/passes.h"
#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "comparator_checks.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

FillOptions Method(const char* name) {
  FillOptions o;
  o.method = name;
  return o;
}

TEST(Gomes2021Rigid, IsRegisteredBesideGomes2021AndFillsEdges) {
  const MethodInfo* m = FindMethod("gomes2021_rigid");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->fills_edges);
  EXPECT_TRUE(ValidateOptions(Method("gomes2021_rigid")).empty());
}

TEST(Gomes2021Rigid, FillsRigidClustersOfManyShapesBelowGomes2021sError) {
  double ours = 0.0, paper = 0.0, worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Trial truth = testing::RigidClusterTrial(600, 8, 100.0, seed);
    Trial t = truth;
    testing::RemoveSamples(t, 0, 100, 220);
    testing::RemoveSamples(t, 3, 150, 400);
    testing::RemoveSamples(t, 5, 300, 330);
    const auto gaps = FindGaps(t);
    const FillResult r = Fill(t, Method("gomes2021_rigid"));
    for (const auto& g : r.report.gaps) EXPECT_EQ(g.status, GapStatus::kFilled) << g.reason;
    const double e = testing::RmseOverGaps(r.trial, truth, gaps);
    worst = std::max(worst, e);
    ours += e / 10.0;
    paper += testing::RmseOverGaps(Fill(t, FillOptions{}).trial, truth, gaps) / 10.0;
  }
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(ours, 0.75 * paper);
}

TEST(Gomes2021Rigid, FillsStartAndEndGaps) {
  const Trial truth = testing::RigidClusterTrial(300, 6);
  Trial t = truth;
  testing::RemoveSamples(t, 1, 0, 59);
  testing::RemoveSamples(t, 2, 240, 299);
  const auto gaps = FindGaps(t);
  const FillResult r = Fill(t, Method("gomes2021_rigid"));
  for (const auto& g : r.report.gaps) EXPECT_EQ(g.status, GapStatus::kFilled) << g.reason;
  EXPECT_LT(testing::RmseOverGaps(r.trial, truth, gaps), 0.2);
}

// Joint problems: where every auxiliary marker is itself missing at a frame there are fewer than three donors and
// no rigid term; the frame is solved from the paper's principles alone, as in gomes2021.
TEST(Gomes2021Rigid, PassWithoutACompleteFrameFillsEverythingAndKeepsMeasuredSamples) {
  const Trial truth = testing::RigidClusterTrial(400, 7);
  Trial t = truth;
  const std::size_t n = t.markers();
  for (std::size_t m = 0; m < n; ++m) testing::RemoveSamples(t, m, m * 50, m * 50 + 60);
  const auto aux = gomes::FindAuxiliaryMarkers(truth, 6, 30.0);
  gomes::UkfSettings ukf;
  gomes::PassSettings settings;
  ukf.dt = settings.dt = 1.0 / truth.rate;
  settings.rigid_principle = true;
  gomes::SharedGain gain(ukf);
  Progress progress;
  gomes::PassResult r;
  ASSERT_TRUE(gomes::RunPass(t, aux, gomes::Direction::kForward, 399, settings, gain, progress, "forward pass", 0, 1,
                             r));
  double worst = 0.0;
  for (std::size_t s = 0; s < t.state.size(); ++s) {
    if (t.state[s] != SampleState::kMissing) {
      EXPECT_EQ(r.xyz[3 * s], t.xyz[3 * s]);
      continue;
    }
    if (s / n < 61) continue;  // marker 0's gap at the start: forward cannot reach it
    EXPECT_EQ(r.estimated[s], 1) << "frame " << s / n << " marker " << s % n;
    double e = 0.0;
    for (int k = 0; k < 3; ++k) e += std::pow(r.xyz[3 * s + k] - truth.xyz[3 * s + k], 2);
    worst = std::max(worst, std::sqrt(e));
  }
  EXPECT_LT(worst, 1.0);
}

}  // namespace
}  // namespace gapfill
