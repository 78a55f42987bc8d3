// pca: the low-rank reconstruction of Gløersen & Federolf 2016 ("Predicting Missing Marker Trajectories in Human
// Motion Data Using Marker Intercorrelations", PLoS ONE 11:e0152616), reconstruction strategy R2 (one marker at a
// time), which uses the whole trial and no temporal model, so it fills gaps at the start and end as well.
//
// For each marker i with gaps:
//  1. Neighbours. Markers with gaps of their own are dropped when they are distal (mean distance to i above
//     0.5 × the mean distance from i to all markers) or missing on any frame where i is missing; gap-free markers
//     always stay. The rows used are the frames where i and every kept marker are present (training, "N") and the
//     frames where i is missing (to reconstruct, "M").
//  2. Body frame. Each row is expressed relative to the mean position of the kept markers other than i on that
//     row, so the PCA sees posture rather than travel (the paper subtracts the mean trajectory of the gap-free
//     markers; see docs/algorithm.md, "Comparators" for why this generalises it).
//  3. Normalise each coordinate column by the training mean and standard deviation, then weight it by
//     w_k = exp(−d_ik² / (2σ²)), σ = 200 mm, d_ik the mean distance of marker k to i; i's own columns get the
//     missing-marker weight 0.02.
//  4. PCA of the training rows N and of N₀ (N with i's columns zeroed). Keep the first n components, n the larger
//     of the two counts whose cumulative share of the singular values reaches options.pca_variance (the authors'
//     MinCumSV, 0.99).
//  5. Reconstruct each gap row from its zeroed form m₀: its scores in the N₀ basis, changed to the N basis and
//     mapped back, x̂ = m₀ V₀ (V₀ᵀ V) Vᵀ; then undo the weights, the normalisation and the body frame.
//  6. σ per filled sample (MethodContext::sigma_mm): the reconstruction's RMS miss of the target on the training
//     frames, scaled up where the gap frame's zeroed row lies farther off the N₀ subspace than theirs did, or
//     farther along it than nearly all of theirs, whichever says more.
//  7. A frame whose σ puts 3σ beyond the margin of the guard's rule 2 (10 % of the measured volume's diagonal) is
//     left, however many partners are measured there: their distances do not pin down where pca put the marker,
//     and the reconstruction itself says it may be that far off (docs/algorithm.md, "pca", step 7).
// The authors' code multiplies the scores by T = Vᵀ V₀, the transpose of the change of basis V₀ᵀ V used here; the
// two agree when the bases match up to sign, which the small missing-marker weight arranges.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "comparator_util.h"
#include "fill/methods.h"
#include "fill/plausibility.h"

namespace gapfill {
namespace {

constexpr double kWeightScaleMm = 200.0;    // σ of the distance weights (the authors' WeightScale)
constexpr double kMissingMarkerWeight = 0.02;  // weight of the gapped marker's own columns (MMweight)
constexpr double kDistalThreshold = 0.5;    // relative to the mean distance to all markers (DistalThreshold)
constexpr std::size_t kMinTrainingFrames = 10;  // fewer complete frames give no usable covariance
// Step 7 leaves a frame where this many σ exceed the measured volume's margin. Three, not the two of the guard's
// rule 6: on the paper's knock-outs pca's samples whose 2σ lay within the margin and 3σ beyond it were 81–88 mm off
// at the median, against 7 mm for the rest (docs/algorithm.md, "pca", step 7).
constexpr double kRefusalSigmas = 3.0;
// Where V₀ spans every posture the neighbours can take (their offsets from their own centroid lose three degrees of
// freedom, so a few components often span the rest), a row's distance from the N₀ subspace is rounding, of order
// 1e-15 of the row's norm; where V₀ does not span them, the rows lie of order 1e-2 of it away (real recordings).
// Below this share of the training rows' RMS norm a distance is taken as rounding, so that σ does not follow the
// last bits of the arithmetic (they differ between builds, and with the position of the trial in the room).
constexpr double kRoundingShare = 1e-9;
// An eigenvalue of the zeroed covariance below this share of the largest is rounding of a zero one (the solver's
// error is of order 1e-16 of the largest): the direction has no spread to measure a score distance against.
constexpr double kZeroEigenvalueShare = 1e-12;
// The training rows' score distance that a gap frame must pass before its posture counts as beyond them: this
// quantile rather than the largest, so that one odd training frame (a swapped label, a spike) does not set it.
constexpr double kReachQuantile = 0.99;

// The columns of the leading eigenvectors of a covariance matrix, largest eigenvalue first, and the square roots of
// all its eigenvalues in the same order (the singular values of the data over √(rows − 1)).
struct Components {
  Eigen::MatrixXd vectors;
  Eigen::VectorXd singular;
};

Components Pca(const Eigen::MatrixXd& covariance) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  Components c;
  c.vectors = solver.eigenvectors().rowwise().reverse();  // Eigen sorts ascending
  c.singular = solver.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  return c;
}

// How many leading components reach `share` of the summed singular values (at least 1).
Eigen::Index ComponentsFor(const Eigen::VectorXd& singular, double share) {
  const double total = singular.sum();
  double sum = 0.0;
  for (Eigen::Index k = 0; k < singular.size(); ++k) {
    sum += singular(k);
    if (sum >= share * total) return k + 1;
  }
  return singular.size();
}

void ReasonForAll(MethodContext& ctx, const std::vector<std::size_t>& gap_indices, const std::string& reason) {
  for (std::size_t i : gap_indices) ctx.reasons[i] = reason;
}

void FillPca(Trial& trial, MethodContext& ctx) {
  const std::size_t markers = trial.markers();
  const double sigma = kWeightScaleMm / MillimetresPerUnit(trial.units);
  std::vector<std::vector<std::size_t>> gaps_of(markers);
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) gaps_of[ctx.gaps[i].marker].push_back(i);
  std::vector<std::size_t> gapped;  // the markers to fill: those with a gap in ctx.gaps
  for (std::size_t m = 0; m < markers; ++m)
    if (!gaps_of[m].empty()) gapped.push_back(m);
  // Which markers have gaps at all, from the trial itself: a caller may ask for a subset of the gaps (auto does),
  // and a marker missing somewhere must never be taken for a gap-free one.
  std::vector<bool> has_gaps(markers, false);
  for (std::size_t f = 0; f < trial.frames; ++f)
    for (std::size_t m = 0; m < markers; ++m)
      if (!trial.present(f, m)) has_gaps[m] = true;

