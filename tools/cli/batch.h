// gapfill fill over many files (batch.cc), and the -j option it shares with the one-file fill.
#pragma once

#include "cli.h"
#include "gapfill/fill.h"

namespace gapfill::cli {

// -j N: threads (0 or absent: one per core). Usage() outside [0, 1024].
unsigned JobsOption(const Args& args);

// Whether `gapfill fill` was asked for a batch: several inputs, a folder among them, or -o naming a folder (an
// existing one, or ending in '/'). Usage() for batch-only options without a batch, --report with one, and a bad -j.
bool IsBatch(const Args& args);

// Runs the batch with validated options; returns kOk when every file was filled completely, kIncomplete otherwise.
int FillBatch(const Args& args, const FillOptions& options);

}  // namespace gapfill::cli
