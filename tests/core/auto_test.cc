// auto: per gap, the candidate with the lowest error on knock-outs of the same shape inside the trial.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <Eigen/Dense>

#include "body_trial.h"
#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "same_fill.h"
#include "synthetic.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

// gomes2021 is left out so that these tests do not depend on it; the default list includes it.
FillOptions Auto(std::string candidates = "linear,spline,pattern,rigid,pca") {
  FillOptions o;
  o.method = "auto";
  o.auto_methods = std::move(candidates);
  return o;
}

TEST(AutoFill, ChoosesRigidOnARigidClusterAndReportsItsExpectedError) {
  Trial t = testing::RigidClusterTrial(400, 6);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 150, 209);
  const FillResult r = Fill(t, Auto());
  ASSERT_EQ(r.report.gaps.size(), 1u);
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.status, GapStatus::kFilled);
  EXPECT_EQ(g.method, "rigid");  // exact up to rounding; pca errs by ~0.002 mm, the others by millimetres
  EXPECT_LT(g.estimated_error_mm, 1e-6);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 150, 209), 0.1);
  EXPECT_EQ(r.report.method, "auto");
}

TEST(AutoFill, ChoosesSplineForALoneMarkerOnASmoothCurve) {
  Trial t = testing::SmoothCurveBesideStillMarker(400);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 200, 229);
  const FillResult r = Fill(t, Auto());
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.method, "spline");  // pattern, rigid and pca have no other marker; linear errs by millimetres
  EXPECT_LT(g.estimated_error_mm, 0.05);
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 200, 229), 0.05);
}

TEST(AutoFill, TestsEdgeGapsAsEdgeGaps) {
  Trial t = testing::RigidClusterTrial(300, 5);
  const Trial truth = t;
  testing::RemoveSamples(t, 2, 0, 39);
  const FillResult r = Fill(t, Auto());
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.status, GapStatus::kFilled);
  EXPECT_TRUE(g.method == "rigid" || g.method == "pca") << g.method;  // the only candidates that fill edges
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 2, 0, 39), 0.1);
}

TEST(AutoFill, WritesALoneCandidatesSampleOnlyWhereSomethingVouchesForIt) {
  // An edge gap of 0.8 s in a rigid cluster: rigid and pca both fill it exactly, so each corroborates the other.
  Trial t = testing::RigidClusterTrial(300, 5);
  const Trial truth = t;
  testing::RemoveSamples(t, 2, 0, 79);
  const FillResult both = Fill(t, Auto("rigid,pca"));
  EXPECT_EQ(both.report.gaps[0].status, GapStatus::kFilled);
  EXPECT_LT(testing::MaxErrorMm(truth, both.trial, 2, 0, 79), 0.1);
  // pca alone: nothing corroborates it, but its own σ (a fraction of a millimetre on a rigid cluster) vouches.
  const FillResult pca = Fill(t, Auto("pca"));
  EXPECT_EQ(pca.report.gaps[0].status, GapStatus::kFilled) << pca.report.gaps[0].reason;
  // rigid alone: its own σ, checked on the cluster's measured frames, is a fraction of a millimetre there.
  const FillResult vouched = Fill(t, Auto("rigid"));
  EXPECT_EQ(vouched.report.gaps[0].status, GapStatus::kFilled) << vouched.report.gaps[0].reason;
  EXPECT_LT(testing::MaxErrorMm(truth, vouched.trial, 2, 0, 79), 0.1);
}

