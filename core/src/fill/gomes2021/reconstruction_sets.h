// gomes2021, §3.2.1: the reconstruction markers R_i(f) ⊆ A_i of each missing marker at a frame, and which missing
// markers are solved together in one joint problem (§3.2.2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gapfill::gomes {

// What a marker is at the frame being filled, within one pass.
enum class MarkerAt : std::uint8_t {
  kKnown,        // measured at this frame
  kToEstimate,   // missing, and its filter has started in this pass: it is estimated at this frame
  kUnavailable,  // missing, and not estimable in this pass (no valid sample yet in the pass direction)
};

struct ReconstructionSet {
  std::size_t marker = 0;             // i
  std::vector<std::size_t> markers;   // R_i(f), in the order of A_i
  bool may_include_missing = false;   // condition 2 of §3.2.1 held (A_i has four or fewer non-missing markers)
};

// R_i(f) (§3.2.1). Condition 1: A_i has more than four markers known at f → R_i(f) = those. Condition 2
// (otherwise): R_i(f) = A_i, less the unavailable markers (a marker with no estimate in this pass can contribute
// nothing; with every marker estimable this is exactly A_i, as in the paper).
ReconstructionSet SelectReconstructionMarkers(std::size_t marker, const std::vector<std::size_t>& auxiliary,
                                              const std::vector<MarkerAt>& at);

// The independent problems of a frame (§3.2.2): a condition-1 marker alone; condition-2 markers together when they
// are "included in each other's set of reconstruction markers" (j ∈ R_i(f) and i ∈ R_j(f)), transitively. A
// missing marker named by a set but not linked back stays a constant of that problem (its estimate if already
// solved at this frame, else its UKF prediction). Groups are listed condition-1 first, then by their smallest
// member; members ascending. `sets` holds one set per marker to estimate, in any order.
std::vector<std::vector<std::size_t>> JointProblems(const std::vector<ReconstructionSet>& sets);

}  // namespace gapfill::gomes
