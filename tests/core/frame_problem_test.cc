// The frame problem (§3.2.2): residuals of Eqs. 5, 8, 9, their Jacobians, the soft-L1 robustification, and the
// minimiser against ceres::Solve with SoftLOneLoss.
#include "fill/gomes2021/frame_problem.h"

#include <cmath>


#include <ceres/ceres.h>

#include "gtest/gtest.h"

namespace gapfill::gomes {
namespace {

// A cluster of known markers around the origin and a missing one at `truth`, with exact distances.
FrameProblem ClusterProblem(const Eigen::Vector3d& truth, double sd, bool with_motion) {
  FrameProblem p;
  p.variables = 1;
  const Eigen::Vector3d known[] = {{80, 10, -20}, {-30, 90, 15}, {10, -70, 60}, {-60, -40, -50}, {40, 50, 90}};
  for (const auto& k : known) {
    PointRef ref;
    ref.position = k;
    p.distances.push_back({0, ref, (truth - k).norm(), sd});
  }
  if (with_motion) p.motions.push_back({0, truth + Eigen::Vector3d(0.8, -0.5, 0.3), 1.5});
  return p;
}

// Two missing markers solved jointly (markers 4 and 5 of Table 1), each with three known helpers and each other.
FrameProblem JointProblem() {
  FrameProblem p;
  p.variables = 2;
  const Eigen::Vector3d a(20, 30, 40), b(-50, 10, 70);
  const Eigen::Vector3d known[] = {{80, 10, -20}, {-30, 90, 15}, {10, -70, 60}};
  for (const auto& k : known) {
    PointRef ref;
    ref.position = k;
    p.distances.push_back({0, ref, (a - k).norm() + 0.7, 2.0});
    p.distances.push_back({1, ref, (b - k).norm() - 0.4, 1.5});
  }
  PointRef other;
  other.variable = 1;
  p.distances.push_back({0, other, (a - b).norm(), 1.0});
  p.motions.push_back({0, a + Eigen::Vector3d(1, 2, -1), 2.0});
  p.motions.push_back({1, b + Eigen::Vector3d(-2, 0.5, 1), 0.5});
  return p;
}

void ExpectJacobianMatchesCentralDifferences(const FrameProblem& p, const Eigen::VectorXd& x, bool robust) {
  const int rows = p.RawResidualCount(), cols = 3 * p.variables;
  auto eval = [&](const Eigen::VectorXd& at, double* r, double* j) {
    if (robust) RobustResiduals(p, at.data(), r, j);
    else p.RawResiduals(at.data(), r, j);
  };
  Eigen::VectorXd r(rows), rp(rows), rm(rows);
  Eigen::MatrixXd jac(rows, cols);
  eval(x, r.data(), jac.data());
  for (int c = 0; c < cols; ++c) {
    Eigen::VectorXd xp = x, xm = x;
    const double h = 1e-6 * std::max(1.0, std::abs(x[c]));
    xp[c] += h;
    xm[c] -= h;
    eval(xp, rp.data(), nullptr);
    eval(xm, rm.data(), nullptr);
    for (int k = 0; k < rows; ++k)
      EXPECT_NEAR(jac(k, c), (rp[k] - rm[k]) / (2 * h), 1e-6 * std::max(1.0, std::abs(jac(k, c))))
          << "row " << k << " column " << c << (robust ? " (robust)" : " (raw)");
  }
}

TEST(FrameProblem, ResidualsAreThePapersPrinciples) {
  const Eigen::Vector3d truth(5, -3, 12);
  FrameProblem p = ClusterProblem(truth, 2.0, true);
  Eigen::VectorXd x(3);
  x << 7.0, -3.0, 12.0;  // 2 units from the truth along x
  Eigen::VectorXd r(p.RawResidualCount());
  p.RawResiduals(x.data(), r.data(), nullptr);
  const Eigen::Vector3d k0(80, 10, -20);
  const double d = (Eigen::Vector3d(x[0], x[1], x[2]) - k0).norm(), mu = (truth - k0).norm();
  // Eq. 5: P(−z₁ ≤ Z₁ ≤ z₁) = erf(|z₁|/√2), z₁ = (d_ij − μ_dij) / σ_dij; the residual keeps z₁'s sign.
  EXPECT_NEAR(r[0], std::erf((d - mu) / 2.0 / std::sqrt(2.0)), 1e-12);
  EXPECT_LT(r[0], 0.0);  // closer than μ
  EXPECT_NEAR(r[1], (d - mu) / mu, 1e-12);   // Eq. 9: d_ips / μ_dij, signed
  const Eigen::Vector3d u = Eigen::Vector3d(x[0], x[1], x[2]) - p.motions[0].target;
  const Eigen::Vector3d r2(r[10], r[11], r[12]);
  // Eq. 8: ‖r₂‖ = P(−z₂ ≤ Z₂ ≤ z₂) = erf(z₂/√2), z₂ = d_ipp / (‖v_h‖ σ dt), pointing from pp_i to x_i.
  EXPECT_NEAR(r2.norm(), std::erf(u.norm() / 1.5 / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR((r2.normalized() - u.normalized()).norm(), 0.0, 1e-12);
}

TEST(FrameProblem, JacobiansMatchCentralDifferences) {
  const FrameProblem cluster = ClusterProblem(Eigen::Vector3d(5, -3, 12), 0.5, true);
  Eigen::VectorXd x(3);
  x << 9.0, -1.0, 10.0;
  ExpectJacobianMatchesCentralDifferences(cluster, x, false);
  ExpectJacobianMatchesCentralDifferences(cluster, x, true);
  const FrameProblem joint = JointProblem();
  Eigen::VectorXd y(6);
  y << 22, 27, 43, -48, 12, 66;
  ExpectJacobianMatchesCentralDifferences(joint, y, false);
  ExpectJacobianMatchesCentralDifferences(joint, y, true);
}

TEST(FrameProblem, RobustResidualsHalfSquaredNormIsSoftL1Cost) {
  const FrameProblem p = JointProblem();
  Eigen::VectorXd y(6);
  y << 25, 20, 45, -40, 15, 60;
  Eigen::VectorXd raw(p.RawResidualCount()), robust(p.RawResidualCount());
  p.RawResiduals(y.data(), raw.data(), nullptr);
  RobustResiduals(p, y.data(), robust.data(), nullptr);
  double expected = 0.0;
  int row = 0;
  for (int size : p.BlockSizes()) {
    expected += 0.5 * SoftL1(raw.segment(row, size).squaredNorm());
    row += size;
  }
  EXPECT_NEAR(0.5 * robust.squaredNorm(), expected, 1e-12 * expected);
}

TEST(FrameProblem, RecoversAMissingMarkerOfARigidClusterExactly) {
  const Eigen::Vector3d truth(5, -3, 12);
  const FrameProblem p = ClusterProblem(truth, 0.5, false);
  Eigen::VectorXd x(3);
  x << 11.0, -8.0, 15.0;  // a prediction 8.4 units off
  FrameSolver solver;
  solver.Solve(p, x);
  EXPECT_NEAR((Eigen::Vector3d(x[0], x[1], x[2]) - truth).norm(), 0.0, 1e-6);
}

TEST(FrameProblem, UnboundedDistancesUseZItself) {
  const Eigen::Vector3d truth(5, -3, 12);
  FrameProblem p = ClusterProblem(truth, 2.0, false);
  p.unbounded_distances = true;
  Eigen::VectorXd x(3);
  x << 25.0, -3.0, 12.0;  // far enough that erf would have flattened
  Eigen::VectorXd r(p.RawResidualCount());
  p.RawResiduals(x.data(), r.data(), nullptr);
  const Eigen::Vector3d k0(80, 10, -20);
  EXPECT_NEAR(r[0], ((Eigen::Vector3d(x[0], x[1], x[2]) - k0).norm() - (truth - k0).norm()) / 2.0, 1e-12);
  ExpectJacobianMatchesCentralDifferences(p, x, false);
}

TEST(FrameProblem, ReportsTheVarianceOfEachEstimate) {
  const Eigen::Vector3d truth(5, -3, 12);
  FrameSolver solver;
  Eigen::VectorXd x(3);
  x << 6.0, -2.0, 13.0;
  const SolveSummary tight = solver.Solve(ClusterProblem(truth, 0.5, false), x);
  ASSERT_EQ(tight.variance.size(), 1u);
  x << 6.0, -2.0, 13.0;
  const SolveSummary loose = solver.Solve(ClusterProblem(truth, 2.0, false), x);
  // Five helpers pin the point: finite; four times the σ gives about sixteen times the variance.
  EXPECT_GT(tight.variance[0], 0.0);
  EXPECT_NEAR(loose.variance[0] / tight.variance[0], 16.0, 1.0);
  FrameProblem one;  // a single distance leaves two directions free
  one.variables = 1;
  PointRef ref;
  ref.position = Eigen::Vector3d(80, 10, -20);
  one.distances.push_back({0, ref, 50.0, 1.0});
  x << 30.0, 10.0, -20.0;
  const SolveSummary free = solver.Solve(one, x);
  EXPECT_GT(free.variance[0], 1e6 * tight.variance[0]);
  Eigen::VectorXd y(6);
  y << 22, 27, 43, -48, 12, 66;
  const SolveSummary joint = solver.Solve(JointProblem(), y);
  EXPECT_EQ(joint.variance.size(), 2u);
}

// ceres::Solve on the raw blocks, each with SoftLOneLoss(1); residuals by numeric differentiation of RawResiduals'
// values only, so neither our Jacobians nor our robustification take part.
struct RawBlock {
  const FrameProblem* problem;
  int first, size;
  bool operator()(double const* const* parameters, double* out) const {
    std::vector<double> all(problem->RawResidualCount());
    problem->RawResiduals(parameters[0], all.data(), nullptr);
    for (int k = 0; k < size; ++k) out[k] = all[first + k];
    return true;
  }
};

Eigen::VectorXd CeresMinimiser(const FrameProblem& p, Eigen::VectorXd x) {
  ceres::Problem problem;
  int row = 0;
  for (int size : p.BlockSizes()) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<RawBlock, ceres::CENTRAL>(new RawBlock{&p, row, size});
    cost->AddParameterBlock(3 * p.variables);
    cost->SetNumResiduals(size);
    problem.AddResidualBlock(cost, new ceres::SoftLOneLoss(1.0), x.data());
    row += size;
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 500;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return x;
}

double Cost(const FrameProblem& p, const Eigen::VectorXd& x) {
  Eigen::VectorXd r(p.RawResidualCount());
  RobustResiduals(p, x.data(), r.data(), nullptr);
  return 0.5 * r.squaredNorm();
}

TEST(FrameProblem, MinimiserEqualsCeresSolveWithSoftLOneLoss) {
  struct Case {
    FrameProblem problem;
    Eigen::VectorXd guess;
  };
  std::vector<Case> cases;
  Eigen::VectorXd g1(3), g2(6);
  g1 << 9.0, -1.0, 10.0;
  cases.push_back({ClusterProblem(Eigen::Vector3d(5, -3, 12), 2.0, true), g1});
  cases.push_back({ClusterProblem(Eigen::Vector3d(-20, 40, 3), 0.5, true), g1});
  g2 << 22, 27, 43, -48, 12, 66;
  cases.push_back({JointProblem(), g2});
  for (const auto& c : cases) {
    Eigen::VectorXd ours = c.guess;
    FrameSolver solver;
    solver.options.function_tolerance = 1e-18;  // to the bottom, as Ceres below
    solver.options.parameter_tolerance = 1e-15;
    solver.options.gradient_tolerance = 1e-16;
    solver.options.max_num_iterations = 1000;
    solver.Solve(c.problem, ours);
    const Eigen::VectorXd reference = CeresMinimiser(c.problem, c.guess);
    EXPECT_LT((ours - reference).norm(), 1e-6) << "ours " << ours.transpose() << " cost " << Cost(c.problem, ours)
                                               << "\nceres " << reference.transpose() << " cost "
                                               << Cost(c.problem, reference);
  }
}

// gomes2021_rigid's fourth principle: a RigidTerm is one more 3-residual block after the motion terms, of Eq. 8's
// bounded form around the rigid prediction q_i(f).
TEST(FrameProblem, RigidTermIsABoundedPullTowardsTheRigidPrediction) {
  FrameProblem p = ClusterProblem(Eigen::Vector3d(5, -3, 12), 2.0, true);
  const int without = p.RawResidualCount();
  p.rigids.push_back({0, Eigen::Vector3d(6, -2, 11), 0.8});
  ASSERT_EQ(p.RawResidualCount(), without + 3);
  ASSERT_EQ(p.BlockSizes().back(), 3);
  Eigen::VectorXd x(3);
  x << 9.0, -1.0, 10.0;
  Eigen::VectorXd r(p.RawResidualCount());
  p.RawResiduals(x.data(), r.data(), nullptr);
  const Eigen::Vector3d u = Eigen::Vector3d(x[0], x[1], x[2]) - Eigen::Vector3d(6, -2, 11);
  const Eigen::Vector3d rr(r[without], r[without + 1], r[without + 2]);
  EXPECT_NEAR(rr.norm(), std::erf(u.norm() / 0.8 / std::sqrt(2.0)), 1e-12);  // ‖r‖ = erf(a/(√2 s)) < 1
  EXPECT_NEAR((rr.normalized() - u.normalized()).norm(), 0.0, 1e-12);
  ExpectJacobianMatchesCentralDifferences(p, x, false);
  ExpectJacobianMatchesCentralDifferences(p, x, true);
  Eigen::VectorXd at_target(3);
  at_target << 6.0 + 1e-5, -2.0, 11.0;  // the series branch near u = 0
  ExpectJacobianMatchesCentralDifferences(p, at_target, true);
}

TEST(FrameProblem, RigidTermAloneIsMinimisedAtItsTargetAndChangesNothingElse) {
  FrameProblem alone;
  alone.variables = 1;
  alone.rigids.push_back({0, Eigen::Vector3d(30, -40, 50), 1.5});
  Eigen::VectorXd x(3);
  x << 31.0, -42.0, 49.0;
  FrameSolver solver;
  solver.Solve(alone, x);
  EXPECT_NEAR((Eigen::Vector3d(x[0], x[1], x[2]) - Eigen::Vector3d(30, -40, 50)).norm(), 0.0, 1e-5);
  // The paper's blocks come out the same bits with or without a rigid term after them.
  const FrameProblem paper = JointProblem();
  FrameProblem with = paper;
  with.rigids.push_back({1, Eigen::Vector3d(-50, 10, 70), 1.0});
  Eigen::VectorXd y(6);
  y << 22, 27, 43, -48, 12, 66;
  Eigen::VectorXd a(paper.RawResidualCount()), b(with.RawResidualCount());
  paper.RawResiduals(y.data(), a.data(), nullptr);
  with.RawResiduals(y.data(), b.data(), nullptr);
  for (int k = 0; k < paper.RawResidualCount(); ++k) EXPECT_EQ(a[k], b[k]) << k;
}

}  // namespace
}  // namespace gapfill::gomes
