// pca: low-rank reconstruction from marker intercorrelations (Gløersen & Federolf 2016, strategy R2).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "portable_random.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

FillOptions Pca() {
  FillOptions o;
  o.method = "pca";
  return o;
}

// On exactly low-rank data the published reconstruction is not exact: projecting onto the full-data components
// shrinks the marker's deviation from its training mean by the marker's own share of those components (its columns
// carry weight 0.02 against ~0.6 for neighbours). Measured here: 0.002-0.04 mm; the tolerance is 0.1 mm.
TEST(PcaFill, ReconstructsGapsOfALowRankTrial) {
  Trial t = testing::LowRankTrial(500, 12, 3);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 100, 199);  // 1 s
  testing::RemoveSamples(t, 5, 150, 179);  // overlaps marker 0's gap: each is rebuilt without the other
  testing::RemoveSamples(t, 9, 300, 359);
  const FillResult r = Fill(t, Pca());
  for (const auto& g : r.report.gaps) EXPECT_EQ(g.status, GapStatus::kFilled) << g.reason;
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 100, 199), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 5, 150, 179), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 9, 300, 359), 0.1);
}

TEST(PcaFill, ReconstructsARigidClusterWhosePostureSpaceIsLowRank) {
  // p_m(f) = c(f) + R(f)·b_m: after the centroid is removed, every frame is a linear image of R(f)'s 9 entries.
  Trial t = testing::RigidClusterTrial(400, 8);
  const Trial truth = t;
  testing::RemoveSamples(t, 2, 100, 179);
  const FillResult r = Fill(t, Pca());
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 2, 100, 179), 0.1);
}

TEST(PcaFill, FillsStartAndEndGaps) {
  Trial t = testing::LowRankTrial(400, 10, 3);
  const Trial truth = t;
  testing::RemoveSamples(t, 1, 0, 39);
  testing::RemoveSamples(t, 4, 360, 399);
  const FillResult r = Fill(t, Pca());
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 1, 0, 39), 0.1);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 4, 360, 399), 0.1);
}

TEST(PcaFill, NeedsTenCompleteFrames) {
  Trial t = testing::LowRankTrial(15, 6, 2);
  testing::RemoveSamples(t, 0, 3, 10);
  const FillResult r = Fill(t, Pca());
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kNotFilled);
  EXPECT_EQ(r.report.gaps[0].reason,
            "pca needs at least 10 frames where the marker and its neighbours are all present (found 7)");
}

TEST(PcaFill, NeedsOtherMarkersPresentWhileTheMarkerIsMissing) {
  // The only other marker is measured while CURVE is missing (so these are no whole-body drop-out, which Fill()
  // would interpolate), but it is distal and has a gap of its own, so pca leaves it out.
  const Trial curve = testing::SmoothCurveTrial(100);
  Trial t = MakeEmptyTrial({"CURVE", "FAR"}, curve.frames, curve.rate, curve.units);
  for (std::size_t f = 0; f < t.frames; ++f)
    for (int k = 0; k < 3; ++k) {
      t.at(f, 0)[k] = curve.at(f, 0)[k];
      t.at(f, 1)[k] = curve.at(f, 0)[k] + 3000.0;
      t.state[t.sample(f, 0)] = t.state[t.sample(f, 1)] = SampleState::kMeasured;
    }
  testing::RemoveSamples(t, 0, 20, 29);
  testing::RemoveSamples(t, 1, 60, 62);
  const FillResult r = Fill(t, Pca());
  EXPECT_EQ(r.report.gaps[0].reason, "pca needs other markers present while this one is missing");
}

