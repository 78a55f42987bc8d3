// The body as the data shows it: links ("bones") between markers that keep their distance, the up axis, and the
// space the markers occupy. No skeleton template and no labels: everything comes from the measured samples.
// docs/algorithm.md, "Bones and the up axis", gives the rules and why their thresholds are what they are.
//
//   Body body = FindBody(trial);
//   for (const Bone& b : body.bones) draw(b.a, b.b);        // warn when |now − b.length| > b.tolerance
//   rotate_view(body.up_axis);                               // 0 x, 1 y, 2 z
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "gapfill/trial.h"

namespace gapfill {

struct Bone {
  std::size_t a = 0, b = 0;  // marker indices, a < b
  double length = 0.0;       // its usual length: the median of the measured distances, in the trial's units
  double tolerance = 0.0;    // a length farther than this from `length` is unusual for this link (trial units)
  double variation = 0.0;    // SD / mean of the measured distance: 0 for a rigid pair
};

struct BoneOptions {
  // A pair whose distance varies more than this (SD / mean over the frames where both are measured) is never
  // linked. 0.1: on the eleven shared full-body trials (five marker sets) the links chosen vary by 9.2 % at
  // most and every marker but a ghost finds one; markers far apart across joints (a hand and a hip) vary by
  // 15 % and more.
  double max_variation = 0.1;
  // The tree prefers the steadiest pairs, by SD + length_weight × mean distance: by SD / mean it would favour
  // long pairs that happen to move together (an arm and the opposite leg in a walk), by SD alone such pairs still
  // beat the markers either side of a shoulder; a bone is steady and short.
  double length_weight = 0.02;
  // Beyond the spanning tree, each marker's next most rigid partners are linked too, up to this many per marker,
  // while both ends have fewer than max_degree links and the pair varies at most extra_max_variation (markers
  // of one segment: under 5 % on the shared trials): a segment reads as a triangle or a chain, not a star.
  // An extra link is also at most extra_max_reach times as long as the longer of its ends' longest tree link:
  // two markers far apart can keep their distance by chance (a toe and a temple through a walk's stance).
  std::size_t extra_links = 2;
  double extra_max_variation = 0.05;
  double extra_max_reach = 1.5;
  std::size_t max_degree = 4;
  // Frames read (evenly spread over the trial): the distances' statistics settle long before, and the cost is
  // frames × markers² / 2.
  std::size_t max_frames = 600;
  // A pair needs this share of the frames read with both ends measured before its statistics count.
  double min_shared = 0.2;
  // tolerance = max(tolerance_sd × SD, tolerance_floor_mm): a filled end may move the link this much before
  // the page warns; the floor keeps a very rigid pair from warning at a millimetre of noise.
  double tolerance_sd = 3.0;
  double tolerance_floor_mm = 10.0;
};

struct Body {
  std::vector<Bone> bones;  // ordered by a, then b
  // Markers no link reaches (never measured, or nothing near them within max_variation), ascending.
  std::vector<std::size_t> unlinked;
  std::size_t components = 0;  // connected parts of the graph over the linked markers (1 for one body)
  int up_axis = 2;             // GuessUpAxis
  // The capture volume: per axis the 1st and 99th percentiles of every measured coordinate (trial units);
  // zeros when nothing is measured.
  std::array<double, 3> low{}, high{};
};

// The links: a minimum spanning tree over the marker pairs weighted by variation (pairs above max_variation or
// measured together too rarely left out), plus each marker's extra_links next most rigid partners under the
// degree cap. Each link's length is the median measured distance and its tolerance as BoneOptions says.
Body FindBody(const Trial& trial, const BoneOptions& options = {});

// The up axis (0 x, 1 y, 2 z), guessed from gravity. First the floor: markers never go below it, so along the
// vertical the lowest coordinates (1st percentile) lie near the lab's floor (−60 to 150 mm) while something
// stands well above it (99th percentile over 300 mm); a lab's origin is on the floor, usually mid-volume, so along
// a horizontal axis values go far negative. When exactly one axis looks like that, it is up. Otherwise (both
// or none do), along the vertical the body is tall while its lowest marker in each frame (a foot) stays at the
// floor; along a horizontal axis the body is narrow and walking moves its lowest point: up is the axis with the
// largest (median over frames of the markers' extent along it) minus (interquartile range over frames of the
// lowest marker's coordinate along it). The positive direction is taken as up (every lab system we read writes
// right-handed axes with up positive). 2 when fewer than three markers are ever measured together.
int GuessUpAxis(const Trial& trial);

}  // namespace gapfill
