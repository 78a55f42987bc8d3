#include "frame_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gapfill::gomes {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt2OverPi = 0.79788456080286535588;  // √(2/π)

Eigen::Vector3d Variable(const double* x, int v) { return Eigen::Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]); }

// One raw block: up to 3 residuals, depending on up to two variable markers (a, b; b < 0 when absent), with the
// derivatives with respect to each (rows = residuals, 3 columns each).
struct Block {
  int size = 0;
  int a = -1, b = -1;
  double r[3] = {0, 0, 0};
  Eigen::Matrix3d ja = Eigen::Matrix3d::Zero(), jb = Eigen::Matrix3d::Zero();
};

// The 3-residual block r = u · erf(a/(√2 s))/a of an offset u = x − target, a = ‖u‖ (Eq. 8's form: its squared
// norm is erf(a/(√2 s))², and it is smooth at u = 0, where the scalar form's Jacobian is undefined).
void SaturatingOffset(const Eigen::Vector3d& u, double scale, int marker, bool jacobians, Block& block) {
  const double a = u.norm();                                  // d_ipp(f) for Eq. 8
  const double y = a / (kSqrt2 * scale);                      // z₂/√2, Eq. 8
  double g, dg_over_a;  // g(a) = erf(y)/a and g'(a)/a, by their series where the direct forms cancel
  if (y < 1e-3) {
    const double y2 = y * y;
    g = kSqrt2OverPi / scale * (1.0 - y2 / 3.0 + y2 * y2 / 10.0);
    dg_over_a = kSqrt2OverPi / (scale * scale * scale) * (-1.0 / 3.0 + 0.2 * y2);
  } else {
    const double e = std::erf(y);
    g = e / a;
    dg_over_a = (kSqrt2OverPi / scale * std::exp(-y * y) * a - e) / (a * a * a);
  }
  block.size = 3;
  block.a = marker;
  block.b = -1;
  for (int k = 0; k < 3; ++k) block.r[k] = u[k] * g;
  if (jacobians) block.ja = g * Eigen::Matrix3d::Identity() + dg_over_a * (u * u.transpose());  // d(u g)/du
}

// Calls visit(Block) for every raw block, in the order of FrameProblem::BlockSizes().
template <typename Visit>
void ForEachBlock(const FrameProblem& problem, const double* x, bool jacobians, Visit&& visit) {
  Block block;
  for (const DistanceTerm& t : problem.distances) {
    const Eigen::Vector3d other = t.other.variable < 0 ? t.other.position : Variable(x, t.other.variable);
    const Eigen::Vector3d u = Variable(x, t.marker) - other;
    const double d = u.norm();                                  // d_ij(f)
    const Eigen::Vector3d n = d > 0.0 ? Eigen::Vector3d(u / d) : Eigen::Vector3d::Zero();
    const double z = (d - t.mean) / t.sd;                       // z₁, Eq. 5
    block.size = 1;
    block.a = t.marker;
    block.b = t.other.variable;
    if (!problem.principle1) {
      block.r[0] = 0.0;
      if (jacobians) block.ja.row(0).setZero();
    } else if (problem.unbounded_distances) {
      block.r[0] = z;
      if (jacobians) block.ja.row(0) = n.transpose() / t.sd;
    } else {
      block.r[0] = std::erf(z / kSqrt2);                        // P(−z₁ ≤ Z₁ ≤ z₁), with z₁'s sign
      if (jacobians) block.ja.row(0) = (kSqrt2OverPi * std::exp(-0.5 * z * z) / t.sd) * n.transpose();
    }
    if (jacobians) block.jb.row(0) = -block.ja.row(0);
    visit(block);
    block.r[0] = problem.principle3 ? (d - t.mean) / t.mean : 0.0;  // d_ips / μ_dij, Eq. 9
    if (jacobians) {
      block.ja.row(0) = problem.principle3 ? Eigen::RowVector3d(n.transpose() / t.mean) : Eigen::RowVector3d::Zero();
      block.jb.row(0) = -block.ja.row(0);
    }
    visit(block);
  }
  for (const MotionTerm& t : problem.motions) {
    SaturatingOffset(Variable(x, t.marker) - t.target, t.scale, t.marker, jacobians, block);  // Eq. 8
    if (!problem.principle2) {
      for (int k = 0; k < 3; ++k) block.r[k] = 0.0;
      if (jacobians) block.ja.setZero();
    }
    visit(block);
  }
  for (const RigidTerm& t : problem.rigids) {
    SaturatingOffset(Variable(x, t.marker) - t.target, t.scale, t.marker, jacobians, block);  // fourth principle
    visit(block);
  }
}

