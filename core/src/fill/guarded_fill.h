// Internal: Fill()'s checks and guarantees, shared by Fill() (around a registered method) and FuseFillPasses()
// (around the fusion of split passes), so that both give the same result with the same promises.
#pragma once

#include "gapfill/fill.h"

namespace gapfill {

// Throws Error(kInvalidOptions) as Fill() does: when ValidateOptions fails or the calibration's labels differ.
void CheckFillRequest(const Trial& trial, const FillOptions& options, const Trial* calibration);

// Runs `run` on a copy of `input` (when it has gaps) with Fill()'s context, then enforces Fill()'s guarantees and
// builds its report: measured samples bit-identical, nothing non-finite written, max_gap_frames applied, one
// report entry per gap, and on cancellation the input unchanged. CheckFillRequest must have passed. `jobs` goes
// to the method's context (empty: RunJobsInOrder).
FillResult GuardedFill(const Trial& input, const FillOptions& options, const ProgressFn& progress,
                       const Trial* calibration, const FillMethod& run, const JobRunner& jobs = {});

}  // namespace gapfill