  const double margin_mm = VolumeMarginMm(trial);
  comparators::PendingFills fills;
  for (std::size_t j = 0; j < gapped.size(); ++j) {
    const std::size_t target = gapped[j];
    if (!ctx.progress.Update(static_cast<double>(j) / gapped.size(), "pca reconstruction")) return;
    std::vector<std::size_t> missing_frames;
    for (std::size_t f = 0; f < trial.frames; ++f)
      if (!trial.present(f, target)) missing_frames.push_back(f);
    if (missing_frames.size() == trial.frames) {
      ReasonForAll(ctx, gaps_of[target], "the marker has no valid sample at all");
      continue;
    }

    // 1. Neighbours (R2: distal or overlapping gapped markers are dropped).
    std::vector<double> distance(markers);
    double distance_sum = 0.0;
    for (std::size_t k = 0; k < markers; ++k) {
      distance[k] = k == target ? 0.0 : comparators::MeanDistance(trial, target, k);
      if (std::isfinite(distance[k])) distance_sum += distance[k];
    }
    const double distal = kDistalThreshold * distance_sum / static_cast<double>(markers);
    std::vector<std::size_t> kept{target};
    for (std::size_t k = 0; k < markers; ++k) {
      if (k == target || !std::isfinite(distance[k])) continue;
      if (has_gaps[k]) {
        if (distance[k] > distal) continue;
        bool overlaps = false;
        for (std::size_t f : missing_frames)
          if (!trial.present(f, k)) { overlaps = true; break; }
        if (overlaps) continue;
      }
      kept.push_back(k);
    }
    if (kept.size() < 2) {
      ReasonForAll(ctx, gaps_of[target], "pca needs other markers present while this one is missing");
      continue;
    }
    std::vector<std::size_t> training;
    for (std::size_t f = 0; f < trial.frames; ++f) {
      bool all = true;
      for (std::size_t k = 0; k < kept.size() && all; ++k) all = trial.present(f, kept[k]);
      if (all) training.push_back(f);
    }
    if (training.size() < kMinTrainingFrames) {
      ReasonForAll(ctx, gaps_of[target],
                   "pca needs at least " + std::to_string(kMinTrainingFrames) +
                       " frames where the marker and its neighbours are all present (found " +
                       std::to_string(training.size()) + ")");
      continue;
    }

    // 2. Rows in the body frame: row r holds the kept markers' coordinates minus their centroid (target excluded).
    const Eigen::Index cols = static_cast<Eigen::Index>(3 * kept.size());
    auto centroid = [&](std::size_t f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (std::size_t k = 1; k < kept.size(); ++k) c += comparators::Position(trial, f, kept[k]);
      return Eigen::Vector3d(c / static_cast<double>(kept.size() - 1));
    };
    auto body_row = [&](std::size_t f) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(cols);
      const Eigen::Vector3d c = centroid(f);
      for (std::size_t k = 0; k < kept.size(); ++k)
        if (trial.present(f, kept[k]))
          row.segment<3>(static_cast<Eigen::Index>(3 * k)) = (comparators::Position(trial, f, kept[k]) - c).transpose();
      return row;
    };
    Eigen::MatrixXd n_rows(static_cast<Eigen::Index>(training.size()), cols);
    for (std::size_t r = 0; r < training.size(); ++r) n_rows.row(static_cast<Eigen::Index>(r)) = body_row(training[r]);