TEST(AutoFill, ALoneCandidateWithoutASigmaIsWrittenOnlyWithinTheHorizonOfTheMarkersOwnSamples) {
  // CURVE is measured in stretches of 39 frames, so linear's self-check has no stretch as long as the 81-frame gap
  // and it estimates no error there; alone, it is written only within partnerless_horizon_s (0.2 s, 20 frames).
  Trial t = testing::SmoothCurveBesideStillMarker(400);
  for (std::size_t f = 20; f < t.frames; f += 40) testing::RemoveSamples(t, 0, f, f);
  testing::RemoveSamples(t, 0, 181, 259);  // with the holes at 180 and 260: frames 180-260 missing
  const FillResult r = Fill(t, Auto("linear"));
  const GapReport* g = nullptr;
  for (const GapReport& x : r.report.gaps)
    if (x.gap.first == 180) g = &x;
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->gap.last, 260u);
  for (std::size_t f = 180; f <= 260; ++f) {
    const bool near = f < 200 || f > 240;
    EXPECT_EQ(r.trial.state_at(f, 0) == SampleState::kFilled, near) << "frame " << f;
  }
  EXPECT_NE(g->reason.find("frames 200-240: only linear filled it and nothing corroborates that"), std::string::npos)
      << g->reason;
}

// A rigid cluster of five markers whose first, M1, slides `amplitude_mm` to and fro at `hz` against the other four
// (a marker on another segment than its donors), passing its place in the cluster at frame 219.
Trial SlidingCluster(std::size_t frames, double amplitude_mm = 120.0, double hz = 0.2) {
  Trial t = testing::RigidClusterTrial(frames, 5);
  const Eigen::Vector3d along = Eigen::Vector3d(1.0, -0.5, 0.3).normalized();
  for (std::size_t f = 0; f < t.frames; ++f) {
    const double slide = amplitude_mm * std::sin(2.0 * M_PI * hz * (static_cast<double>(f) - 219.0) / 100.0);
    for (int k = 0; k < 3; ++k) t.at(f, 0)[k] += slide * along[k];
  }
  return t;
}

// SlidingCluster with a sixth marker, M6, sliding with M1 20 mm from it: one partner whose distance to M1 never
// varies, so that the guard checks M1 closely however far it slides against the other four.
Trial SlidingClusterWithCompanion(std::size_t frames) {
  const Trial five = SlidingCluster(frames);
  Trial t = testing::RigidClusterTrial(frames, 6);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < 5; ++m)
      for (int k = 0; k < 3; ++k) t.at(f, m)[k] = five.at(f, m)[k];
    for (int k = 0; k < 3; ++k) t.at(f, 5)[k] = five.at(f, 0)[k] + (k == 0 ? 20.0 : 0.0);
  }
  return t;
}

// What `method` alone says of its error over the first gap of `t` (GapReport::sigma_mm).
std::vector<double> OwnSigma(const Trial& t, const char* method) {
  FillOptions o;
  o.method = method;
  return Fill(t, o).report.gaps[0].sigma_mm;
}

// The frames of the first gap of `t` where rigid's and gomes2021_rigid's own σ both put 2σ beyond 10 % of the
// measured volume's diagonal.
std::vector<bool> BothUnsure(const Trial& t) {
  const double limit_mm = 0.05 * testing::MeasuredDiagonalMm(t);
  const std::vector<double> a = OwnSigma(t, "rigid"), b = OwnSigma(t, "gomes2021_rigid");
  EXPECT_EQ(a.size(), b.size());
  std::vector<bool> out(std::min(a.size(), b.size()));
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = a[k] > limit_mm && b[k] > limit_mm;
  return out;
}