// Soft-L1 as a residual transform: r̃ = c·r with c = √(ρ(s)/s) = √(2/(1 + w)), w = √(1 + s), s = ‖r‖², so that
// ‖r̃‖² = ρ(s); smooth, c(0) = 1. Jacobian: J̃ = c J + r (dc/ds)(2 rᵀ J), dc/ds = −1 / (2 c w (1 + w)²).
void Robustify(Block& block, bool jacobians) {
  double s = 0.0;
  for (int k = 0; k < block.size; ++k) s += block.r[k] * block.r[k];
  const double w = std::sqrt(1.0 + s), c = std::sqrt(2.0 / (1.0 + w));
  if (jacobians) {
    const double dc2 = -1.0 / (c * w * (1.0 + w) * (1.0 + w));  // 2 dc/ds
    if (block.size == 1) {  // J̃ = (c + r² · 2 dc/ds) J
      const double f = c + block.r[0] * block.r[0] * dc2;
      block.ja.row(0) *= f;
      if (block.b >= 0) block.jb.row(0) *= f;
    } else {
      const Eigen::Map<const Eigen::Vector3d> r(block.r);
      block.ja = c * block.ja + (dc2 * r) * (r.transpose() * block.ja);
      if (block.b >= 0) block.jb = c * block.jb + (dc2 * r) * (r.transpose() * block.jb);
    }
  }
  for (int k = 0; k < block.size; ++k) block.r[k] *= c;
}

// Writes blocks into a dense residual vector and a column-major Jacobian (rows × 3·variables), for tests.
void Dense(const FrameProblem& problem, const double* x, double* residuals, double* jacobian, bool robust) {
  const int rows = problem.RawResidualCount();
  if (jacobian) std::fill(jacobian, jacobian + rows * 3 * problem.variables, 0.0);
  int row = 0;
  ForEachBlock(problem, x, jacobian != nullptr, [&](Block& b) {
    if (robust) Robustify(b, jacobian != nullptr);
    for (int k = 0; k < b.size; ++k) {
      residuals[row + k] = b.r[k];
      if (!jacobian) continue;
      for (int c = 0; c < 3; ++c) {
        jacobian[(3 * b.a + c) * rows + row + k] += b.ja(k, c);
        if (b.b >= 0) jacobian[(3 * b.b + c) * rows + row + k] += b.jb(k, c);
      }
    }
    row += b.size;
  });
}

}  // namespace

double SoftL1(double s) { return 2.0 * (std::sqrt(1.0 + s) - 1.0); }

std::vector<int> FrameProblem::BlockSizes() const {
  std::vector<int> b(2 * distances.size(), 1);
  b.insert(b.end(), motions.size() + rigids.size(), 3);
  return b;
}

void FrameProblem::RawResiduals(const double* x, double* residuals, double* jacobian) const {
  Dense(*this, x, residuals, jacobian, false);
}

void RobustResiduals(const FrameProblem& problem, const double* x, double* residuals, double* jacobian) {
  Dense(problem, x, residuals, jacobian, true);
}

namespace {

// The solver's storage for problems of N parameters (3: one marker, fixed-size; Eigen::Dynamic: joint problems).
template <int N>
struct Workspace {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  Matrix jtj, jtj_new, regularized;
  Vector g, g_new, scaling, step, dx, x, x_new;
  Eigen::LLT<Matrix> llt;

  // ‖r̃‖², and JᵀJ and −Jᵀr̃ of the robustified blocks, assembled block by block into (jtj, g).
  double Evaluate(const FrameProblem& problem, const Vector& at, Matrix& jtj, Vector& g) {
    double cost2 = 0.0;
    jtj.setZero(at.size(), at.size());
    g.setZero(at.size());
    ForEachBlock(problem, at.data(), true, [&](Block& b) {
      Robustify(b, true);
      const Eigen::Map<const Eigen::Vector3d> r(b.r);
      for (int k = 0; k < b.size; ++k) cost2 += r[k] * r[k];
      // The block touches the columns of markers a (and b) only: JᵀJ and Jᵀr accumulate 3×3 and 3×1 pieces.
      Eigen::Matrix3d aa, ab = Eigen::Matrix3d::Zero(), bb = Eigen::Matrix3d::Zero();
      Eigen::Vector3d ga, gb = Eigen::Vector3d::Zero();
      if (b.size == 1) {
        const Eigen::Vector3d ja = b.ja.row(0).transpose(), jb = b.jb.row(0).transpose();
        aa.noalias() = ja * ja.transpose();
        ga = ja * b.r[0];
        if (b.b >= 0) {
          ab.noalias() = ja * jb.transpose();
          bb.noalias() = jb * jb.transpose();
          gb = jb * b.r[0];
        }
      } else {
        aa.noalias() = b.ja.transpose() * b.ja;
        ga.noalias() = b.ja.transpose() * r;
        if (b.b >= 0) {
          ab.noalias() = b.ja.transpose() * b.jb;
          bb.noalias() = b.jb.transpose() * b.jb;
          gb.noalias() = b.jb.transpose() * r;
        }
      }
      jtj.template block<3, 3>(3 * b.a, 3 * b.a) += aa;
      g.template segment<3>(3 * b.a) -= ga;
      if (b.b >= 0) {
        jtj.template block<3, 3>(3 * b.a, 3 * b.b) += ab;
        jtj.template block<3, 3>(3 * b.b, 3 * b.a) += ab.transpose();
        jtj.template block<3, 3>(3 * b.b, 3 * b.b) += bb;
        g.template segment<3>(3 * b.b) -= gb;
      }
    });
    return cost2;
  }