    // 3. Normalisation (population SD, as the authors' code) and distance weights.
    const Eigen::RowVectorXd mean = n_rows.colwise().mean();
    // Conditioning: a coordinate that varied less than the measurement error over the training frames carries no
    // information, and dividing by its tiny SD would turn any later movement into an enormous score (10^23 cm
    // fills); its SD is floored at ε (measurement_error_mm).
    const double eps = ctx.options.measurement_error_mm / MillimetresPerUnit(trial.units);
    Eigen::RowVectorXd sd = ((n_rows.rowwise() - mean).array().square().colwise().mean()).sqrt();
    for (Eigen::Index c = 0; c < cols; ++c) sd(c) = std::max(sd(c), eps);
    Eigen::RowVectorXd weight(cols);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const double w = k == 0 ? kMissingMarkerWeight
                              : std::exp(-distance[kept[k]] * distance[kept[k]] / (2.0 * sigma * sigma));
      weight.segment<3>(static_cast<Eigen::Index>(3 * k)).setConstant(w);
    }
    const Eigen::RowVectorXd scale = weight.cwiseQuotient(sd);  // normalised = (x − mean) · scale
    const Eigen::MatrixXd z = (n_rows.rowwise() - mean).array().rowwise() * scale.array();

    // 4. PCA of N and of N₀ (target columns, 0..2, zeroed: same covariance with those rows and columns zeroed).
    const Eigen::MatrixXd covariance = z.transpose() * z / static_cast<double>(training.size() - 1);
    Eigen::MatrixXd covariance_zeroed = covariance;
    covariance_zeroed.topRows<3>().setZero();
    covariance_zeroed.leftCols<3>().setZero();
    const Components full = Pca(covariance), zeroed = Pca(covariance_zeroed);
    const Eigen::Index keep = std::max(ComponentsFor(full.singular, ctx.options.pca_variance),
                                       ComponentsFor(zeroed.singular, ctx.options.pca_variance));
    const Eigen::MatrixXd v = full.vectors.leftCols(keep), v0 = zeroed.vectors.leftCols(keep);
    const Eigen::MatrixXd projector = v0 * (v0.transpose() * v) * v.transpose();  // cols × cols

    // 5. Reconstruct the frames of the target's gaps that were asked for (every kept marker is present there). A
    // reconstruction is a linear map of the frame's scores, so a frame far outside what the training frames span
    // maps far outside too: a frame whose reconstructed offset from the centroid exceeds twice the largest the
    // training frames had (plus ε) is refused, not written.
    double reach = 0.0;  // the largest |target − centroid| over the training frames
    for (Eigen::Index r = 0; r < n_rows.rows(); ++r) reach = std::max(reach, n_rows.row(r).head<3>().norm());
    Eigen::RowVectorXd mean_zeroed = mean;
    mean_zeroed.head<3>().setZero();
    // 6. Uncertainty (docs/algorithm.md, "pca", step 6): the same reconstruction of the target on the training frames,
    //    from their zeroed rows, misses the measured target by σ_train RMS; a gap frame whose neighbours' posture
    //    lies farther off the N₀ subspace than the training frames did on average (its residual r = |m₀ − m₀V₀V₀ᵀ|
    //    against their RMS r̄) is that much less like what was learnt, and so is one whose score distance t along it
    //    passes t₉₉, the 99th percentile of theirs: σ(f) = σ_train · max(1, r(f) / r̄, t(f) / t₉₉).
    const Eigen::MatrixXd to_target = projector.leftCols<3>();  // the target's columns of the reconstruction
    auto reconstruct = [&](const Eigen::RowVectorXd& m0) {
      const Eigen::RowVector3d x = m0 * to_target;
      return Eigen::Vector3d((mean.head<3>() + x.cwiseQuotient(scale.head<3>())).transpose());
    };
    auto off_subspace = [&](const Eigen::RowVectorXd& m0) {  // as the difference itself: |m0|² − |m0 V₀|² cancels
      return (m0 - (m0 * v0) * v0.transpose()).norm();
    };
    // The score distance of a row within the N₀ subspace: its scores m₀V₀ over their spread in the training rows,
    // √(Σₖ sₖ² / λₖ) (Hotelling's T², the Mahalanobis distance over the kept components). The residual above sees a
    // posture unlike the training ones in a direction they never took; this one sees a posture they took, taken
    // much farther (a knee bent 60° where the training frames bent it 10°), where the reconstruction, a linear map,
    // extrapolates what it learnt.
    Eigen::VectorXd inverse_spread = Eigen::VectorXd::Zero(keep);
    const double largest = zeroed.singular(0) * zeroed.singular(0);
    for (Eigen::Index k = 0; k < keep; ++k) {
      const double lambda = zeroed.singular(k) * zeroed.singular(k);
      if (lambda > kZeroEigenvalueShare * largest) inverse_spread(k) = 1.0 / lambda;
    }
    auto score_distance = [&](const Eigen::RowVectorXd& m0) {
      const Eigen::RowVectorXd scores = m0 * v0;
      return std::sqrt(scores.array().square().matrix().dot(inverse_spread));
    };
    std::vector<double> training_distance;
    training_distance.reserve(static_cast<std::size_t>(n_rows.rows()));
    double missed = 0.0, residual = 0.0, norm = 0.0;
    for (Eigen::Index r = 0; r < n_rows.rows(); ++r) {
      Eigen::RowVectorXd m0 = (n_rows.row(r) - mean_zeroed).cwiseProduct(scale);
      m0.head<3>().setZero();
      missed += (reconstruct(m0) - n_rows.row(r).head<3>().transpose()).squaredNorm();
      const double r0 = off_subspace(m0);
      residual += r0 * r0;
      norm += m0.squaredNorm();
      training_distance.push_back(score_distance(m0));
    }
    const double rows = static_cast<double>(n_rows.rows());
    const double sigma_train_mm = std::sqrt(missed / rows) * MillimetresPerUnit(trial.units);
    const double residual_rms = std::max(std::sqrt(residual / rows), kRoundingShare * std::sqrt(norm / rows));
    const double reach_rank = kReachQuantile * static_cast<double>(training_distance.size() - 1);
    const auto reach_at = training_distance.begin() + static_cast<std::ptrdiff_t>(reach_rank);
    std::nth_element(training_distance.begin(), reach_at, training_distance.end());
    const double score_reach = *reach_at;
    for (std::size_t gap_index : gaps_of[target]) {
      const Gap& g = ctx.gaps[gap_index];
      std::vector<double>& sigma_mm = ctx.sigma_mm[gap_index];
      sigma_mm.assign(g.length(), std::numeric_limits<double>::quiet_NaN());
      std::size_t refused = 0;
      std::vector<bool> unsure(g.length(), false);
      for (std::size_t f = g.first; f <= g.last; ++f) {
        const Eigen::RowVectorXd m0 = (body_row(f) - mean_zeroed).cwiseProduct(scale);  // target columns stay 0
        const Eigen::Vector3d body = reconstruct(m0);
        if (!(body.norm() <= 2.0 * reach + eps)) {
          ++refused;
          continue;
        }
        const double off = residual_rms > 0.0 ? off_subspace(m0) / residual_rms : 1.0;
        const double along = score_reach > 0.0 ? score_distance(m0) / score_reach : 1.0;
        const double s = sigma_train_mm * std::max({1.0, off, along});
        // 7. Where kRefusalSigmas σ exceed the margin the frame is left, whatever partners are measured there.
        if (kRefusalSigmas * s > margin_mm) {
          unsure[f - g.first] = true;
          continue;
        }
        fills.Add(f, target, body + centroid(f));
        sigma_mm[f - g.first] = s;
      }
      comparators::LeaveWithReason(ctx, gap_index, unsure,
                                   "pca: its own σ here (its miss on the training frames, scaled by how unlike "
                                   "them the neighbours' posture is) puts 3σ beyond 10 % of the measured volume's "
                                   "diagonal");
      if (refused > 0)
        ctx.reasons[gap_index] = "pca: the neighbours' posture in these frames lies outside what the training "
                                 "frames span, and the reconstruction would extrapolate (" +
                                 std::to_string(refused) + " frames refused)";
    }
  }
  fills.WriteTo(trial);
}

}  // namespace

MethodInfo PcaMethod() {
  return {"pca",
          "low-rank reconstruction from marker intercorrelations over the whole trial (Gløersen & Federolf 2016, "
          "strategy R2)",
          FillPca, true, true};
}

}  // namespace gapfill