TEST(AutoFill, ALoneCandidatesOwnSigmaVouchesOnlyWhileTwoSigmaStaysWithinAgreementsReach) {
  // rigid's σ for M1's gap at the trial's end grows with the time from the anchor, past the bound (2σ within
  // 100 mm, the most two candidates may lie apart and agree, or within 10 % of the measured volume's diagonal if
  // that is less) some way beyond the horizon.
  Trial t = SlidingCluster(300);
  testing::RemoveSamples(t, 0, 220, 299);
  // 2σ within 100 mm, and within the margin of 10 % of the measured volume's diagonal.
  const double limit_mm = std::min(0.05 * testing::MeasuredDiagonalMm(t), 50.0);
  const std::vector<double> sigma = OwnSigma(t, "rigid");
  ASSERT_EQ(sigma.size(), 80u);
  const FillResult r = Fill(t, Auto("rigid"));
  const GapReport& g = r.report.gaps[0];
  std::size_t left = 0, vouched = 0;
  for (std::size_t f = 220; f <= 299; ++f) {
    const bool near = f < 240;  // within partnerless_horizon_s (0.2 s) of the marker's own samples
    const bool written = r.trial.state_at(f, 0) == SampleState::kFilled;
    EXPECT_EQ(written, near || sigma[f - 220] <= limit_mm) << "frame " << f << ", σ " << sigma[f - 220];
    left += !written;
    vouched += written && !near;
  }
  EXPECT_GT(vouched, 5u);
  EXPECT_GT(left, 10u);
  // Here 10 % of the measured volume's diagonal is the tighter bound: past it rigid's σ says it may be as far off
  // as a sample outside the volume.
  EXPECT_NE(g.reason.find("only rigid filled it, and its own σ there puts 2σ beyond 10 % of the measured volume's "
                          "diagonal"),
            std::string::npos)
      << g.reason;
}

TEST(AutoFill, AtTheTrialsEndTheMarkersOwnSamplesDoNotVouchForALoneCandidate) {
  // M1 slides 200 mm at 1 Hz, so rigid's σ for its gap at the trial's end passes 50 mm (2σ beyond the 100 mm two
  // candidates may lie apart and agree) within a few frames, well inside partnerless_horizon_s (0.2 s, 20
  // frames), and its fill is off by about as much. The cluster travels 2.4 m, so 10 % of the measured volume's
  // diagonal is the looser bound and rigid is still offered those frames. The marker's samples lie before the gap
  // only: they vouch for nothing there, and rigid alone is written only where its own σ does. Between measured
  // samples (the same slide, the gap ending 20 frames before the trial does) they still vouch within the horizon.
  auto travelling = [](Trial t) {
    for (std::size_t f = 0; f < t.frames; ++f)
      for (std::size_t m = 0; m < t.markers(); ++m) t.at(f, m)[0] += 8.0 * static_cast<double>(f);
    return t;
  };
  Trial end = travelling(SlidingCluster(300, 200.0, 1.0));
  testing::RemoveSamples(end, 0, 220, 299);
  ASSERT_GT(0.05 * testing::MeasuredDiagonalMm(end), 100.0);
  const double limit_mm = 50.0;
  const std::vector<double> sigma = OwnSigma(end, "rigid");
  ASSERT_EQ(sigma.size(), 80u);
  const FillResult r = Fill(end, Auto("rigid"));
  std::size_t near_but_unsure = 0;
  for (std::size_t f = 220; f <= 299; ++f) {
    const bool written = r.trial.state_at(f, 0) == SampleState::kFilled;
    EXPECT_EQ(written, sigma[f - 220] <= limit_mm) << "frame " << f << ", σ " << sigma[f - 220];
    near_but_unsure += f < 240 && sigma[f - 220] > limit_mm;
  }
  EXPECT_GT(near_but_unsure, 10u) << "the case needs frames within the horizon whose σ does not vouch";
  EXPECT_NE(r.report.gaps[0].reason.find("only rigid filled it and nothing corroborates that"), std::string::npos)
      << r.report.gaps[0].reason;
  EXPECT_NE(r.report.gaps[0].reason.find("fewer than three of the marker's steadiest partners with a distance range "
                                         "narrower than 5 % of that diagonal are measured there"),
            std::string::npos)
      << r.report.gaps[0].reason;
  EXPECT_NE(r.report.gaps[0].reason.find("the gap runs to the trial's end, where the marker's own samples lie on "
                                         "one side only"),
            std::string::npos)
      << r.report.gaps[0].reason;

  Trial middle = travelling(SlidingCluster(300, 200.0, 1.0));
  testing::RemoveSamples(middle, 0, 220, 279);
  const FillResult m = Fill(middle, Auto("rigid"));
  std::size_t written_near = 0;
  for (std::size_t f = 220; f < 240; ++f) written_near += m.trial.state_at(f, 0) == SampleState::kFilled;
  EXPECT_GT(written_near, near_but_unsure / 2) << m.report.gaps[0].reason;
}

