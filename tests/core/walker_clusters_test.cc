// The walker's extra cluster markers (tools/synth AddClusterMarkers), used for the big-trial runs: they ride
// rigidly on their segment, keep the walker's own markers and gaps, and are deterministic.
#include <cmath>
#include <set>

#include "gapfill/error.h"
#include "gtest/gtest.h"
#include "walker.h"

namespace gapfill {
namespace {

double Distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(WalkerClusters, AddsMarkersThatMoveRigidlyWithTheirSegment) {
  synth::WalkerOptions o;
  o.frames = 480;
  Trial base = synth::MakeWalker(o);
  synth::AddOcclusionGaps(base, 3);
  Trial t = base;
  synth::AddClusterMarkers(t, 100, 3);
  ASSERT_EQ(t.markers(), 100u);
  EXPECT_EQ(std::set<std::string>(t.labels.begin(), t.labels.end()).size(), 100u);
  EXPECT_EQ(t.labels[41], "PELVIS1");
  EXPECT_EQ(t.labels[44], "LSHANK1");
  for (std::size_t f = 0; f < t.frames; ++f)  // the walker's own markers and gaps are untouched
    for (std::size_t m = 0; m < base.markers(); ++m) {
      ASSERT_EQ(t.state_at(f, m), base.state_at(f, m));
      ASSERT_EQ(t.at(f, m)[0], base.at(f, m)[0]);
    }
  // LSHANK1 keeps its distance to LANK within a few mm (soft tissue and noise) while the shank swings.
  const std::size_t c = 44, knee = *FindMarker(t, "LANK");
  double lo = 1e9, hi = 0, travel_lo = 1e9, travel_hi = -1e9;
  for (std::size_t f = 0; f < t.frames; ++f) {
    if (!t.present(f, c) || !t.present(f, knee)) continue;
    const double d = Distance(t.at(f, c), t.at(f, knee));
    lo = std::min(lo, d), hi = std::max(hi, d);
    travel_lo = std::min(travel_lo, t.at(f, c)[2]), travel_hi = std::max(travel_hi, t.at(f, c)[2]);
  }
  EXPECT_LT(hi - lo, 6.0);
  EXPECT_GT(travel_hi - travel_lo, 20.0) << "the marker moves with the leg";
  Trial again = base;
  synth::AddClusterMarkers(again, 100, 3);
  EXPECT_EQ(again.xyz, t.xyz);
}

TEST(WalkerClusters, RefusesFewerMarkersThanTheWalkerHasOrMoreThan1000) {
  synth::WalkerOptions o;
  o.frames = 30;
  Trial t = synth::MakeWalker(o);
  EXPECT_THROW(synth::AddClusterMarkers(t, 40, 1), Error);
  EXPECT_THROW(synth::AddClusterMarkers(t, 1001, 1), Error);
  synth::AddClusterMarkers(t, 41, 1);
  EXPECT_EQ(t.markers(), 41u);
}

}  // namespace
}  // namespace gapfill
