// A_i (§3.1.1): markers whose distance SD is below d_thr, lowest first, at most a_thr.
#include "fill/gomes2021/auxiliary_markers.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill::gomes {
namespace {

// A rigid cluster of 4 markers, plus marker 4 that wobbles 10 mm about the cluster (SD ≈ 7 mm) and marker 5 that
// swings 150 mm away from marker 1 and back along a fixed oblique direction (its distances' SDs are tens of mm).
Trial ClusterWithLooseMarkers() {
  static const double kSwing[3] = {0.76, 0.53, 0.30};  // unit length
  Trial rigid = testing::RigidClusterTrial(400, 4);
  std::vector<std::string> labels = rigid.labels;
  labels.push_back("WOBBLE");
  labels.push_back("SWING");
  Trial t = MakeEmptyTrial(labels, rigid.frames, rigid.rate, Units::kMillimetres);
  for (std::size_t f = 0; f < t.frames; ++f) {
    for (std::size_t m = 0; m < 4; ++m)
      for (int k = 0; k < 3; ++k) t.at(f, m)[k] = rigid.at(f, m)[k];
    const double s = static_cast<double>(f) / t.rate;
    for (int k = 0; k < 3; ++k) {
      t.at(f, 4)[k] = rigid.at(f, 0)[k] + (k == 0 ? 50.0 + 10.0 * std::sin(3.0 * s) : 0.0);
      t.at(f, 5)[k] = rigid.at(f, 1)[k] + 150.0 * std::sin(2.0 * s) * kSwing[k];
    }
    for (std::size_t m = 0; m < 6; ++m) t.state[t.sample(f, m)] = SampleState::kMeasured;
  }
  return t;
}

// SD (ddof = 0) of d_ij over the frames where both are present, by the two-pass formula.
double DistanceSd(const Trial& t, std::size_t i, std::size_t j) {
  std::vector<double> d;
  for (std::size_t f = 0; f < t.frames; ++f) {
    if (!t.present(f, i) || !t.present(f, j)) continue;
    const double* a = t.at(f, i);
    const double* b = t.at(f, j);
    d.push_back(std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
  }
  double mean = 0.0, var = 0.0;
  for (double v : d) mean += v / d.size();
  for (double v : d) var += (v - mean) * (v - mean) / d.size();
  return std::sqrt(var);
}

TEST(AuxiliaryMarkers, KeepsMarkersBelowTheThresholdLowestSdFirst) {
  const Trial t = ClusterWithLooseMarkers();
  const auto aux = FindAuxiliaryMarkers(t, 6, 30.0);
  ASSERT_EQ(aux.size(), 6u);
  // The rigid ones first (their SDs are 0 up to rounding, so in any order), then the wobbler.
  ASSERT_EQ(aux[1].size(), 4u);
  EXPECT_EQ(std::set<std::size_t>(aux[1].begin(), aux[1].begin() + 3), (std::set<std::size_t>{0, 2, 3}));
  EXPECT_EQ(aux[1][3], 4u);
  EXPECT_TRUE(aux[5].empty());                                 // the swinger is nobody's
  for (std::size_t i = 0; i < 6; ++i) {
    for (std::size_t k = 0; k < aux[i].size(); ++k) {
      EXPECT_LT(DistanceSd(t, i, aux[i][k]), 30.0);
      if (k > 0) EXPECT_LE(DistanceSd(t, i, aux[i][k - 1]), DistanceSd(t, i, aux[i][k]) + 1e-9);
    }
    for (std::size_t j = 0; j < 6; ++j) {
      const bool listed = std::find(aux[i].begin(), aux[i].end(), j) != aux[i].end();
      if (j != i && !listed) EXPECT_GE(DistanceSd(t, i, j), 30.0) << i << " " << j;
    }
  }
}

TEST(AuxiliaryMarkers, KeepsAtMostAThr) {
  const auto aux = FindAuxiliaryMarkers(testing::RigidClusterTrial(50, 10), 6, 30.0);
  for (const auto& a : aux) EXPECT_EQ(a.size(), 6u);
}

TEST(AuxiliaryMarkers, UsesOnlyFramesWhereBothArePresent) {
  Trial t = ClusterWithLooseMarkers();
  // Knock out the swinging stretch of marker 5 except where it sits still relative to marker 1 (sin ≈ 0).
  for (std::size_t f = 0; f < t.frames; ++f)
    if (std::abs(std::sin(2.0 * static_cast<double>(f) / t.rate)) > 0.05) testing::RemoveSamples(t, 5, f, f);
  std::vector<std::size_t> still = FindAuxiliaryMarkers(t, 6, 30.0)[5];  // the cluster, seen only where still
  std::sort(still.begin(), still.end());
  // The rigid cluster is steady as seen from the still frames (the swing would have ruled it out), and so is every
  // marker whose distance SD over those frames is below d_thr (the 10 mm wobbler, here).
  std::vector<std::size_t> steady;
  for (std::size_t j = 0; j < 5; ++j)
    if (DistanceSd(t, 5, j) < 30.0) steady.push_back(j);
  const std::vector<std::size_t> cluster{0, 1, 2, 3};
  EXPECT_TRUE(std::includes(steady.begin(), steady.end(), cluster.begin(), cluster.end()));
  EXPECT_EQ(still, steady);
  EXPECT_TRUE(FindAuxiliaryMarkers(ClusterWithLooseMarkers(), 6, 30.0)[5].empty());
}

TEST(AuxiliaryMarkers, ThresholdIsInTheSourcesUnits) {
  Trial t = ClusterWithLooseMarkers();
  ConvertUnits(t, Units::kMetres);
  auto sorted = [](std::vector<std::size_t> v) { std::sort(v.begin(), v.end()); return v; };
  EXPECT_EQ(sorted(FindAuxiliaryMarkers(t, 6, 0.030)[1]), (std::vector<std::size_t>{0, 2, 3, 4}));
  EXPECT_EQ(sorted(FindAuxiliaryMarkers(t, 6, 0.005)[1]), (std::vector<std::size_t>{0, 2, 3}));  // 7 mm > 5 mm
}

}  // namespace
}  // namespace gapfill::gomes