TEST(AutoFill, ThreeMeasuredPartnersWithNarrowRangesVouchForALoneCandidate) {
  // The sliding M1 of the test above, but the cluster travels 18 m instead of 2.4: M1's distances to the four
  // others still vary by about 400 mm, which is now under 5 % of the measured volume's diagonal (above it was
  // more), so the guard has checked each of rigid's samples against four partners that confine it that closely.
  // They vouch for rigid alone where its own σ, past 50 mm, does not.
  auto travelling = [](Trial t) {
    for (std::size_t f = 0; f < t.frames; ++f)
      for (std::size_t m = 0; m < t.markers(); ++m) t.at(f, m)[0] += 60.0 * static_cast<double>(f);
    return t;
  };
  const Trial truth = travelling(SlidingCluster(300, 200.0, 1.0));
  Trial pinned = truth;
  testing::RemoveSamples(pinned, 0, 220, 299);
  const double margin_mm = 0.1 * testing::MeasuredDiagonalMm(pinned);
  ASSERT_GT(margin_mm, 1600.0);
  const std::vector<double> sigma = OwnSigma(pinned, "rigid");
  ASSERT_EQ(sigma.size(), 80u);
  std::size_t unsure = 0;
  for (double s : sigma) unsure += s > 50.0;
  ASSERT_GT(unsure, 40u) << "the case needs frames where rigid's own σ does not vouch";
  const FillResult r = Fill(pinned, Auto("rigid"));
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled) << r.report.gaps[0].reason;
  EXPECT_LT(testing::MaxErrorMm(truth, r.trial, 0, 220, 299), margin_mm);
}

TEST(AutoFill, ACandidateWhoseOwnSigmaPutsTwoSigmaBeyondTheVolumesMarginWritesNoSampleOfAnEndGapThoughAnotherAgrees) {
  // M1's gap runs to the trial's end with the four others measured throughout, so the guard checks every sample
  // against three or more partners and leaves rule 6 (σ) aside. rigid and gomes2021_rigid read the same donors
  // and agree; their own σ grows from the anchor past the bound, 10 % of the measured volume's diagonal for 2σ,
  // and from there their estimates are not written.
  Trial t = SlidingCluster(300);
  const Trial truth = t;
  testing::RemoveSamples(t, 0, 220, 299);
  const std::vector<bool> unsure = BothUnsure(t);
  ASSERT_EQ(unsure.size(), 80u);
  const FillResult r = Fill(t, Auto("rigid,gomes2021_rigid"));
  const GapReport& g = r.report.gaps[0];
  std::size_t left = 0;
  for (std::size_t f = 220; f <= 299; ++f) {
    const bool written = r.trial.state_at(f, 0) == SampleState::kFilled;
    if (unsure[f - 220]) EXPECT_FALSE(written) << "frame " << f;
    left += !written;
  }
  EXPECT_GT(left, 40u);
  EXPECT_LT(left, 80u);
  // And rightly: by the gap's last frame rigid's estimate lies farther from the truth than 10 % of the diagonal.
  FillOptions rigid;
  rigid.method = "rigid";
  EXPECT_GT(testing::MaxErrorMm(truth, Fill(t, rigid).trial, 0, 299, 299), 0.1 * testing::MeasuredDiagonalMm(t));
  EXPECT_NE(g.reason.find("gomes2021_rigid and rigid filled it, and each one's own σ there puts 2σ beyond 10 % of "
                          "the measured volume's diagonal"),
            std::string::npos)
      << g.reason;
}

