// rigid: Kabsch fit of the steadiest donors from the nearest complete frame on each side (Nexus Rigid Body Fill).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

FillOptions Rigid(int donors = 3) {
  FillOptions o;
  o.method = "rigid";
  o.rigid_donors = donors;
  return o;
}

TEST(RigidFill, FillsAMarkerOfARigidClusterWithinATenthOfAMillimetre) {
  Trial t = testing::RigidClusterTrial(400, 6);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 100, 219);  // 1.2 s while the cluster turns by about 60°
  testing::RemoveSamples(t, 3, 300, 339);
  testing::RemoveSamples(t, 4, 180, 189);  // inside marker 0's gap: M5 is no donor there, the others are
  const FillResult r = Fill(t, Rigid());
  for (const auto& g : r.report.gaps) EXPECT_EQ(g.status, GapStatus::kFilled) << g.reason;
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 100, 219), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 3, 300, 339), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 4, 180, 189), 0.1);
}

TEST(RigidFill, FillsStartAndEndGapsFromTheOneSideThatExists) {
  Trial t = testing::RigidClusterTrial(300, 5);
  const Trial truth = t;
  testing::RemoveSamples(t, 1, 0, 49);
  testing::RemoveSamples(t, 2, 250, 299);
  const FillResult r = Fill(t, Rigid());
  ASSERT_EQ(r.report.gaps.size(), 2u);
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled);
  EXPECT_EQ(r.report.gaps[1].status, GapStatus::kFilled);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 1, 0, 49), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 2, 250, 299), 0.1);
}

TEST(RigidFill, PrefersRigidlyLinkedDonorsOverAMarkerThatMovesOnItsOwn) {
  Trial t = testing::RigidClusterTrial(300, 5);
  const Trial truth = t;
  for (std::size_t f = 0; f < t.frames; ++f) t.at(f, 4)[2] += 80.0 * std::sin(0.07 * f);  // M5 slides in z
  testing::RemoveSamples(t, 0, 120, 179);
  const FillResult r = Fill(t, Rigid());
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 120, 179), 0.1);
}

TEST(RigidFill, NeedsRigidDonorsMarkersPresentThroughoutTheGap) {
  Trial t = testing::RigidClusterTrial(200, 5);
  testing::RemoveSamples(t, 0, 50, 99);
  testing::RemoveSamples(t, 1, 60, 60);
  testing::RemoveSamples(t, 2, 70, 70);
  FillResult r = Fill(t, Rigid());
  EXPECT_EQ(r.report.gaps[0].reason, "rigid-body fill needs 3 donor markers present throughout the gap; found 2");
  Trial whole = testing::RigidClusterTrial(200, 5);
  testing::RemoveSamples(whole, 0, 50, 99);
  r = Fill(whole, Rigid(5));
  EXPECT_EQ(r.report.gaps[0].reason, "rigid-body fill needs 5 donor markers present throughout the gap; found 4");
  r = Fill(whole, Rigid(4));
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled);
}

TEST(RigidFill, RefusesDonorsOnALine) {
  Trial t = testing::RigidClusterTrial(200, 4);
  for (std::size_t f = 0; f < t.frames; ++f)  // M3 becomes the midpoint of M2 and M4: still rigid, now collinear
    for (int k = 0; k < 3; ++k) t.at(f, 2)[k] = 0.5 * (t.at(f, 1)[k] + t.at(f, 3)[k]);
  testing::RemoveSamples(t, 0, 50, 59);
  const FillResult r = Fill(t, Rigid());
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kNotFilled);
  EXPECT_EQ(r.report.gaps[0].reason,
            "the donor markers lie on a line, which leaves the rotation about it undetermined");
}

TEST(RigidFill, ReportsWhenNoFrameHasTheMarkerAndAllDonors) {
  Trial t = testing::RigidClusterTrial(100, 4);
  testing::RemoveSamples(t, 0, 40, 59);
  testing::RemoveSamples(t, 1, 2, 39);   // M2 is present only on frames 0, 1 and 40..59 ...
  testing::RemoveSamples(t, 1, 60, 99);
  testing::RemoveSamples(t, 2, 0, 1);    // ... and M3 is missing on frames 0 and 1
  const FillResult r = Fill(t, Rigid());
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kNotFilled);
  EXPECT_EQ(r.report.gaps[0].reason, "no frame where the marker and its 3 donors are all present");
}

