// RMSE of a fill against ground truth (§4.5), with the paper's penalty for samples a method did not fill.
#include "gapfill/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gapfill/error.h"

namespace gapfill {
namespace {

// The box (mm) spanned by the truth's markers present at frame f: the body's extent at that instant. With fewer
// than two markers there, the box of every present sample of the trial instead, so it is not a single point.
void BoundingBox(const Trial& truth, std::size_t f, double mm, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  const std::size_t n = truth.markers();
  auto span = [&](std::size_t first, std::size_t last) {
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    std::size_t count = 0;
    for (std::size_t g = first; g <= last; ++g)
      for (std::size_t m = 0; m < n; ++m) {
        if (!truth.present(g, m)) continue;
        ++count;
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], truth.at(g, m)[k] * mm);
          hi[k] = std::max(hi[k], truth.at(g, m)[k] * mm);
        }
      }
    return count;
  };
  if (span(f, f) < 2) span(0, truth.frames - 1);
}

}  // namespace

Metrics Evaluate(const Trial& truth, const Trial& filled, const KnockoutMask& mask) {
  const std::size_t n = truth.markers();
  if (mask.frames != truth.frames || mask.markers != n || mask.removed.size() != truth.frames * n)
    throw Error(ErrorKind::kInvalidInput,
                "the mask is for " + std::to_string(mask.frames) + " frames x " + std::to_string(mask.markers) +
                    " markers, the truth has " + std::to_string(truth.frames) + " x " + std::to_string(n));
  if (filled.frames != truth.frames || filled.markers() != n)
    throw Error(ErrorKind::kInvalidInput,
                "the filled trial has " + std::to_string(filled.frames) + " frames x " +
                    std::to_string(filled.markers()) + " markers, the truth has " + std::to_string(truth.frames) +
                    " x " + std::to_string(n));
  for (std::size_t m = 0; m < n; ++m)
    if (filled.labels[m] != truth.labels[m])
      throw Error(ErrorKind::kInvalidInput, "marker " + std::to_string(m + 1) + " is " + filled.labels[m] +
                                                " in the filled trial but " + truth.labels[m] + " in the truth");

  const double truth_mm = MillimetresPerUnit(truth.units), filled_mm = MillimetresPerUnit(filled.units);
  Metrics out;
  // Pass 1: errors of the estimated samples, and the per-axis maxima that become the penalty.
  std::vector<std::array<double, 3>> sq(mask.removed.size());
  std::vector<bool> estimated(mask.removed.size(), false);
  std::size_t estimates = 0;
  for (std::size_t s = 0; s < mask.removed.size(); ++s) {
    if (!mask.removed[s]) continue;
    ++out.samples;
    if (truth.state[s] == SampleState::kMissing)
      throw Error(ErrorKind::kInvalidInput, "the mask removes marker " + truth.labels[s % n] + " at frame index " +
                                                std::to_string(s / n) + ", which the truth does not have");
    if (filled.state[s] == SampleState::kMissing) continue;
    const double* t = &truth.xyz[s * 3];
    const double* f = &filled.xyz[s * 3];
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const double d = f[k] * filled_mm - t[k] * truth_mm;
      sq[s][k] = d * d;
      finite = finite && std::isfinite(sq[s][k]);
    }
    if (!finite) continue;  // a non-finite estimate is no estimate
    estimated[s] = true;
    ++estimates;
    for (int k = 0; k < 3; ++k) out.penalty_sq_mm2[k] = std::max(out.penalty_sq_mm2[k], sq[s][k]);
    out.max_error_mm = std::max(out.max_error_mm, std::sqrt(sq[s][0] + sq[s][1] + sq[s][2]));
  }
  if (out.samples == 0) throw Error(ErrorKind::kInvalidInput, "the mask removes no sample");

  out.penalty_from_bounding_box = estimates == 0;

  // Pass 2: e_f² per frame (Σ over removed markers of the squared error), with unfilled samples penalised.
  double total = 0.0;  // Σ_f e_f² = Σ over removed samples of the squared error
  for (std::size_t f = 0; f < truth.frames; ++f) {
    double e_f2 = 0.0;
    bool any = false;
    std::array<double, 3> lo, hi;
    if (out.penalty_from_bounding_box) BoundingBox(truth, f, truth_mm, lo, hi);
    for (std::size_t m = 0; m < n; ++m) {
      const std::size_t s = f * n + m;
      if (!mask.removed[s]) continue;
      any = true;
      if (!estimated[s]) {
        ++out.unfilled_samples;
        for (int k = 0; k < 3; ++k) {
          if (out.penalty_from_bounding_box) {
            const double t = truth.xyz[s * 3 + k] * truth_mm;
            sq[s][k] = std::max((t - lo[k]) * (t - lo[k]), (hi[k] - t) * (hi[k] - t));
          } else {
            sq[s][k] = out.penalty_sq_mm2[k];
          }
        }
      }
      e_f2 += sq[s][0] + sq[s][1] + sq[s][2];
    }
    if (!any) continue;
    ++out.frames;
    total += e_f2;
  }
  out.rmse_pose_mm = std::sqrt(total / static_cast<double>(out.frames));
  out.rmse_marker_mm = std::sqrt(total / static_cast<double>(out.samples));
  if (out.penalty_from_bounding_box) out.penalty_sq_mm2 = {0.0, 0.0, 0.0};
  return out;
}

VolumeCheck CheckAgainstVolume(const Trial& input, const Trial& output, double margin) {
  if (input.frames != output.frames || input.markers() != output.markers())
    throw Error(ErrorKind::kInvalidInput, "the two trials differ in frames or markers");
  VolumeCheck out;
  const double mm = MillimetresPerUnit(input.units), out_mm = MillimetresPerUnit(output.units);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t s = 0; s < input.state.size(); ++s) {
    if (input.state[s] == SampleState::kMissing) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], input.xyz[3 * s + k] * mm);
      hi[k] = std::max(hi[k], input.xyz[3 * s + k] * mm);
    }
  }
  const bool has_box = lo[0] <= hi[0];
  if (has_box)
    out.diagonal_mm = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double allowed = margin * out.diagonal_mm;
  for (std::size_t s = 0; s < input.state.size(); ++s) {
    if (input.state[s] != SampleState::kMissing || output.state[s] == SampleState::kMissing) continue;
    ++out.written;
    const double* p = &output.xyz[3 * s];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      ++out.non_finite;
      ++out.outside;
      continue;
    }
    double beyond2 = 0.0;  // squared distance from the box
    for (int k = 0; k < 3; ++k) {
      const double v = p[k] * out_mm;
      const double d = has_box ? std::max({0.0, lo[k] - v, v - hi[k]}) : 0.0;
      beyond2 += d * d;
    }
    const double beyond = std::sqrt(beyond2);
    out.worst_outside_mm = std::max(out.worst_outside_mm, beyond);
    if (beyond > allowed) ++out.outside;
  }
  return out;
}

}  // namespace gapfill
