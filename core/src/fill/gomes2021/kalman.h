// gomes2021, §3.1.2: one Unscented Kalman Filter per marker, constant-acceleration model (Eqs. 1–4).
//
// The paper used FilterPy's UnscentedKalmanFilter with MerweScaledSigmaPoints(α = 0.1, β = 2, κ = 0). Where it
// leaves a parameter unstated, FilterPy's defaults apply: initial state x = 0, P = I, Q = I (in the paper's
// millimetres; scaled to the trial's units here, which leaves every gain unchanged). The measurement is the
// full state (position, velocity, acceleration), so H = I and R = ε²·I₉ (Eq. 4).
//
// The model is linear, so the unscented transform is exact, whatever α, β and κ are (they only place the sigma
// points): with H = I, FilterPy's UKF is algebraically x⁻ = F x, P⁻ = F P Fᵀ + Q, S = F P Fᵀ + R,
// K = F P Fᵀ S⁻¹, x = x⁻ + K (z − x⁻), P = P⁻ − K S Kᵀ. (S and K lack Q because FilterPy's update() reuses the
// sigma points predict() drew from the previous P, before Q was added; that is what the paper ran, so it is
// kept.) P and K never depend on the data, only on how many updates a filter has had, and F, Q, R, P₀ act on x,
// y and z alike, so the 9×9 covariance is three copies of one 3×3 block.
// SharedGain computes that 3×3 gain sequence once; MarkerFilter applies it per axis. LiteralUkf is FilterPy's
// sigma-point algorithm, step for step, kept to prove the fast form equal to it (tests/core/kalman_test.cc).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace gapfill::gomes {

struct UkfSettings {
  double dt = 1.0 / 120.0;            // s, time between frames
  double measurement_error = 0.5;     // ε, Eq. 4, in the trial's units
  double unit = 1.0;                  // the size of one millimetre in the trial's units (P₀ = Q = I mm²)
  double alpha = 0.1, beta = 2.0, kappa = 0.0;  // Merwe scaled sigma points (used by LiteralUkf only)
};

// F_s of Eq. 2 restricted to one axis: [position, velocity, acceleration].
Eigen::Matrix3d AxisTransition(double dt);

// The gains K_k (3×3, one axis) of the k-th update of any filter started from x = 0, P = P₀. Computed once and
// shared by every marker of every pass. The sequence converges; once P stops changing bit for bit, later steps
// reuse the last gain.
class SharedGain {
 public:
  explicit SharedGain(const UkfSettings& settings);
  const Eigen::Matrix3d& Gain(std::size_t step);  // extends the sequence as needed
  const Eigen::Matrix3d& Transition() const { return f_; }

 private:
  Eigen::Matrix3d f_, q_, r_, p_;  // P: posterior after the last computed step
  std::vector<Eigen::Matrix3d> gains_;
  bool converged_ = false;
};

// One marker's filter in the shared-gain form. State per axis: [position, velocity, acceleration].
class MarkerFilter {
 public:
  bool started() const { return steps_ > 0; }  // has had at least one update
  // x⁻ = F x (FilterPy's predict()); returns the predicted position.
  Eigen::Vector3d Predict(const Eigen::Matrix3d& transition);
  // x = x⁻ + K_k (z − x⁻) with z = [position, velocity, acceleration] per axis (FilterPy's update()).
  void Update(SharedGain& gain, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
              const Eigen::Vector3d& acceleration);
  // The 9-vector state in the paper's order (Eq. 1): x, y, z, v_x, v_y, v_z, a_x, a_y, a_z.
  Eigen::Matrix<double, 9, 1> State() const;

 private:
  std::array<Eigen::Vector3d, 3> axis_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::size_t steps_ = 0;
};

// FilterPy's UnscentedKalmanFilter + MerweScaledSigmaPoints, literally: 19 sigma points from the upper Cholesky
// factor of (n + λ) P, λ = α² (n + κ) − n, weights Wm/Wc, predict through F_s, update through H = I.
class LiteralUkf {
 public:
  using Vector9 = Eigen::Matrix<double, 9, 1>;
  using Matrix9 = Eigen::Matrix<double, 9, 9>;
  explicit LiteralUkf(const UkfSettings& settings);
  void Predict();
  void Update(const Vector9& z);
  const Vector9& x() const { return x_; }
  const Matrix9& P() const { return p_; }
  const std::vector<double>& Wm() const { return wm_; }
  const std::vector<double>& Wc() const { return wc_; }

 private:
  Matrix9 f_, q_, r_, p_;
  Vector9 x_;
  double lambda_;
  std::vector<double> wm_, wc_;
  std::vector<Vector9> sigmas_f_;
};

}  // namespace gapfill::gomes