// The rigid model checked on the marker's own samples (σ_lag) and on the donors' shape in each gap frame (σ_fit).
TEST(RigidFill, EstimatesItsErrorFromHowWellTheRigidModelHoldsWhereTheMarkerIsMeasured) {
  Trial rigid = testing::RigidClusterTrial(300, 5);
  testing::RemoveSamples(rigid, 0, 220, 299);
  const FillResult exact = Fill(rigid, Rigid());
  const std::vector<double>& tiny = exact.report.gaps[0].sigma_mm;
  ASSERT_EQ(tiny.size(), 80u);
  for (double s : tiny) EXPECT_LT(s, 0.1);  // a rigid cluster: the model holds to rounding
  // The anchor need not be next to the gap: with the other markers missing on frames 218-219 it is frame 217,
  // three frames before the gap, and the lags reach 82 frames over its 80.
  for (std::size_t m = 1; m < 5; ++m) testing::RemoveSamples(rigid, m, 218, 219);
  const FillResult farther = Fill(rigid, Rigid());
  for (const GapReport& g : farther.report.gaps) {
    if (g.gap.marker != 0) continue;
    ASSERT_EQ(g.sigma_mm.size(), 80u);
    for (double s : g.sigma_mm) EXPECT_LT(s, 0.1);
  }

  // M1 slides 120 mm to and fro against the other four (a marker on another segment than its donors), passing
  // its place in the cluster at frame 219, the gap's anchor, as fast one way as the other: carried rigidly from
  // there it drifts off over the 0.8 s gap at the trial's end by what it drifted over the same lags before 219.
  Trial sliding = testing::RigidClusterTrial(300, 5);
  const Eigen::Vector3d along = Eigen::Vector3d(1.0, -0.5, 0.3).normalized();
  for (std::size_t f = 0; f < sliding.frames; ++f) {
    const double slide = 120.0 * std::sin(2.0 * M_PI * 0.4 * (static_cast<double>(f) - 219.0) / 100.0);
    for (int k = 0; k < 3; ++k) sliding.at(f, 0)[k] += slide * along[k];
  }
  // What rigid itself says, before the guard leaves the samples whose σ puts them as far off as a sample outside
  // the measured volume (with every partner of M1 sliding, none checks it closely).
  const Trial truth = sliding;
  testing::RemoveSamples(sliding, 0, 220, 299);
  const std::vector<double> sigma = testing::RunMethodAlone(Rigid(), sliding)[0];
  ASSERT_EQ(sigma.size(), 80u);
  std::size_t within = 0;
  for (std::size_t f = 220; f <= 299; ++f) {
    const double e = testing::MaxErrorMm(truth, sliding, 0, f, f);
    within += e <= 2.0 * sigma[f - 220];
  }
  EXPECT_GE(within, 76u) << "of 80 samples within 2σ of the truth";
  EXPECT_GT(sigma.back(), 3.0 * sigma.front()) << "σ grows with the time from the anchor";
  EXPECT_GT(sigma.back(), 20.0);
}