// An ill-conditioned case: one neighbour holds still against the others (its body-frame coordinates vary by 1e-7 mm)
// on every training frame, the marker's own motion is correlated with that wobble, and the neighbour moves 40 mm
// while the marker is missing. Normalising by that SD made every score of
// the gap enormous and the fill exploded (10^14 mm and more); now that coordinate's SD is floored at ε and a
// reconstruction outside what the training frames span is refused.
TEST(PcaFill, StaysBoundedWhenANeighbourHeldStillInTrainingAndMovesInTheGap) {
  Trial t = testing::LowRankTrial(300, 8, 3);
  const std::size_t still = 7, target = 0;
  testing::PortableRandom rng(3);
  for (std::size_t f = 0; f < t.frames; ++f) {
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (std::size_t m = 1; m < still; ++m) others += Eigen::Map<const Eigen::Vector3d>(t.at(f, m));
    others /= static_cast<double>(still - 1);
    const double jump = f >= 120 && f <= 159 ? 40.0 : 0.0;
    const Eigen::Vector3d wobble = 1e-7 * rng.UniformPoint(-1.0, 1.0);
    const Eigen::Vector3d p = others + Eigen::Vector3d(100.0 + jump, 50.0, 20.0) + wobble;
    for (int k = 0; k < 3; ++k) {
      t.at(f, still)[k] = p[k];
      t.at(f, target)[k] += 1e6 * wobble[k];  // the marker follows the neighbour's 0.1 µm wobble, scaled to 0.1 mm
    }
  }
  testing::RemoveSamples(t, target, 120, 159);
  const Trial input = t;
  testing::RunMethodAlone(Pca(), t);
  double worst = 0.0, reach = 0.0;
  for (std::size_t f = 0; f < input.frames; ++f)
    for (std::size_t m = 0; m < input.markers(); ++m)
      if (input.present(f, m)) reach = std::max(reach, Eigen::Map<const Eigen::Vector3d>(input.at(f, m)).norm());
  for (std::size_t f = 120; f <= 159; ++f)
    if (t.state_at(f, target) == SampleState::kFilled)
      worst = std::max(worst, Eigen::Map<const Eigen::Vector3d>(t.at(f, target)).norm());
  EXPECT_TRUE(std::isfinite(worst));
  EXPECT_LT(worst, 2.0 * reach) << "the reconstruction left the trial's extent";
}

// L1 of a low-rank trial wandering `amplitude` mm about its place, faster than and unrelated to the trial's three
// components, and missing for 0.6 s with every other marker measured.
Trial WanderingMarker(double amplitude) {
  Trial t = testing::LowRankTrial(400, 10, 3);
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double x = static_cast<double>(f);
    const Eigen::Vector3d wander(std::sin(0.173 * x), std::cos(0.311 * x), std::sin(0.097 * x + 1.0));
    for (int k = 0; k < 3; ++k) t.at(f, 0)[k] += amplitude * wander[k];
  }
  testing::RemoveSamples(t, 0, 200, 259);
  return t;
}

TEST(PcaFill, LeavesFramesWhereItsOwnSigmaPutsThreeSigmaBeyondTheVolumesMarginThoughEveryNeighbourIsMeasured) {
  // L1 wanders 120 mm about its place, faster than and unrelated to the trial's three components: no posture of
  // the neighbours says where it is, pca misses it on its training frames by about that much, and its σ says so.
  // Every other marker is measured in the gap, so the guard's rule 6 (σ) would not apply; pca leaves the frames
  // itself, as it would leave a sample outside the volume.
  const Trial t = WanderingMarker(120.0);
  const double limit_mm = 0.05 * testing::MeasuredDiagonalMm(t);
  ASSERT_LT(limit_mm, 60.0);  // the wander's RMS (about 120 mm) is beyond it
  const FillResult r = Fill(t, Pca());
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.filled_samples, 0u);
  EXPECT_EQ(g.status, GapStatus::kNotFilled);
  EXPECT_NE(g.reason.find("pca: its own σ here"), std::string::npos) << g.reason;
  EXPECT_NE(g.reason.find("puts 3σ beyond 10 % of the measured volume's diagonal"), std::string::npos) << g.reason;
  // Without the wander pca reconstructs the same gap, with a σ well inside the bound.
  const FillResult q = Fill(WanderingMarker(0.0), Pca());
  EXPECT_EQ(q.report.gaps[0].status, GapStatus::kFilled) << q.report.gaps[0].reason;
}

TEST(PcaFill, LeavesFramesWhereThreeSigmaExceedTheVolumesMarginThoughTwoSigmaStayWithinIt) {
  // pca's refusal asks 3σ, not 2σ, to stay within the margin: on the paper's knock-outs its samples in between
  // were far off (docs/algorithm.md, "pca", step 7). A wander of 25 mm gives a σ of about 31 mm against a margin
  // of about 71 mm (10 % of the diagonal): 2σ within it, 3σ beyond.
  const Trial wide = WanderingMarker(25.0);
  const double margin_mm = 0.1 * testing::MeasuredDiagonalMm(wide);
  const FillResult r = Fill(wide, Pca());
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.filled_samples, 0u);
  EXPECT_NE(g.reason.find("puts 3σ beyond 10 % of the measured volume's diagonal"), std::string::npos) << g.reason;
  // A wander of 15 mm (σ about 18 mm, 3σ within the margin) is written. Its σ, which pca's miss on the training
  // frames makes proportional to the wander, puts the wider wander's 2σ within the margin and 3σ beyond it.
  const Trial narrow = WanderingMarker(15.0);
  const FillResult q = Fill(narrow, Pca());
  const GapReport& h = q.report.gaps[0];
  EXPECT_GT(h.filled_samples, 50u) << h.reason;
  for (double sigma : h.sigma_mm)
    if (std::isfinite(sigma)) {
      EXPECT_LE(3.0 * sigma, margin_mm);
      const double wide_sigma = sigma * 25.0 / 15.0;
      EXPECT_LE(2.0 * wide_sigma, margin_mm);
      EXPECT_GT(3.0 * wide_sigma, margin_mm);
    }
}