TEST(AutoFill, BetweenMeasuredSamplesACandidatesLargeSigmaDoesNotStopIt) {
  // The same sliding marker, its gap now in the middle: the guard holds a fill there to the marker's samples on
  // both sides (its speed rule), and auto's σ bound is for gaps that run to an end. rigid and gomes2021_rigid
  // agree across the gap although both put 2σ beyond 10 % of the measured volume's diagonal mid-gap, as on the
  // paper's knock-outs, where the same bound in middle gaps left fills with a median error of 46 mm. M1's companion
  // keeps the guard's own σ rule out of it: one of M1's partners checks it closely.
  Trial t = SlidingClusterWithCompanion(400);
  testing::RemoveSamples(t, 0, 150, 269);
  const std::vector<bool> unsure_frames = BothUnsure(t);
  ASSERT_EQ(unsure_frames.size(), 120u);
  const FillResult r = Fill(t, Auto("rigid,gomes2021_rigid"));
  std::size_t unsure = 0;
  for (std::size_t f = 150; f <= 269; ++f) {
    if (!unsure_frames[f - 150]) continue;
    ++unsure;
    EXPECT_EQ(r.trial.state_at(f, 0), SampleState::kFilled) << "frame " << f;
  }
  EXPECT_GT(unsure, 20u);
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled) << r.report.gaps[0].reason;
}

TEST(AutoFill, SaysWhyWhenNoCandidateCanFillAGap) {
  Trial t = testing::SmoothCurveBesideStillMarker(200);
  testing::RemoveSamples(t, 0, 190, 199);
  const FillResult r = Fill(t, Auto("linear,spline"));
  const GapReport& g = r.report.gaps[0];
  EXPECT_EQ(g.status, GapStatus::kNotFilled);
  EXPECT_EQ(g.method, "auto");
  EXPECT_TRUE(std::isnan(g.estimated_error_mm));
  EXPECT_EQ(g.reason,
            "no candidate method could fill it (linear: linear interpolation needs valid samples on both sides; "
            "spline: spline interpolation needs valid samples on both sides (it does not extrapolate))");
}

TEST(AutoFill, LeavesGapsThatNoCandidateCanFillWhenEveryMarkerIsMissingTogether) {
  // Each candidate sees only the gaps given to it; pca must still know that the other markers are missing here.
  Trial t = testing::RigidClusterTrial(200, 5);
  for (std::size_t m = 0; m < 5; ++m) testing::RemoveSamples(t, m, 100, 119);
  const FillResult r = Fill(t, Auto("pca,rigid,pattern"));
  EXPECT_EQ(r.report.samples_filled, 0u);
  // The knock-outs copy the five gaps together (they overlap in time), so no candidate fills them there either:
  // no score, the listed order, and the first candidate's failure is the one named.
  // Nothing at all is measured in those frames, which Fill()'s guard names, whatever the candidates said.
  for (const auto& g : r.report.gaps) {
    EXPECT_TRUE(std::isnan(g.estimated_error_mm));
    EXPECT_EQ(g.reason,
              "no marker at all is measured in these frames, a drop-out longer than 0.1 s (dropout_interpolation_s): "
              "nothing constrains an estimate there");
  }
}

TEST(AutoFill, FallsBackToTheNextCandidateWhenTheBestCannotFillTheRealGap) {
  // The knock-outs of M1 happen where every marker is present, so pattern scores best there; the real gap has no
  // donor present at its ends (M2 is missing right after it), so the next candidate fills it.
  Trial t = MakeEmptyTrial({"M1", "M2"}, 300, 100.0, Units::kMillimetres);
  const Trial curve = testing::SmoothCurveTrial(300);
  for (std::size_t f = 0; f < 300; ++f)
    for (int k = 0; k < 3; ++k) {
      t.at(f, 0)[k] = curve.at(f, 0)[k];
      t.at(f, 1)[k] = curve.at(f, 0)[k] + 100.0;
      t.state[t.sample(f, 0)] = t.state[t.sample(f, 1)] = SampleState::kMeasured;
    }
  testing::RemoveSamples(t, 0, 100, 139);
  testing::RemoveSamples(t, 1, 140, 145);
  const FillResult r = Fill(t, Auto("pattern,spline"));
  EXPECT_EQ(r.report.gaps[0].method, "spline");
  EXPECT_EQ(r.report.gaps[0].status, GapStatus::kFilled);
}

