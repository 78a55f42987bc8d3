// gomes2021, §3.2.2: the least-squares problem of one frame. The variables are the coordinates of one missing
// marker, or of several that are solved jointly (x = [x₄, y₄, z₄, x₅, y₅, z₅], Table 1); the residuals come from
// the paper's three empirical principles; every residual block is robustified with scipy's soft-L1 loss
// ρ(s) = 2(√(1 + s) − 1) (f_scale = 1), which the paper used (least_squares(loss='soft_l1')).
//
// Solved by Levenberg–Marquardt as ceres::TinySolver runs it, with block-sparse normal equations. Neither has loss
// functions, so each raw block r, s = ‖r‖², is replaced by r̃ = r·√(ρ(s)/s), and ½‖r̃‖² = ½ρ(s) exactly: the
// objective, hence the minimiser, is the one ceres::Solve minimises with ceres::SoftLOneLoss(1) on the raw blocks
// (tests/core/frame_problem_test.cc).
// All lengths are in the trial's units.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Dense>

namespace gapfill::gomes {

// A marker position in a residual: one of the problem's variables, or a known constant.
struct PointRef {
  int variable = -1;                                  // ≥ 0: index of the variable marker; < 0: `position`
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// One reconstruction marker j ∈ R_i(f) of variable marker i. Gives two blocks:
//   principle 1, Eq. 5: r = erf(z/√2), z = (d_ij − μ_dij(f)) / σ_dij(f), so r² = P(−z ≤ Z ≤ z)²;
//   principle 3, Eq. 9: r = (d_ij − μ_dij(f)) / μ_dij(f): the distance d_ips from marker i to its projection
//   on the sphere of radius μ_dij(f) centred on j, normalised by that radius (signed; its square is d_ips²/μ²).
struct DistanceTerm {
  int marker = 0;       // i, a variable index
  PointRef other;       // j
  double mean = 0.0;    // μ_dij(f) > 0
  double sd = 0.0;      // σ_dij(f) > 0 (floored by the caller)
};

// Principle 2 of variable marker i, Eq. 8: with u = x_i − pp_i(f) and a = ‖u‖ = d_ipp(f),
// r = u · erf(a/(√2 s))/a (a 3-vector whose squared norm is erf(a/(√2 s))² = P(−z₂ ≤ Z₂ ≤ z₂)², smooth at u = 0,
// where the scalar form's Jacobian is undefined), s = ‖v_h(f)‖·σ_vi/vh(f)·dt (floored by the caller).
struct MotionTerm {
  int marker = 0;                                    // i, a variable index
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // pp_i(f), Eq. 7
  double scale = 1.0;                                // s > 0
};

// The fourth principle of gomes2021_rigid (docs/algorithm.md, "gomes2021_rigid"): variable marker i near the
// position q_i(f) that the least-squares rigid motion (Kabsch) of its auxiliary markers from a reference frame
// carries it to. Same bounded form as Eq. 8: with u = x_i − q_i(f), a = ‖u‖, r = u · erf(a/(√2 s))/a, where
// s > 0 is the rigid model's own error at f (floored by the caller).
struct RigidTerm {
  int marker = 0;                                    // i, a variable index
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // q_i(f)
  double scale = 1.0;                                // s > 0
};

struct FrameProblem {
  int variables = 0;  // markers; 3 coordinates each
  // Principle 1 as z₁ itself instead of erf(z₁/√2): not the paper's objective, but one whose pull does not vanish
  // beyond a few σ. Used only to find a second starting point (passes.cc).
  bool unbounded_distances = false;
  // Which principles take part (the explain API re-solves a frame with some switched off). A principle that is
  // off keeps its blocks in the layout below, with residual and Jacobian 0, so the terms and their order stay
  // those of the pass; with all on (the pass) nothing changes.
  bool principle1 = true, principle2 = true, principle3 = true;  // Eq. 5, Eq. 8, Eq. 9
  std::vector<DistanceTerm> distances;
  std::vector<MotionTerm> motions;
  std::vector<RigidTerm> rigids;  // empty for gomes2021 (the paper's three principles only)

  int RawResidualCount() const {
    return static_cast<int>(2 * distances.size() + 3 * motions.size() + 3 * rigids.size());
  }
  // Raw (not robustified) residuals, blocks in the order: for each distance term [Eq. 5, Eq. 9], then for each
  // motion term [Eq. 8 ×3], then for each rigid term [×3]. `jacobian` (column-major, RawResidualCount() × 3·variables) may be null.
  void RawResiduals(const double* x, double* residuals, double* jacobian) const;
  // Sizes of the raw blocks, in the same order (the loss applies to each block's squared norm).
  std::vector<int> BlockSizes() const;
};

// The robustified residuals r̃ (same layout as RawResiduals) whose half squared norm is ½ Σ ρ(‖block‖²).
void RobustResiduals(const FrameProblem& problem, const double* x, double* residuals, double* jacobian);

struct SolveSummary {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  // ½ Σ ρ(‖block‖²)
  // Per variable marker: the largest eigenvalue of its 3×3 block of (J̃ᵀJ̃)⁻¹ at the minimiser, the Gauss–Newton
  // variance of the estimate along its least constrained direction (units²; +inf where J̃ᵀJ̃ is singular).
  std::vector<double> variance;
};

// Minimises ½ Σ ρ(‖block‖²) from the initial guess in x (3·variables values, replaced by the minimiser). A problem
// without residuals leaves x as it is. Reuses its own workspace, so keep one solver per pass.
class FrameSolver {
 public:
  struct Options {  // ceres::TinySolver's meaning for each
    int max_num_iterations = 200;
    double gradient_tolerance = 1e-10;    // max |J̃ᵀ r̃| (scaled)
    double parameter_tolerance = 1e-7;    // ‖dx‖ ≤ tol · (‖x‖ + tol): 1e-4 mm at 1 m
    double function_tolerance = 1e-8;     // |cost change| (of ‖r̃‖²)
    double cost_threshold = 2.220446049250313e-16;
    double initial_trust_region_radius = 1e4;
  };
  Options options;
  // When set, Solve appends the initial guess and then every accepted iterate (3·variables values each) here;
  // for the explain API. Recording changes nothing in the solve.
  std::vector<Eigen::VectorXd>* iterates = nullptr;
  FrameSolver();
  ~FrameSolver();
  FrameSolver(const FrameSolver&) = delete;
  FrameSolver& operator=(const FrameSolver&) = delete;
  SolveSummary Solve(const FrameProblem& problem, Eigen::VectorXd& x);

 private:
  struct Workspaces;  // fixed-size for one marker, dynamic for joint problems
  std::unique_ptr<Workspaces> work_;
};

// ρ(s) = 2(√(1 + s) − 1): scipy's 'soft_l1', Ceres's SoftLOneLoss(1).
double SoftL1(double s);

}  // namespace gapfill::gomes
