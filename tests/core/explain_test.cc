// The explain API (gapfill/explain.h): what it returns is what the fill used and wrote. The residuals are
// recomputed here from the returned quantities with the paper's formulas and must give the cost the solver
// minimised; the estimate must be Fill()'s bits; principles switched off must change the estimate as returned.
#include "gapfill/explain.h"

#include <cmath>
#include <string>

#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "fill/gomes2021/auxiliary_markers.h"
#include "fill/gomes2021/frame_problem.h"
#include "fill/gomes2021/passes.h"
#include "body_trial.h"
#include "synthetic.h"
#include "gtest/gtest.h"
#include "walker.h"

namespace gapfill {
namespace {

double Norm(const Point3& a, const Point3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
double SoftL1(double s) { return 2.0 * (std::sqrt(1.0 + s) - 1.0); }  // ρ, scipy's soft_l1

Point3 At(const Trial& t, std::size_t f, std::size_t m) { return {t.at(f, m)[0], t.at(f, m)[1], t.at(f, m)[2]}; }

// A rigid cluster of 7 markers with one gap in the middle: every frame's problem is one marker alone (condition 1).
struct OneGap {
  Trial truth = testing::RigidClusterTrial(300, 7);
  Trial trial = truth;
  OneGap() { testing::RemoveSamples(trial, 2, 100, 160); }
};

// Explaining error messages: the exact text a user sees.
std::string ErrorOf(const Trial& t, std::size_t marker, std::size_t frame, const FillOptions& o = {}) {
  try {
    Explain(t, marker, frame, o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    return e.what();
  }
  return "no error";
}

TEST(Explain, EstimateAndFusionAreWhatFillWrites) {
  OneGap g;
  const FillResult filled = Fill(g.trial, FillOptions{});
  for (std::size_t frame : {100u, 101u, 130u, 159u, 160u}) {
    const Explanation e = Explain(g.trial, 2, frame, FillOptions{});
    EXPECT_EQ(e.estimate, At(filled.trial, frame, 2)) << frame;  // bit for bit
    EXPECT_EQ(e.gap, (Gap{2, 100, 160}));
    ASSERT_TRUE(e.forward && e.backward);
    ASSERT_EQ(e.fusion.frames.size(), 61u);
    for (std::size_t k = 0; k < e.fusion.frames.size(); ++k) {
      ASSERT_TRUE(e.fusion.fused[k] && e.fusion.forward[k] && e.fusion.backward[k]);
      EXPECT_EQ(*e.fusion.fused[k], At(filled.trial, e.fusion.frames[k], 2));
    }
    EXPECT_EQ(e.fusion.weight_backward.front(), 0.0);
    EXPECT_EQ(e.fusion.weight_backward.back(), 1.0);
    EXPECT_EQ(*e.fusion.forward[frame - 100], e.forward->estimate);
    EXPECT_EQ(*e.fusion.backward[frame - 100], e.backward->estimate);
  }
}

TEST(Explain, EstimateIsWhatFillWritesAlsoInJointProblemsAndEdgeGaps) {
  Trial t = testing::BodyTrial(240);
  // Neighbours missing together (joint problems under condition 2), and a gap at the start (backward only).
  for (std::size_t m : {0u, 1u, 2u}) testing::RemoveSamples(t, m, 80, 140);
  testing::RemoveSamples(t, 10, 0, 30);
  const FillResult filled = Fill(t, FillOptions{});
  bool saw_joint = false;
  for (std::size_t m : {0u, 1u, 2u})
    for (std::size_t frame : {80u, 110u, 140u}) {
      const Explanation e = Explain(t, m, frame, FillOptions{});
      EXPECT_EQ(e.estimate, At(filled.trial, frame, m)) << m << " " << frame;
      saw_joint = saw_joint || (e.forward && !e.forward->joint.empty());
    }
  const Explanation edge = Explain(t, 10, 5, FillOptions{});
  EXPECT_FALSE(edge.forward);
  ASSERT_TRUE(edge.backward);
  EXPECT_EQ(edge.estimate, edge.backward->estimate);
  EXPECT_EQ(edge.estimate, At(filled.trial, 5, 10));
  EXPECT_EQ(edge.fusion.weight_backward[3], 1.0);
  EXPECT_TRUE(saw_joint) << "the walking figure should give at least one joint problem";
}

TEST(Explain, ResidualsRecomputedFromTheReturnedQuantitiesGiveTheCostTheSolverMinimised) {
  OneGap g;
  int checked = 0;
  for (std::size_t frame : {105u, 130u, 155u}) {
    const Explanation e = Explain(g.trial, 2, frame, FillOptions{});
    for (const auto* pass : {&e.forward, &e.backward}) {
      ASSERT_TRUE(pass->has_value());
      const ExplainedPass& p = **pass;
      ASSERT_TRUE(p.joint.empty());  // one marker alone: the problem's cost is this marker's terms
      ASSERT_FALSE(p.kalman_only);
      ASSERT_EQ(p.reconstruction.size(), 6u);  // condition 1: the other six markers, all measured
      ASSERT_TRUE(p.donor.has_value());
      const Point3& x = p.estimate;
      double cost = 0.0;
      for (const ExplainedDistance& d : p.reconstruction) {
        const double dij = Norm(x, d.position);
        EXPECT_NEAR(d.distance, dij, 1e-9);
        const double r1 = std::erf((dij - d.mean) / d.sd / std::sqrt(2.0));  // Eq. 5
        const double r3 = (dij - d.mean) / d.mean;                           // Eq. 9
        EXPECT_NEAR(d.residual_p1, r1, 1e-12);
        EXPECT_NEAR(d.residual_p3, r3, 1e-12);
        EXPECT_NEAR(Norm(d.projection, d.position), d.mean, 1e-9);  // on the sphere of radius μ
        EXPECT_NEAR(Norm(d.projection, x), std::abs(dij - d.mean), 1e-9);  // d_ips
        cost += SoftL1(r1 * r1) + SoftL1(r3 * r3);
      }
      const ExplainedDonor& h = *p.donor;
      const double a = Norm(x, h.predicted);  // d_ipp, Eq. 8
      const double e2 = std::erf(a / (std::sqrt(2.0) * h.scale));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(h.residual_p2[k], (x[k] - h.predicted[k]) * e2 / a, 1e-12);
      cost += SoftL1(e2 * e2);
      EXPECT_NEAR(0.5 * cost, p.final_cost, 1e-12 * std::max(1.0, p.final_cost)) << frame;
      EXPECT_LE(p.final_cost, p.initial_cost);
      // The path: from the UKF prediction to the estimate.
      ASSERT_GE(p.iterates.size(), 1u);
      EXPECT_EQ(p.iterates.front(), p.ukf);
      EXPECT_EQ(p.iterates.back(), p.estimate);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

TEST(Explain, SwitchingPrinciplesOffChangesTheEstimateAsReturned) {
  OneGap g;
  const Explanation e = Explain(g.trial, 2, 130, FillOptions{});
  const ExplainedPass& p = *e.forward;
  // All three: the pass's own estimate, bit for bit (the same terms, start and procedure).
  ASSERT_TRUE(p.subsets[7]);
  EXPECT_EQ(*p.subsets[7], p.estimate);
  for (int mask = 1; mask < 7; ++mask) {
    ASSERT_TRUE(p.subsets[mask]) << mask;
    EXPECT_GT(Norm(*p.subsets[mask], p.estimate), 1e-9) << "principles " << mask;
  }
  // Principle 2 alone is minimised at pp_i itself (its residual vanishes there only).
  EXPECT_LT(Norm(*p.subsets[2], p.donor->predicted), 1e-6);
  // The distance principles without principle 2 fit the distances better than the full estimate (which principle
  // 2 pulls towards pp_i), and principle 2's residual is larger there.
  auto distance_misfit = [&](const Point3& x) {
    double s = 0.0;
    for (const auto& d : p.reconstruction) s += std::pow(Norm(x, d.position) - d.mean, 2);
    return s;
  };
  EXPECT_LT(distance_misfit(*p.subsets[5]), distance_misfit(p.estimate));
  EXPECT_GT(Norm(*p.subsets[5], p.donor->predicted), Norm(p.estimate, p.donor->predicted));
  // The filled marker is within a millimetre of the truth, and the error is reported when the truth is passed.
  const Explanation with_truth = Explain(g.trial, 2, 130, FillOptions{}, nullptr, At(g.truth, 130, 2));
  ASSERT_TRUE(with_truth.error_mm);
  EXPECT_DOUBLE_EQ(*with_truth.error_mm, Norm(with_truth.estimate, At(g.truth, 130, 2)));
  EXPECT_LT(*with_truth.error_mm, 1.0);
  EXPECT_FALSE(e.error_mm);
}

TEST(Explain, ListsTheAuxiliaryMarkersSteadiestFirstAndTheUkfGuess) {
  OneGap g;
  const Explanation e = Explain(g.trial, 2, 130, FillOptions{});
  ASSERT_EQ(e.auxiliary.size(), 6u);
  for (std::size_t k = 0; k + 1 < e.auxiliary.size(); ++k) EXPECT_LE(e.auxiliary[k].sd, e.auxiliary[k + 1].sd);
  for (const auto& a : e.auxiliary) {
    EXPECT_NE(a.marker, 2u);
    EXPECT_NEAR(a.mean, Norm(At(g.truth, 0, 2), At(g.truth, 0, a.marker)), 1e-6);  // a rigid cluster
  }
  // The UKF guess is a guess: near the truth, but not the estimate.
  EXPECT_LT(Norm(e.forward->ukf, At(g.truth, 130, 2)), 20.0);
  EXPECT_NE(e.forward->ukf, e.forward->estimate);
  // The donor's velocity is in mm/s: the cluster moves, and v_h·dt is a displacement of a frame.
  EXPECT_GT(std::sqrt(e.forward->donor->velocity[0] * e.forward->donor->velocity[0] +
                      e.forward->donor->velocity[1] * e.forward->donor->velocity[1] +
                      e.forward->donor->velocity[2] * e.forward->donor->velocity[2]),
            1.0);
}

// The page's demo trial (gapfill-synth --gaps: the walker with occlusion gaps, seed 1), every gap at several frames:
// the estimate is Fill()'s, and the path shown ends there (natively, a few of these frames take the second start;
// the walker's last bits differ under WASM, so the test below makes one for certain).
TEST(Explain, ExplainsTheDemoWalkerWhereverItIsFilled) {
  synth::WalkerOptions o;
  Trial t = synth::MakeWalker(o);
  synth::AddOcclusionGaps(t, o.seed);
  const FillResult filled = Fill(t, FillOptions{});
  int explained = 0;
  for (const Gap& g : FindGaps(t)) {
    std::vector<std::size_t> frames;  // every eighth frame of the gap, and its last
    for (std::size_t f = g.first; f <= g.last; f += 8) frames.push_back(f);
    if (frames.back() != g.last) frames.push_back(g.last);
    for (std::size_t f : frames) {
      if (filled.trial.state_at(f, g.marker) != SampleState::kFilled) continue;  // left by Fill()'s guard
      const Explanation e = Explain(t, g.marker, f, FillOptions{});
      ++explained;
      ASSERT_EQ(e.estimate, At(filled.trial, f, g.marker)) << t.labels[g.marker] << " frame " << f;
      for (const auto* pass : {&e.forward, &e.backward}) {
        if (!*pass) continue;
        const ExplainedPass& p = **pass;
        EXPECT_EQ(p.iterates.front(), p.ukf);
        EXPECT_EQ(p.iterates.back(), p.estimate);
        ASSERT_TRUE(p.subsets[7]);
        EXPECT_EQ(*p.subsets[7], p.estimate);
        EXPECT_TRUE(p.second_start_tried || !p.second_start_won);
      }
    }
  }
  EXPECT_GT(explained, 40);
}

// A start 3σ beyond every distance, held there by principle 2: the second start wins, and the trace is its path
// (the distance-only solve from the start, then the full problem) ending at the result.
TEST(Explain, AWinningSecondStartGivesItsOwnPathAsTheIterates) {
  gomes::FrameProblem p;
  p.variables = 1;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(100, 0, 0), Eigen::Vector3d(-100, 0, 0), Eigen::Vector3d(0, 100, 0),
                                   Eigen::Vector3d(0, -100, 0)}) {
    gomes::PointRef j;
    j.position = c;
    p.distances.push_back({0, j, 100.0, 1.0});  // the spheres meet at the origin
  }
  p.motions.push_back({0, Eigen::Vector3d(30, 0, 0), 1.0});
  gomes::FrameSolver solver;
  gomes::FrameProblem workspace;
  std::vector<double> scratch;
  gomes::SolveTrace trace;
  Eigen::VectorXd x = Eigen::Vector3d(30, 0, 0), plain = x;
  gomes::SolveFrameProblem(solver, p, x, workspace, scratch, &trace);
  EXPECT_TRUE(trace.second_start_tried);
  EXPECT_TRUE(trace.second_start_won);
  EXPECT_LT(x.norm(), 30.0);  // pulled off pp_i towards the spheres' meeting point
  ASSERT_GE(trace.iterates.size(), 2u);
  EXPECT_EQ(trace.iterates.front(), Eigen::VectorXd(Eigen::Vector3d(30, 0, 0)));
  EXPECT_EQ(trace.iterates.back(), x);
  EXPECT_LT(trace.final_cost, trace.initial_cost);
  EXPECT_EQ(solver.iterates, nullptr);  // the solver is left as it was
  // Without a trace the result is the same bits.
  gomes::SolveFrameProblem(solver, p, plain, workspace, scratch, nullptr);
  EXPECT_EQ(plain, x);
}

// The probe only looks: a probed pass writes the same bits everywhere, and the record is the problem it solved.
TEST(Explain, ProbedPassIsBitIdenticalToTheUnprobedOne) {
  Trial t = testing::BodyTrial(200);
  for (std::size_t m : {0u, 1u, 2u}) testing::RemoveSamples(t, m, 60, 120);
  const auto aux = gomes::FindAuxiliaryMarkers(t, 6, 30.0);
  gomes::UkfSettings ukf;
  gomes::PassSettings settings;
  ukf.dt = settings.dt = 1.0 / t.rate;
  for (auto direction : {gomes::Direction::kForward, gomes::Direction::kBackward}) {
    gomes::SharedGain gain(ukf);
    Progress progress;
    gomes::PassResult plain, probed;
    gomes::PassProbe probe;
    probe.frame = 90;
    probe.marker = 1;
    const std::size_t stop = direction == gomes::Direction::kForward ? 199 : 0;
    ASSERT_TRUE(gomes::RunPass(t, aux, direction, stop, settings, gain, progress, "pass", 0, 1, plain));
    ASSERT_TRUE(gomes::RunPass(t, aux, direction, stop, settings, gain, progress, "pass", 0, 1, probed, &probe));
    EXPECT_EQ(plain.xyz, probed.xyz);
    EXPECT_EQ(plain.estimated, probed.estimated);
    ASSERT_TRUE(probe.reached);
    EXPECT_EQ(probe.group[probe.variable], 1u);
    EXPECT_EQ(probe.distance_markers.size(), probe.problem.distances.size());
    EXPECT_EQ(probe.donors.size(), probe.problem.motions.size());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(probe.solution[3 * probe.variable + k], plain.xyz[3 * t.sample(90, 1) + k]);
  }
}

// A principle switched off keeps its blocks, at 0; the others are unchanged.
TEST(Explain, PrincipleSwitchesZeroTheirOwnBlocksOnly) {
  gomes::FrameProblem p;
  p.variables = 1;
  gomes::PointRef j;
  j.position = Eigen::Vector3d(100, 0, 0);
  p.distances.push_back({0, j, 90.0, 2.0});
  p.motions.push_back({0, Eigen::Vector3d(1, 2, 3), 1.5});
  const double x[3] = {5, 6, 7};
  std::vector<double> all(5), some(5);
  p.RawResiduals(x, all.data(), nullptr);
  for (int mask = 0; mask < 8; ++mask) {
    gomes::FrameProblem q = p;
    q.principle1 = mask & 1;
    q.principle2 = mask & 2;
    q.principle3 = mask & 4;
    q.RawResiduals(x, some.data(), nullptr);
    EXPECT_EQ(some[0], q.principle1 ? all[0] : 0.0) << mask;
    EXPECT_EQ(some[1], q.principle3 ? all[1] : 0.0) << mask;
    for (int k = 2; k < 5; ++k) EXPECT_EQ(some[k], q.principle2 ? all[k] : 0.0) << mask;
  }
  for (double r : all) EXPECT_NE(r, 0.0);
}

TEST(Explain, RefusesSamplesThatAreNotFilledWithClearMessages) {
  OneGap g;
  EXPECT_EQ(ErrorOf(g.trial, 2, 99), "marker 2 (M3) at frame 99 is not missing: nothing to explain");
  EXPECT_EQ(ErrorOf(g.trial, 7, 130), "marker 7 is out of range: the trial has 7 markers");
  EXPECT_EQ(ErrorOf(g.trial, 2, 300), "frame 300 is out of range: the trial has 300 frames");
  FillOptions linear;
  linear.method = "linear";
  EXPECT_EQ(ErrorOf(g.trial, 2, 130, linear),
            "explain: method 'linear' cannot be explained; only gomes2021 (the paper's method) can");
  FillOptions short_gaps;
  short_gaps.max_gap_frames = 10;
  EXPECT_EQ(ErrorOf(g.trial, 2, 130, short_gaps),
            "marker 2 (M3) at frame 130: its gap (frames 100 to 160) is longer than max_gap_frames (61 > 10 frames), "
            "so it is not filled");
  FillOptions bad;
  bad.max_auxiliary_markers = 0;
  EXPECT_EQ(ErrorOf(g.trial, 2, 130, bad), ValidateOptions(bad).front());
  Trial empty = g.trial;
  testing::RemoveSamples(empty, 4, 0, 299);
  EXPECT_EQ(ErrorOf(empty, 4, 17), "marker 4 (M5) at frame 17: the marker has no valid sample at all, so nothing fills it");
}

}  // namespace
}  // namespace gapfill
