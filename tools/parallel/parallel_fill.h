// Fill() on several threads of this machine: gomes2021's split (split_fill.h: the two passes and the parts of
// each) run as jobs on std::thread and fused, and auto's candidate fills run as jobs (fill.h, JobRunner), bit for
// bit what Fill() returns. Native only: the WASM build has no threads (the page runs the same split in workers,
// wasm/split_fill.js), so this lives in tools/, not in core.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "gapfill/fill.h"
#include "gapfill/split_fill.h"
#include "gapfill/trial.h"

namespace gapfill {

// A job: one pass over some parts (indices into SplitFill::parts()).
struct SplitJob {
  PassDirection direction = PassDirection::kForward;
  std::vector<std::size_t> parts;  // ascending
  std::size_t weight = 0;          // the parts' gap samples (at least 1 each): the job's share of the work
};

// The jobs of a split: each needed pass gives one job per part, or, with more parts than `per_pass`, its parts
// packed into `per_pass` jobs of about equal weight (largest part first into the lightest job). Heaviest first, so
// that threads taking the next job as they finish the last end within a light job of each other. The same rule
// as wasm/split_fill.js's splitJobs.
std::vector<SplitJob> SplitJobs(const SplitFill& split, std::size_t per_pass);

// The number of threads `threads` stands for: itself, or when 0 the machine's cores (at least 1).
unsigned ThreadCount(unsigned threads);

// A JobRunner (gapfill/fill.h) on up to `threads` threads (0: the cores), the calling thread one of them: each
// thread takes the heaviest job not yet started (ties: the lower index) as it finishes its last. Progress is
// forwarded under a lock; once it returns false or a job throws, no further job starts.
bool RunJobsOnThreads(unsigned threads, const std::vector<double>& weights, const Job& job,
                      const ProgressFn& progress);
JobRunner ThreadedJobRunner(unsigned threads);

// What Fill(trial, options, progress, calibration) returns, computed on up to `threads` threads (0: the cores).
// One thread: Fill() itself, on this thread. Methods other than gomes2021: Fill() with ThreadedJobRunner(threads),
// which runs the method's independent pieces at once (auto's candidate fills; the other methods have none).
// gomes2021 with fewer than two jobs: Fill() itself. Otherwise the jobs of SplitJobs(split, 4 · threads) go to
// RunJobsOnThreads, then are fused (FuseFillPasses). Progress is called on the calling thread's behalf from
// whichever thread advanced (serialised, never two at once); returning false stops every thread after its current
// frame and gives Fill()'s cancelled result (the input unchanged). report.seconds is the wall time of the whole call.
// Throws what Fill() throws.
FillResult ParallelFill(const Trial& trial, const FillOptions& options, unsigned threads,
                        const ProgressFn& progress = {}, const Trial* calibration = nullptr);

}  // namespace gapfill
