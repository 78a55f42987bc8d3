// Accuracy of a fill against ground truth over knocked-out samples: the RMSE of the paper, §4.5.
#pragma once

#include <array>
#include <cstddef>

#include "gapfill/knockout.h"
#include "gapfill/trial.h"

namespace gapfill {

// §4.5 computes "the RMSE for each frame's pose, i.e. the sum of the squared error across the three axes of all
// missing markers ... considering only the frames with missing markers". Both readings are computed:
// per frame f with removed samples, e_f² = Σ over removed markers m of |filled − truth|², and
//  - rmse_pose_mm:   sqrt(mean over those frames of e_f²)                  (squared error summed over markers)
//  - rmse_marker_mm: sqrt(mean over removed samples of |filled − truth|²) (averaged per marker; the tables
//                    of docs/results.md and `gapfill bench` use this one, see docs/measuring.md)
// With one removed marker per frame the two are equal; with n markers in every removed frame,
// rmse_pose = sqrt(n) · rmse_marker.
struct Metrics {
  double rmse_pose_mm = 0.0;
  double rmse_marker_mm = 0.0;
  double max_error_mm = 0.0;         // largest |filled − truth| over the samples the fill estimated (0 if none)
  std::size_t samples = 0;           // removed samples
  std::size_t unfilled_samples = 0;  // removed samples the fill left missing (penalised as in §4.5)
  std::size_t frames = 0;            // frames with at least one removed sample
  // The squared error per axis (mm²) that replaces an unfilled sample's (§4.5): the largest squared error on that
  // axis over the samples this fill did estimate. When it estimated none, each unfilled sample instead gets, per
  // axis, its squared distance to the farthest face of the box spanned by the truth's markers at that frame (the
  // body's extent then; the whole trial's box if fewer than two markers are present): the worst an estimate on
  // the body could do. Then penalty_from_bounding_box is true and penalty_sq_mm2 is 0.
  std::array<double, 3> penalty_sq_mm2{0.0, 0.0, 0.0};
  bool penalty_from_bounding_box = false;
};

// Compares `filled` with `truth` over mask.removed; any sample of `filled` that is not kMissing counts as an
// estimate (a filled trial written to a file and read back has its filled samples as measured). Units of either
// trial are converted to mm. Throws Error(kInvalidInput) when the two trials or the mask differ in frames,
// markers or labels, when the mask removes no sample, or when it removes a sample the truth does not have.
Metrics Evaluate(const Trial& truth, const Trial& filled, const KnockoutMask& mask);

// Where the samples a fill wrote lie against the volume the trial measured: the samples missing in `input` and
// present in `output` (a file written and read back has its filled samples as measured), against the box of every
// present sample of `input`. What the guard of Fill() promises and the tests and benchmarks check.
struct VolumeCheck {
  std::size_t written = 0;      // samples missing in input and present in output
  std::size_t outside = 0;      // of those, outside the box by more than margin × its diagonal, or non-finite
  std::size_t non_finite = 0;
  double diagonal_mm = 0.0;     // of the box of input's present samples (0 when it has none)
  double worst_outside_mm = 0.0;  // the farthest a written sample lies outside the box (0 when none is)
};
// Throws Error(kInvalidInput) when the two trials differ in frames or markers.
VolumeCheck CheckAgainstVolume(const Trial& input, const Trial& output, double margin = 0.1);

}  // namespace gapfill