TEST(AutoFill, IsDeterministicForASeed) {
  Trial t = testing::RigidClusterTrial(300, 5);
  for (std::size_t m = 0; m < 5; ++m) testing::RemoveSamples(t, m, 30 + 40 * m, 50 + 40 * m);
  const FillResult a = Fill(t, Auto()), b = Fill(t, Auto());
  EXPECT_EQ(std::memcmp(a.trial.xyz.data(), b.trial.xyz.data(), a.trial.xyz.size() * sizeof(double)), 0);
  for (std::size_t i = 0; i < a.report.gaps.size(); ++i) {
    EXPECT_EQ(a.report.gaps[i].method, b.report.gaps[i].method);
    EXPECT_EQ(a.report.gaps[i].estimated_error_mm, b.report.gaps[i].estimated_error_mm);
  }
}

// Bit for bit what the fill gives with its jobs run in order, whatever order they run in: the slots are merged in
// index order (fill.h, JobRunner). The runner here starts them last first and checks each runs once. On this trial
// the order matters: merging the test fills last first changes the expected errors' bits.
TEST(AutoFill, GivesTheSameBitsWhateverOrderItsJobsRunIn) {
  Trial t = testing::BodyTrial(480);
  for (std::size_t m = 0; m < 4; ++m) testing::RemoveSamples(t, 3 + 5 * m, 100 + 37 * m, 160 + 45 * m);
  testing::RemoveSamples(t, 12, 0, 59);
  FillOptions o;
  o.method = "auto";  // the default candidates, gomes2021_rigid among them
  std::vector<int> runs;
  const JobRunner last_first = [&](const std::vector<double>& weights, const Job& job, const ProgressFn& progress) {
    runs.assign(weights.size(), 0);
    for (std::size_t k = weights.size(); k-- > 0;) {
      ++runs[k];
      job(k, [&](double, std::string_view stage) { return progress(0.5, stage); });
    }
    return true;
  };
  const FillResult in_order = Fill(t, o);
  const FillResult reversed = Fill(t, o, {}, nullptr, last_first);
  ASSERT_GT(runs.size(), 3u);  // the candidates' fills of the input and of the test trials
  EXPECT_TRUE(std::all_of(runs.begin(), runs.end(), [](int n) { return n == 1; }));
  testing::ExpectSameFill(reversed, in_order);  // the expected errors and σ too, bit for bit
}

TEST(RunJobsInOrder, RunsEachJobOnceInOrderWithRisingProgressAndStopsWhenCancelled) {
  std::vector<std::size_t> ran;
  std::vector<double> seen;
  const std::vector<double> weights = {1.0, 3.0, 0.0, 4.0};
  auto job = [&](std::size_t k, const ProgressFn& progress) {
    ran.push_back(k);
    progress(0.5, "half");
    progress(1.0, "done");
  };
  EXPECT_TRUE(RunJobsInOrder(weights, job, [&](double f, std::string_view) {
    seen.push_back(f);
    return true;
  }));
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(seen, (std::vector<double>{0.0625, 0.125, 0.3125, 0.5, 0.5, 0.5, 0.75, 1.0}));
  ran.clear();
  EXPECT_FALSE(RunJobsInOrder(weights, job, [&](double f, std::string_view) { return f < 0.3; }));
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1}));  // job 1 saw the stop; no later job started
}

}  // namespace
}  // namespace gapfill
