// One check for "these two fills are the same": used wherever a fill is run another way (split, fused, on
// threads) and must give Fill()'s result bit for bit.
#pragma once

#include "gapfill/fill.h"

namespace gapfill::testing {

// `other` is `whole` bit for bit: coordinates (memcmp), sample states and labels, and the report's method,
// counts, cancellation, notes and every gap's status, filled samples, reason and method.
void ExpectSameFill(const FillResult& other, const FillResult& whole);

}  // namespace gapfill::testing
