// Explaining a gomes2021 fill: for one missing sample of a trial, everything the filler used there, per
// pass direction, looked into while the real passes run (no second implementation of the method). Quantities are
// in the trial's units, frames 0-based, markers by index. docs/algorithm.md, "Explaining a fill", gives each one
// with its equation number and the readings chosen.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/gaps.h"
#include "gapfill/trial.h"

namespace gapfill {

using Point3 = std::array<double, 3>;

// Which of the paper's three principles a (re-)solve uses: 1 distances (Eq. 5), 2 movement (Eqs. 6–8),
// 3 spheres (Eq. 9).
struct Principles {
  bool p1 = true, p2 = true, p3 = true;
  int Mask() const { return (p1 ? 1 : 0) | (p2 ? 2 : 0) | (p3 ? 4 : 0); }  // 1..7; 0 = none
};

// j ∈ A_i (§3.1.1) with the statistics of d_ij that chose it: over the frames of the source (the calibration trial,
// else the trial) where both markers are present; population SD.
struct ExplainedAuxiliary {
  std::size_t marker = 0;
  double mean = 0.0, sd = 0.0;
};

// One term of principles 1 and 3 of the explained marker i: j ∈ R_i(f) with running statistics.
struct ExplainedDistance {
  std::size_t marker = 0;        // j
  Point3 position{};             // m_j(f) as used: measured, estimated earlier at f, its UKF prediction, or — when
                                 // j is solved jointly (`joint`) — its value at the solution
  bool joint = false;
  double mean = 0.0, sd = 0.0;   // μ_dij(f), σ_dij(f) (floored at ε), Eq. 5
  double distance = 0.0;         // d_ij at the estimate
  Point3 projection{};           // the estimate projected on the sphere |x − m_j| = μ_dij(f), Eq. 9
  double residual_p1 = 0.0;      // erf(z₁/√2), z₁ = (d_ij − μ)/σ, Eq. 5 (raw, before the loss)
  double residual_p3 = 0.0;      // (d_ij − μ)/μ, Eq. 9
};

// Principle 2 of the explained marker: the donor h and what it predicts.
struct ExplainedDonor {
  std::size_t marker = 0;                 // h
  Point3 velocity{};                      // v_h(f), units/s, finite difference in the pass direction
  double ratio_mean = 0.0, ratio_sd = 0.0;  // μ_vi/vh(f), σ_vi/vh(f) of ‖v_i‖/‖v_h‖ (Eqs. 6, 8)
  Point3 predicted{};                     // pp_i(f), Eq. 7
  double scale = 0.0;                     // s of Eq. 8 (with its floors, docs/algorithm.md)
  Point3 residual_p2{};                   // u·erf(‖u‖/(√2 s))/‖u‖, u = estimate − pp_i, Eq. 8 (raw)
};

// One pass (direction) at the explained frame.
struct ExplainedPass {
  std::vector<std::size_t> reconstruction_set;  // R_i(f) as selected (§3.2.1), in the order of A_i
  bool condition2 = false;                      // R_i(f) came from condition 2 (may include missing markers)
  std::vector<ExplainedDistance> reconstruction;  // the j of R_i(f) that have statistics (the terms)
  std::optional<ExplainedDonor> donor;          // none when principle 2 has no donor at this frame
  std::vector<std::size_t> joint;               // the other markers solved in the same problem
  Point3 ukf{};                                 // the UKF prediction, the initial guess (§3.2.2)
  std::vector<Point3> iterates;                 // the solver's accepted iterates of this marker, ukf first
  bool second_start_tried = false, second_start_won = false;  // the second start (docs/algorithm.md)
  bool kalman_only = false;                     // no residual at all: the prediction stands (§6.3)
  Point3 estimate{};                            // what this pass wrote at the frame
  double initial_cost = 0.0, final_cost = 0.0;  // ½ Σ ρ(‖block‖²) of the whole problem, at ukf and at the result
  // The frame re-solved with only some principles: index Principles::Mask(), from the same pass state (terms,
  // statistics, constants) and the same initial guess, by the same procedure as the pass. Empty where the subset
  // has no residual. subsets[7] equals `estimate` (unless the estimate was replaced by the prediction for being
  // non-finite).
  std::array<std::optional<Point3>, 8> subsets;
};

// The fusion across the gap (§4.3), one entry per frame first..last.
struct ExplainedFusion {
  std::vector<std::size_t> frames;
  std::vector<double> weight_backward;            // w of the backward estimate (1 − w forward); 0 or 1 where only
                                                  // one pass estimated the frame
  std::vector<std::optional<Point3>> forward, backward;
  std::vector<std::optional<Point3>> fused;       // the method's fill, which Fill() writes where its guard keeps
                                                  // it; empty where neither pass estimated it
};

struct Explanation {
  std::size_t marker = 0, frame = 0;
  Gap gap;                                        // the gap of `marker` containing `frame`
  std::vector<ExplainedAuxiliary> auxiliary;      // A_i, steadiest first
  std::optional<ExplainedPass> forward, backward; // empty when that pass does not serve this gap
  ExplainedFusion fusion;
  Point3 estimate{};                              // the fused value at `frame`: what Fill() writes there unless
                                                  // its guard leaves the sample (docs/algorithm.md, "What the data
                                                  // support"); not re-checked here
  std::optional<Point3> truth;                    // as passed
  std::optional<double> error_mm;                 // ‖estimate − truth‖ in mm, when truth is given
};

// Explains the fill of `trial` with `options` (method gomes2021; `calibration` as for Fill()) at the missing sample
// (marker, frame). `truth`, when known (a knocked-out sample), gives error_mm. Runs the two passes as far as this
// gap needs them (about the time of a fill). Throws Error(kInvalidOptions) when the options are invalid or name
// another method, the marker or frame is out of range, the sample is not missing, or its gap is not filled
// (longer than max_gap_frames, or a marker with no valid sample); the message names the marker and frame.
Explanation Explain(const Trial& trial, std::size_t marker, std::size_t frame, const FillOptions& options,
                    const Trial* calibration = nullptr, const std::optional<Point3>& truth = std::nullopt);

}  // namespace gapfill
