// One check for "these two fills are the same", used wherever a fill is run another way (split, fused, on threads)
// and must give Fill()'s result bit for bit, and the check for "these two trials are the same" it is made of (a
// file written and read back, too).
#pragma once

#include "gapfill/fill.h"

namespace gapfill::testing {

// Same labels, file labels, rate, units, first frame, frames, states; coordinates bit-identical (memcmp, so -0 and
// NaN payloads count).
void ExpectIdenticalTrials(const Trial& expected, const Trial& actual);

// `other` is `whole` bit for bit: the trial (ExpectIdenticalTrials), and the report's method, counts,
// cancellation, notes and every gap's status, filled samples, reason, method, estimated error and σ (bits).
void ExpectSameFill(const FillResult& other, const FillResult& whole);

}  // namespace gapfill::testing
