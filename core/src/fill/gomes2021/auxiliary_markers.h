// gomes2021, §3.1.1: the auxiliary markers A_i of each marker, those whose distance to it stays (roughly) constant.
#pragma once

#include <cstddef>
#include <vector>

#include "gapfill/trial.h"

namespace gapfill::gomes {

// For every marker i of `source`, A_i: the markers j whose distance d_ij has a standard deviation (population,
// ddof = 0, over the frames where both are present) strictly below `max_distance_sd` (in source's units: d_thr),
// lowest standard deviation first (ties: lower index first), at most `max_markers` of them (a_thr). A pair that
// shares fewer than two frames has no standard deviation and is never auxiliary. Deterministic; O(frames × pairs).
std::vector<std::vector<std::size_t>> FindAuxiliaryMarkers(const Trial& source, std::size_t max_markers,
                                                           double max_distance_sd);

}  // namespace gapfill::gomes