// Four markers moving independently and smoothly while the group travels 0.5 m/s along each axis; the first is
// missing for 0.6 s, and `shift` moves the whole trial by that much along each axis.
Trial FourIndependentMarkers(double shift) {
  Trial t = MakeEmptyTrial({"T", "A", "B", "C"}, 600, 100.0, Units::kMillimetres);
  const double place[4][3] = {{0, 0, 1000}, {150, 20, 1000}, {-40, 160, 1050}, {30, -120, 900}};
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double s = static_cast<double>(f) / 100.0;
    for (std::size_t m = 0; m < 4; ++m) {
      const double k_m = static_cast<double>(m);
      for (int k = 0; k < 3; ++k)
        t.at(f, m)[k] = place[m][k] + 40.0 * std::sin(0.7 * s * (1 + k_m) + 1.3 * k + k_m) +
                        25.0 * std::cos(1.9 * s * (k + 1) + 0.4 * k_m) + shift + 500.0 * s;
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  testing::RemoveSamples(t, 0, 250, 309);
  return t;
}

TEST(PcaFill, ItsSigmaDoesNotFollowTheLastBitsOfTheArithmetic) {
  // Three neighbours: their offsets from their centroid have six degrees of freedom, which the kept components
  // span, so every posture lies in the N₀ subspace and its distance from it is rounding. The same trial anywhere
  // in the room must get the same σ and the same samples (it did not when that rounding scaled σ: up to 2.2 times
  // σ_train at one place, none at another).
  const FillResult a = Fill(FourIndependentMarkers(0.0), Pca());
  const GapReport& ga = a.report.gaps[0];
  ASSERT_EQ(ga.sigma_mm.size(), 60u);
  ASSERT_GT(ga.filled_samples, 40u);
  for (double shift : {1234.567, -3000.1}) {
    const FillResult b = Fill(FourIndependentMarkers(shift), Pca());
    const GapReport& gb = b.report.gaps[0];
    ASSERT_EQ(gb.sigma_mm.size(), 60u);
    EXPECT_EQ(gb.filled_samples, ga.filled_samples) << shift;
    for (std::size_t k = 0; k < 60; ++k) {
      const std::size_t f = 250 + k;
      EXPECT_EQ(b.trial.state_at(f, 0), a.trial.state_at(f, 0)) << "shift " << shift << ", frame " << f;
      if (std::isnan(ga.sigma_mm[k])) {
        EXPECT_TRUE(std::isnan(gb.sigma_mm[k])) << "shift " << shift << ", frame " << f;
        continue;
      }
      EXPECT_NEAR(gb.sigma_mm[k], ga.sigma_mm[k], 1e-6 * ga.sigma_mm[k]) << "shift " << shift << ", frame " << f;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(b.trial.at(f, 0)[c] - shift, a.trial.at(f, 0)[c], 1e-6) << "shift " << shift << ", frame " << f;
    }
  }
}

// A hinge: A, B and C hold a triangle that breathes by a few millimetres; D slides along the triangle's x axis by
// s(f), 10 mm either way on every frame but frames 600-659, where it slides out to 150 mm; T rides on D and
// rises by s²/3000 mm as it slides (a joint's arc, which a linear map of the posture can only follow to first
// order). With `gapped`, T is missing on frames 200-259, where s stays in its usual range, and on frames 600-659.
Trial Hinge(bool gapped) {
  Trial t = MakeEmptyTrial({"T", "A", "B", "C", "D"}, 800, 100.0, Units::kMillimetres);
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double x = static_cast<double>(f);
    const double out = f >= 600 && f < 660 ? std::sin(3.14159265358979 * (x - 599.0) / 61.0) : 0.0;
    const double s = 10.0 * std::sin(0.8 * x) * (1.0 - out) + 150.0 * out;
    const Eigen::Vector3d origin(0.5 * x, 0.0, 1000.0);
    const Eigen::Vector3d a = origin + Eigen::Vector3d(3.0 * std::sin(0.13 * x), 0.0, 0.0);
    const Eigen::Vector3d b = origin + Eigen::Vector3d(0.0, 120.0 + 2.0 * std::cos(0.17 * x), 0.0);
    const Eigen::Vector3d c = origin + Eigen::Vector3d(0.0, 0.0, 90.0 + 2.5 * std::sin(0.29 * x + 1.0));
    const Eigen::Vector3d d = origin + Eigen::Vector3d(150.0 + s, 40.0, 0.0);
    const Eigen::Vector3d target = d + Eigen::Vector3d(0.0, 0.0, 60.0 + s * s / 3000.0) +
                                   0.3 * Eigen::Vector3d(std::sin(0.71 * x), std::cos(0.53 * x), std::sin(0.37 * x));
    const Eigen::Vector3d p[5] = {target, a, b, c, d};
    for (std::size_t m = 0; m < 5; ++m) {
      for (int k = 0; k < 3; ++k) t.at(f, m)[k] = p[m][k];
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  }
  if (gapped) {
    testing::RemoveSamples(t, 0, 200, 259);
    testing::RemoveSamples(t, 0, 600, 659);
  }
  return t;
}

TEST(PcaFill, ItsSigmaGrowsWhereTheNeighboursPostureLiesFarAlongWhatTheTrainingFramesSpan) {
  // Sliding D out to 150 mm keeps the neighbours' posture in the direction the training frames moved it (so its
  // distance off the N₀ subspace stays what theirs was), fifteen times as far. The reconstruction follows T's arc
  // to first order and misses it by several millimetres there, against a fraction of a millimetre on the training
  // frames; pca's σ must say so as far out as the posture goes (the miss grows with the square of the slide, σ in
  // proportion to it, so within 3σ rather than 2σ at the far end), and stay σ_train where the posture is a usual one.
  // The method is run without Fill()'s guard: the partners' distances would catch this hinge, but not a knee whose
  // partners are all hidden, where only this σ stands between pca and a sample hundreds of millimetres off.
  Trial t = Hinge(true);
  const Trial truth = Hinge(false);
  const std::vector<std::vector<double>> sigmas = testing::RunMethodAlone(Pca(), t);
  ASSERT_EQ(sigmas.size(), 2u);
  double usual_sigma = 0.0, usual_error = 0.0;
  for (std::size_t k = 0; k < 60; ++k) {
    ASSERT_EQ(t.state_at(200 + k, 0), SampleState::kFilled) << "frame " << 200 + k;
    usual_sigma = std::max(usual_sigma, sigmas[0][k]);
    usual_error = std::max(usual_error, (Eigen::Map<const Eigen::Vector3d>(t.at(200 + k, 0)) -
                                         Eigen::Map<const Eigen::Vector3d>(truth.at(200 + k, 0)))
                                            .norm());
  }
  EXPECT_LT(usual_error, 2.0) << "a usual posture is reconstructed";
  EXPECT_LT(usual_sigma, 1.0) << "a usual posture keeps σ_train, a fraction of a millimetre here";
  std::size_t written = 0;
  double worst_error = 0.0, worst_sigma = 0.0;
  for (std::size_t k = 0; k < 60; ++k) {
    const std::size_t f = 600 + k;
    if (t.state_at(f, 0) != SampleState::kFilled) continue;
    ++written;
    const double error = (Eigen::Map<const Eigen::Vector3d>(t.at(f, 0)) -
                          Eigen::Map<const Eigen::Vector3d>(truth.at(f, 0)))
                             .norm();
    worst_error = std::max(worst_error, error);
    worst_sigma = std::max(worst_sigma, sigmas[1][k]);
    EXPECT_LE(error, 3.0 * sigmas[1][k] + usual_error) << "frame " << f << ": σ " << sigmas[1][k];
  }
  ASSERT_EQ(written, 60u);
  EXPECT_GT(worst_error, 4.0) << "the arc should defeat the linear map here";
  EXPECT_GT(worst_sigma, 5.0 * usual_sigma) << "usual σ " << usual_sigma;
}

TEST(PcaFill, WorksInMetresAsInMillimetres) {
  Trial mm = testing::LowRankTrial(300, 8, 3);
  testing::RemoveSamples(mm, 3, 100, 149);
  Trial m = mm;
  ConvertUnits(m, Units::kMetres);
  const FillResult a = Fill(mm, Pca()), b = Fill(m, Pca());
  for (std::size_t f = 100; f <= 149; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.trial.at(f, 3)[k], 1000.0 * b.trial.at(f, 3)[k], 1e-6);
}

}  // namespace
}  // namespace gapfill