  // Levenberg–Marquardt exactly as ceres::TinySolver runs it (Jacobi scaling fixed at the first evaluation, the
  // same trust-region updates and stopping rules), but with the normal equations assembled block by block:
  // TinySolver forms JᵀJ densely, O(rows · parameters²), which dominated on the joint problems of full-body
  // trials; here it is O(rows) plus the P×P factorisation.
  SolveSummary Solve(const FrameProblem& problem, const FrameSolver::Options& options,
                     std::vector<Eigen::VectorXd>* iterates) {
    SolveSummary summary;
    const Eigen::Index n = x.size();
    if (iterates) iterates->emplace_back(x);
    double cost2 = Evaluate(problem, x, jtj, g);
    scaling = (1.0 + jtj.diagonal().array().sqrt()).inverse();  // 1 / (1 + ‖column of J‖)
    bool scaled = false;
    auto scale = [&] {  // J ← J·diag(scaling), in the normal equations
      for (Eigen::Index c = 0; c < n; ++c)
        for (Eigen::Index r = 0; r < n; ++r) jtj(r, c) *= scaling[r] * scaling[c];
      g.array() *= scaling.array();
      scaled = true;
    };
    auto finish = [&] {  // the variances at the final x, from its unscaled normal equations
      if (scaled)
        for (Eigen::Index c = 0; c < n; ++c)
          for (Eigen::Index r = 0; r < n; ++r) jtj(r, c) /= scaling[r] * scaling[c];
      summary.final_cost = cost2 / 2.0;
      summary.variance.assign(static_cast<std::size_t>(n / 3), std::numeric_limits<double>::infinity());
      llt.compute(jtj);
      if (llt.info() != Eigen::Success) return;
      const Matrix covariance = llt.solve(Matrix::Identity(n, n));
      for (Eigen::Index v = 0; v < n / 3; ++v) {
        const Eigen::Matrix3d block = covariance.template block<3, 3>(3 * v, 3 * v);
        const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(block, Eigen::EigenvaluesOnly)
                                   .eigenvalues()
                                   .maxCoeff();
        if (std::isfinite(largest) && largest > 0.0) summary.variance[static_cast<std::size_t>(v)] = largest;
      }
    };
    scale();
    summary.initial_cost = summary.final_cost = cost2 / 2.0;
    if (g.cwiseAbs().maxCoeff() < options.gradient_tolerance || cost2 / 2.0 < options.cost_threshold) {
      finish();
      return summary;
    }
    double u = 1.0 / options.initial_trust_region_radius, v = 2.0;
    for (summary.iterations = 1; summary.iterations < options.max_num_iterations; ++summary.iterations) {
      regularized = jtj;
      for (Eigen::Index i = 0; i < n; ++i) regularized(i, i) += u * std::min(std::max(jtj(i, i), 1e-6), 1e32);
      llt.compute(regularized);  // JᵀJ + λD is positive definite: Cholesky (TinySolver's default is LDLT)
      step = llt.solve(g);
      dx = scaling.cwiseProduct(step);
      if (dx.norm() < options.parameter_tolerance * (x.norm() + options.parameter_tolerance)) break;
      x_new = x + dx;
      // TinySolver evaluates the cost at x_new, then the Jacobian again at x_new when the step is accepted; one
      // evaluation with the normal equations gives both (the cost is the same bits either way).
      const double new_cost2 = Evaluate(problem, x_new, jtj_new, g_new);
      const double cost_change = cost2 - new_cost2;
      const double model_change = step.dot(2.0 * g - jtj * step);
      const double rho = cost_change / model_change;
      if (rho > 0.0) {
        x = x_new;
        if (iterates) iterates->emplace_back(x);
        cost2 = new_cost2;
        jtj.swap(jtj_new);
        g.swap(g_new);
        scaled = false;
        if (std::abs(cost_change) < options.function_tolerance) break;
        scale();
        if (g.cwiseAbs().maxCoeff() < options.gradient_tolerance || cost2 / 2.0 < options.cost_threshold) break;
        const double t = 2.0 * rho - 1.0;
        u *= std::max(1.0 / 3.0, 1.0 - t * t * t);
        v = 2.0;
      } else {
        if (std::abs(cost_change) < options.function_tolerance) break;
        u *= v;
        v *= 2.0;
      }
    }
    finish();
    return summary;
  }
};

}  // namespace

struct FrameSolver::Workspaces {
  Workspace<3> one;
  Workspace<Eigen::Dynamic> joint;
};

FrameSolver::FrameSolver() : work_(new Workspaces) {}
FrameSolver::~FrameSolver() = default;

SolveSummary FrameSolver::Solve(const FrameProblem& problem, Eigen::VectorXd& x) {
  if (problem.RawResidualCount() == 0 || problem.variables == 0) return {};
  if (problem.variables == 1) {
    work_->one.x = x;
    const SolveSummary s = work_->one.Solve(problem, options, iterates);
    x = work_->one.x;
    return s;
  }
  work_->joint.x = x;
  const SolveSummary s = work_->joint.Solve(problem, options, iterates);
  x = work_->joint.x;
  return s;
}

}  // namespace gapfill::gomes
