// The UKF (§3.1.2): the shared-gain form used by the passes equals FilterPy's sigma-point UKF step for step.
#include "fill/gomes2021/kalman.h"

#include <cmath>

#include "gapfill/c3d.h"
#include "gapfill/error.h"
#include "synthetic.h"
#include "test_data.h"
#include "gtest/gtest.h"

namespace gapfill::gomes {
namespace {

// Runs both filters over one marker's trajectory (positions in `xyz`, frames × 3) with the measurements the passes
// build (finite differences), and returns the largest relative difference of predictions and posterior states:
// each coordinate's difference over the magnitude of its 3-vector (position, velocity or acceleration; at least 1),
// since the literal filter's sigma-point sums (weights −99 and 5.6) lose digits relative to the vector, not to
// each coordinate on its own.
double LargestDifference(const std::vector<Eigen::Vector3d>& path, const UkfSettings& settings) {
  SharedGain gain(settings);
  MarkerFilter fast;
  LiteralUkf literal(settings);
  double worst = 0.0;
  auto compare = [&](double a, double b, double scale) {
    worst = std::max(worst, std::abs(a - b) / std::max(1.0, scale));
  };
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < path.size(); ++f) {
    const Eigen::Vector3d predicted = fast.Predict(gain.Transition());
    literal.Predict();
    for (int k = 0; k < 3; ++k) compare(predicted[k], literal.x()[k], literal.x().head<3>().norm());
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    if (f > 0) v = (path[f] - path[f - 1]) / settings.dt;
    if (f > 1) a = (v - velocity) / settings.dt;
    velocity = v;
    fast.Update(gain, path[f], v, a);
    LiteralUkf::Vector9 z;
    z << path[f], v, a;
    literal.Update(z);
    const auto state = fast.State();
    for (int k = 0; k < 9; ++k) compare(state[k], literal.x()[k], literal.x().segment<3>(k / 3 * 3).norm());
  }
  return worst;
}

std::vector<Eigen::Vector3d> MarkerPath(const Trial& t, std::size_t marker) {
  std::vector<Eigen::Vector3d> path;
  for (std::size_t f = 0; f < t.frames; ++f) path.emplace_back(t.at(f, marker)[0], t.at(f, marker)[1], t.at(f, marker)[2]);
  return path;
}

TEST(Kalman, MerweWeightsAreFilterPys) {
  const LiteralUkf ukf(UkfSettings{});  // n = 9, α = 0.1, β = 2, κ = 0: λ = −8.91
  EXPECT_NEAR(ukf.Wm()[0], -8.91 / 0.09, 1e-9);
  EXPECT_NEAR(ukf.Wc()[0], -8.91 / 0.09 + (1 - 0.01 + 2), 1e-9);
  EXPECT_NEAR(ukf.Wm()[1], 0.5 / 0.09, 1e-9);
  EXPECT_EQ(ukf.Wm().size(), 19u);
}

TEST(Kalman, SharedGainFormEqualsLiteralUkfOnGeneratedTrajectory) {
  const Trial t = testing::RigidClusterTrial(500, 3, 120.0);
  UkfSettings s;
  s.dt = 1.0 / 120.0;
  EXPECT_LT(LargestDifference(MarkerPath(t, 2), s), 1e-9);
}

TEST(Kalman, SharedGainFormEqualsLiteralUkfInMetres) {
  Trial t = testing::RigidClusterTrial(300, 2, 100.0);
  ConvertUnits(t, Units::kMetres);
  UkfSettings s;
  s.dt = 0.01;
  s.unit = 0.001;
  s.measurement_error = 0.0005;
  EXPECT_LT(LargestDifference(MarkerPath(t, 1), s), 1e-9);
}

TEST(Kalman, SharedGainFormEqualsLiteralUkfOnRealMarker) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "fullbody/hdm05_dg_06-03_03.c3d");
  const Trial t = ReadC3d(testing::ReadFileBytes(path));
  UkfSettings s;
  s.dt = 1.0 / t.rate;
  s.unit = 1.0 / MillimetresPerUnit(t.units);
  s.measurement_error = 0.5 * s.unit;
  for (std::size_t m = 0; m < t.markers(); m += 10) EXPECT_LT(LargestDifference(MarkerPath(t, m), s), 1e-9) << m;
}

TEST(Kalman, FilterTracksAConstantAccelerationMotion) {
  UkfSettings s;
  SharedGain gain(s);
  MarkerFilter filter;
  const Eigen::Vector3d a(100.0, -50.0, 20.0);  // mm/s²
  Eigen::Vector3d predicted;
  for (int f = 0; f < 400; ++f) {
    const double time = f * s.dt;
    predicted = filter.Predict(gain.Transition());
    const Eigen::Vector3d p = 0.5 * a * time * time, v = a * time;
    filter.Update(gain, p, v, a);
  }
  const double next = 400 * s.dt;
  EXPECT_LT((predicted - 0.5 * a * (next - s.dt) * (next - s.dt)).norm(), 1e-6);
}

}  // namespace
}  // namespace gapfill::gomes
