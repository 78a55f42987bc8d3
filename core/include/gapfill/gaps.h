// Gaps: runs of missing samples of one marker.
#pragma once

#include <cstddef>
#include <vector>

#include "gapfill/trial.h"

namespace gapfill {

struct Gap {
  std::size_t marker = 0;
  std::size_t first = 0;  // 0-based frame index of the first missing frame
  std::size_t last = 0;   // inclusive
  std::size_t length() const { return last - first + 1; }
  bool operator==(const Gap& o) const { return marker == o.marker && first == o.first && last == o.last; }
};

// Whether `g` runs to the first or the last frame of a trial of `frames` frames: the marker's own samples then lie
// on one side of it only (or on none), and nothing measured after (before) it holds a fill to the marker.
inline bool RunsToAnEnd(const Gap& g, std::size_t frames) { return g.first == 0 || g.last + 1 >= frames; }

// Every run of kMissing samples, ordered by marker, then by first frame.
std::vector<Gap> FindGaps(const Trial& trial);

// Frames where every marker is present (measured or filled), ascending.
std::vector<std::size_t> CompleteFrames(const Trial& trial);

}  // namespace gapfill