TEST(RigidFill, ItsErrorGrowsWhereTheDonorsTurnFartherThanOnAnyFrameChecked) {
  // The body keeps still (0.3 mm of measurement jitter) while M1 is measured, frames 0-219; while it is missing,
  // 220-299, the cluster turns and M1, on another segment, follows its donors' centroid without turning. On the
  // frames checked the rigid model misses by the jitter alone: said of the gap, that would claim a fraction of a
  // millimetre where the fill swings M1 about its donors by up to 100 mm. The donors turned farther than on any
  // frame checked, so the model has not been checked that far, and σ grows with the swing.
  const Trial moving = testing::RigidClusterTrial(300, 5);
  Trial t = moving;
  auto centroid = [&](std::size_t f) {  // of the donors, M2-M5
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t m = 1; m < 5; ++m)
      c += Eigen::Vector3d(moving.at(f, m)[0], moving.at(f, m)[1], moving.at(f, m)[2]);
    return Eigen::Vector3d(c / 4.0);
  };
  const Eigen::Vector3d arm = Eigen::Vector3d(moving.at(219, 0)[0], moving.at(219, 0)[1], moving.at(219, 0)[2]) -
                              centroid(219);
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t m = 0; m < t.markers(); ++m) {
      const std::size_t from = std::max<std::size_t>(f, 219);  // still until frame 219, then as the cluster moves
      for (int k = 0; k < 3; ++k) {
        t.at(f, m)[k] = moving.at(from, m)[k];
        if (f < 219) t.at(f, m)[k] += 0.3 * std::sin(1.7 * static_cast<double>(f) + 2.3 * static_cast<double>(m + k));
      }
      if (m == 0 && f > 219)
        for (int k = 0; k < 3; ++k) t.at(f, 0)[k] = centroid(f)[k] + arm[k];
    }
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 220, 299);
  const std::vector<double> sigma = testing::RunMethodAlone(Rigid(), t)[0];  // rigid's own account, unguarded
  ASSERT_EQ(sigma.size(), 80u);
  std::size_t filled = 0, within = 0;
  double worst = 0.0;
  for (std::size_t f = 220; f <= 299; ++f) {
    if (t.state_at(f, 0) != SampleState::kFilled) continue;
    const double e = testing::MaxErrorMm(truth, t, 0, f, f);
    ++filled;
    within += e <= 2.0 * sigma[f - 220];
    worst = std::max(worst, e);
  }
  EXPECT_EQ(filled, 80u);  // unguarded, rigid fills every frame
  EXPECT_GE(within, filled - filled / 20) << "of " << filled << " samples within 2σ of the truth";
  EXPECT_GT(worst, 50.0);  // the fill is far off, and σ says so
}

TEST(RigidFill, ItsErrorStaysNearTheLargestMissAtAShorterLag) {
  // While measured, M1 swings 150 mm out of its place among its donors and back, 5-35 frames before the gap's
  // anchor (frame 199); while missing, 200-299, it swings out 120 mm and stays there. From a lag of 71 frames on,
  // the lags σ_lag averages over ([L/2, L]) see M1 back in its place, so the model looks exact there: said of the
  // gap's later frames, that would claim a fraction of a millimetre where the fill is 120 mm off. That the marker
  // came back by some lag where it was measured says nothing of the gap's frames at that lag, so σ_lag stays at
  // least 1/√3 of its largest value at a shorter lag (the RMS of a miss anywhere between none and that one).
  Trial t = testing::RigidClusterTrial(300, 5);
  const Eigen::Vector3d along = Eigen::Vector3d(0.3, 1.0, -0.4).normalized();
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double lag = std::abs(static_cast<double>(f) - 199.0), u = std::clamp((lag - 5.0) / 30.0, 0.0, 1.0);
    const double out_and_back = std::sin(M_PI * u), out = std::sin(M_PI * u / 2.0);
    const double swing = f < 199 ? 150.0 * out_and_back * out_and_back : 120.0 * out * out;
    for (int k = 0; k < 3; ++k) t.at(f, 0)[k] += swing * along[k];
  }
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 200, 299);
  const std::vector<double> sigma = testing::RunMethodAlone(Rigid(), t)[0];  // rigid's own account, unguarded
  ASSERT_EQ(sigma.size(), 100u);
  std::size_t within = 0;
  for (std::size_t f = 200; f <= 299; ++f) within += testing::MaxErrorMm(truth, t, 0, f, f) <= 2.0 * sigma[f - 200];
  EXPECT_GE(within, 95u) << "of 100 samples within 2σ of the truth";
  EXPECT_GT(testing::MaxErrorMm(truth, t, 0, 270, 299), 110.0);  // the fill is far off, and σ says so
}

}  // namespace
}  // namespace gapfill
