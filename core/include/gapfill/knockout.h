// Artificial gaps for measuring accuracy: the gap generator of the paper, §4.2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/trial.h"

namespace gapfill {

// SplitMix64 (Steele, Lea & Flood 2014): the deterministic generator of knockouts and of the synthetic walker.
// Integer-only draws, so a seed gives the same numbers natively, in WASM and with any standard library (unlike
// std::uniform_int_distribution).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next();
  std::uint64_t Below(std::uint64_t n);  // uniform in [0, n), n > 0, without modulo bias
  double Uniform();                      // uniform in [0, 1), 53 random bits

 private:
  std::uint64_t state_;
};

enum class GapPlacement { kMiddle, kEdge };  // kMiddle: two non-overlapping gaps away from the ends;
                                             // kEdge: one gap touching the first or the last frame
std::string_view GapPlacementName(GapPlacement placement);  // "middle", "edge"

struct KnockoutSpec {
  std::size_t length = 60;          // frames per gap (§4.2: 60, 120, 240, 600 at 120 Hz)
  std::size_t markers = 1;          // how many markers lose the gap(s) (§4.2: 1, 2, 4, ..., 14)
  GapPlacement placement = GapPlacement::kMiddle;
  std::uint64_t seed = 1;
};

// One removed frame range [first, last] (inclusive, 0-based frame indices); every chosen marker loses all of it.
struct KnockoutWindow {
  std::size_t first = 0, last = 0;
  bool operator==(const KnockoutWindow& o) const { return first == o.first && last == o.last; }
};

// mask[f * markers + m] is 1 where a measured sample was removed.
struct KnockoutMask {
  std::size_t frames = 0, markers = 0;
  std::vector<std::uint8_t> removed;
  std::vector<std::size_t> marker_indices;  // the markers chosen, ascending
  // What Knockout() did, for reports and for reproducing a run; empty for a mask read from elsewhere that does
  // not say. `labels` are the trial's labels of marker_indices (checked against the trial by the CLI's eval).
  std::vector<KnockoutWindow> windows;      // ascending, non-overlapping
  std::vector<std::string> labels;
  KnockoutSpec spec;

  std::size_t removed_samples() const;
};

// Removes samples from `trial` as `spec` says (only measured samples are removed). Deterministic for a seed on
// every platform and standard library (its own SplitMix64 generator, integer arithmetic only).
//  - kMiddle: two windows of spec.length frames, neither touching the first or last frame, separated by at least
//    one frame (so they stay two gaps), placed uniformly at random over all such pairs; the same spec.markers
//    markers lose both windows (§4.2 "two non-overlapping gaps ... markers randomly selected").
//  - kEdge: one window of spec.length frames at the start or at the end (side chosen at random).
// Markers are chosen uniformly among those measured (SampleState::kMeasured) throughout the window(s) and in the
// frame just before and just after each window, so the truth of every removed sample is known and each removed
// run is a gap of exactly spec.length frames (it cannot merge with a gap the trial already had). If fewer than spec.markers markers qualify for the drawn placement,
// new placements are drawn (a bounded number of times, deterministically).
// Throws Error(kInvalidOptions) when spec.length or spec.markers is 0, the trial is too short or has too few
// markers for the spec, or no placement with enough fully measured markers was found; the message says which.
KnockoutMask Knockout(Trial& trial, const KnockoutSpec& spec);

// The fewest frames a trial needs for a knockout of `length` frames: 2 · length + 3 in the middle (two gaps, one
// frame between them and one at each end), length + 1 at an edge.
std::size_t KnockoutMinimumFrames(std::size_t length, GapPlacement placement);

// A well-mixed seed for one run of a benchmark grid: the same (base, trial name, length, markers, combination)
// always gives the same seed, independent of the order in which trials are listed.
std::uint64_t KnockoutSeed(std::uint64_t base, std::string_view trial_name, std::size_t length,
                           std::size_t markers, std::size_t combination);

// JSON of the form
//   {"format": "gapfill-knockout-mask", "version": 1, "frames": F, "markers": M,
//    "placement": "middle", "length": L, "count": N, "seed": "S",
//    "marker_indices": [...], "labels": [...], "windows": [[first, last], ...],
//    "removed": [{"marker": m, "first": f0, "last": f1}, ...]}
// `removed` (runs of removed samples, by marker then frame) is what defines the mask; the rest describes how it
// was made. The seed is a string because JSON numbers do not hold 64-bit integers exactly.
std::string MaskToJson(const KnockoutMask& mask);

// Parses MaskToJson's output (with nlohmann/json). Throws Error(kInvalidInput) on malformed JSON or text that is
// not UTF-8 (the library's reason and the byte offset), a member given twice, nesting deeper than 16, a missing,
// unknown or mistyped member, runs outside frames × markers, or dimensions above 2^27 samples (so a corrupt file
// cannot make it allocate gigabytes); the message names the member or element (removed[3], windows[0]). The
// second form also requires the mask's frames and markers to equal `expected_frames` and `expected_markers` (the
// trial it will be applied to) before allocating anything.
KnockoutMask MaskFromJson(const std::string& json);
KnockoutMask MaskFromJson(const std::string& json, std::size_t expected_frames, std::size_t expected_markers);

// Applies a mask to a trial (e.g. one read from a file): every masked sample becomes missing. Throws
// Error(kInvalidInput) when the dimensions differ or a masked sample is not measured in `trial` (naming it).
void ApplyMask(Trial& trial, const KnockoutMask& mask);

}  // namespace gapfill
