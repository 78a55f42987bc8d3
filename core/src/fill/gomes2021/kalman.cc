#include "kalman.h"

#include <algorithm>

namespace gapfill::gomes {

Eigen::Matrix3d AxisTransition(double dt) {
  Eigen::Matrix3d f;
  f << 1.0, dt, dt * dt / 2.0,  //
      0.0, 1.0, dt,             //
      0.0, 0.0, 1.0;
  return f;
}

SharedGain::SharedGain(const UkfSettings& s) : f_(AxisTransition(s.dt)) {
  const double mm2 = s.unit * s.unit;
  q_ = Eigen::Matrix3d::Identity() * mm2;  // Q = I (FilterPy's default), in mm²
  p_ = Eigen::Matrix3d::Identity() * mm2;  // P₀ = I (FilterPy's default), in mm²
  r_ = Eigen::Matrix3d::Identity() * (s.measurement_error * s.measurement_error);  // R = ε² I, Eq. 4
}

const Eigen::Matrix3d& SharedGain::Gain(std::size_t step) {
  while (!converged_ && gains_.size() <= step) {
    // FilterPy's update() reuses the sigma points predict() drew from the previous P, so its S and P_xz carry
    // F P Fᵀ without Q, while the prior it subtracts from does carry Q. Reproduced exactly:
    const Eigen::Matrix3d spread = f_ * p_ * f_.transpose();      // UT of the propagated sigma points: F P Fᵀ
    const Eigen::Matrix3d prior = spread + q_;                    // P⁻ = F P Fᵀ + Q
    const Eigen::Matrix3d s = spread + r_;                        // S = UT(h(σ_f)) + R = F P Fᵀ + R
    const Eigen::Matrix3d k = spread * s.inverse();               // K = P_xz S⁻¹, P_xz = F P Fᵀ
    const Eigen::Matrix3d posterior = prior - k * s * k.transpose();  // P = P⁻ − K S Kᵀ
    converged_ = !gains_.empty() && posterior == p_ && k == gains_.back();
    p_ = posterior;
    gains_.push_back(k);
  }
  return gains_[std::min(step, gains_.size() - 1)];
}

Eigen::Vector3d MarkerFilter::Predict(const Eigen::Matrix3d& transition) {
  for (auto& a : axis_) a = transition * a;
  return {axis_[0][0], axis_[1][0], axis_[2][0]};
}

void MarkerFilter::Update(SharedGain& gain, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                          const Eigen::Vector3d& acceleration) {
  const Eigen::Matrix3d& k = gain.Gain(steps_);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d z(position[a], velocity[a], acceleration[a]);
    axis_[a] += k * (z - axis_[a]);
  }
  ++steps_;
}

Eigen::Matrix<double, 9, 1> MarkerFilter::State() const {
  Eigen::Matrix<double, 9, 1> s;
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) s[3 * d + a] = axis_[a][d];
  return s;
}

LiteralUkf::LiteralUkf(const UkfSettings& s) {
  const int n = 9;
  f_.setIdentity();
  for (int a = 0; a < 3; ++a) {  // Eq. 2
    f_(a, 3 + a) = s.dt;
    f_(a, 6 + a) = s.dt * s.dt / 2.0;
    f_(3 + a, 6 + a) = s.dt;
  }
  const double mm2 = s.unit * s.unit;
  q_ = Matrix9::Identity() * mm2;
  p_ = Matrix9::Identity() * mm2;
  r_ = Matrix9::Identity() * (s.measurement_error * s.measurement_error);
  x_.setZero();
  lambda_ = s.alpha * s.alpha * (n + s.kappa) - n;
  const double c = 0.5 / (n + lambda_);
  wm_.assign(2 * n + 1, c);
  wc_.assign(2 * n + 1, c);
  wc_[0] = lambda_ / (n + lambda_) + (1.0 - s.alpha * s.alpha + s.beta);
  wm_[0] = lambda_ / (n + lambda_);
}

void LiteralUkf::Predict() {
  const int n = 9;
  // scipy.linalg.cholesky returns the upper factor U with Uᵀ U = (n + λ) P; FilterPy uses its rows U[k].
  const Matrix9 u = Eigen::LLT<Matrix9>((n + lambda_) * p_).matrixU();
  std::vector<Vector9> sigmas(2 * n + 1);
  sigmas[0] = x_;
  for (int k = 0; k < n; ++k) {
    sigmas[k + 1] = x_ + u.row(k).transpose();
    sigmas[n + k + 1] = x_ - u.row(k).transpose();
  }
  sigmas_f_.resize(sigmas.size());
  for (std::size_t i = 0; i < sigmas.size(); ++i) sigmas_f_[i] = f_ * sigmas[i];  // fx
  Vector9 mean = Vector9::Zero();
  for (std::size_t i = 0; i < sigmas_f_.size(); ++i) mean += wm_[i] * sigmas_f_[i];
  Matrix9 cov = Matrix9::Zero();
  for (std::size_t i = 0; i < sigmas_f_.size(); ++i) {
    const Vector9 y = sigmas_f_[i] - mean;
    cov += wc_[i] * (y * y.transpose());
  }
  x_ = mean;
  p_ = cov + q_;
}

void LiteralUkf::Update(const Vector9& z) {
  // sigmas_h = hx(sigmas_f) with hx the identity (Eq. 3).
  const std::vector<Vector9>& h = sigmas_f_;
  Vector9 zp = Vector9::Zero();
  for (std::size_t i = 0; i < h.size(); ++i) zp += wm_[i] * h[i];
  Matrix9 s = Matrix9::Zero(), pxz = Matrix9::Zero();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Vector9 dz = h[i] - zp;
    s += wc_[i] * (dz * dz.transpose());
    pxz += wc_[i] * ((sigmas_f_[i] - x_) * dz.transpose());
  }
  s += r_;
  const Matrix9 k = pxz * s.inverse();
  x_ = x_ + k * (z - zp);
  p_ = p_ - k * (s * k.transpose());
}

}  // namespace gapfill::gomes
