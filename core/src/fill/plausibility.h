// Internal: the part of Fill()'s guard that keeps only what the data support (docs/algorithm.md, "What the data
// support"). Whatever a method wrote, a filled sample is kept only where
//  - it is finite;
//  - its frame holds a measured sample of some marker, or it lies in a whole-body drop-out of at most
//    dropout_interpolation_s with the marker's own samples on both sides; there it is replaced by the cubic
//    Hermite interpolation between them (never an extrapolation);
//  - it lies inside the box of every measured sample of the trial, widened by 10 % of the box's diagonal;
//  - where fewer than three of the marker's steadiest partners are measured in its frame (a sphere or a circle
//    of positions then passes their distances), or none of those measured has an allowed distance range at most
//    5 % of that diagonal wide (their distances then confine it to within that in no direction), and the method
//    estimated its error (σ, GapReport::sigma_mm), 2σ stays within that same 10 % of the diagonal: a sample whose
//    method says it may be that far off, with nothing measured to check it closely, is left, not written; and
//    where the method's σ is checked on the trial's data (MethodInfo::sigma_checked) and 2σ exceeds that margin,
//    no measured partner's distance leaves its measured range by more than twice the tolerance below;
//  - one of the marker's steadiest partners is measured in its frame, or it is at most partnerless_horizon_s
//    from the marker's own measured samples (nothing else then ties it to the body);
//  - its distances to the marker's steadiest partners that are measured in its frame stay within the range the
//    trial measured for them, widened by a tolerance; a sample is implausible when more than half of those
//    partners say so, or when one of them is outside by more than three tolerances;
//  - it is not a far mirror image of its position through its partners: of the triples of its steadiest partners
//    that the trial measured always on one side of it (by a margin), at most half of those measured in its frame
//    see it on the other, or it lies within 2.5 % of the volume's diagonal of one of those triples' planes;
//  - it is no farther from the marker's measured sample just before the gap (and just after it) than the marker
//    could travel in the frames between at plausibility_speed_factor × its fastest measured speed, plus a slack
//    for the step onto the gap;
//  - no two consecutive samples of the fill lie farther apart than twice that bound: a hole is cut around a jump
//    until the two sides could be joined at the bound;
//  - it is not in a stretch of the fill of at most 0.1 s with samples these rules left on both sides of it inside
//    the gap (the method reached it from the same state that failed on either side).
// The rest stays missing, each sample with its reason.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gapfill/fill.h"

namespace gapfill {

// Why the guard (or the method) left a missing sample, one code per sample.
enum class LeftCode : std::uint8_t {
  kNone = 0,         // filled (or measured)
  kMethod,           // the method did not fill it (its own reason)
  kNonFinite,        // the method's estimate was not finite
  kDropoutAtEnd,     // a frame of a whole-body drop-out at the trial's start or end: nothing to interpolate from
  kDropoutLong,      // a frame of a whole-body drop-out longer than dropout_interpolation_s
  kDropoutOneSided,  // a frame of a brief drop-out, but the marker has no sample on one side of it
  kOutsideVolume,
  kSigma,            // too few partners to check it, and the method's own σ puts 2σ beyond the volume's margin
  kSigmaLoose,       // partners measured, none with a range narrower than σ's bound, and σ beyond that bound
  kPartnerDistance,
  kSigmaAndPartner,  // σ beyond that bound, and a partner's distance beyond its range by twice its tolerance
  kMirrored,         // on the other side of most of its oriented partner triples (a mirror image)
  kNoPartner,        // none of the steadiest partners is measured there, beyond the extrapolation horizon
  kNoPartnerKnown,   // the marker has no partner (too few frames measured with any other), beyond the horizon
  kSpeed,
  kJump,             // two consecutive samples of the fill farther apart than twice the speed bound allows
  kIsland,           // a short stretch of the fill with samples left by the rules above on both sides
  kMaxGapFrames,
};

// The whole frames a span of `seconds` covers at `rate` Hz (a span of exactly k frames counts as k despite
// rounding): how the horizons and bounds given in seconds become frames.
std::size_t FramesIn(double seconds, double rate);

// Frames from f to the nearest measured sample of g's marker around the gap (the one before g.first or after
// g.last); `frames` (the trial's length) where the gap has no such side.
std::size_t FramesToOwnSamples(const Gap& g, std::size_t f, std::size_t frames);

// Rule 6's bound: the σ (mm) above which 2σ exceeds the margin of the trial's measured volume (10 % of its
// diagonal); infinite when nothing is measured.
double SigmaLimitMm(const Trial& input);

// Rule 2's margin (mm): 10 % of the diagonal of the trial's measured volume, twice rule 6's bound; infinite when
// nothing is measured.
double VolumeMarginMm(const Trial& input);

// The missing samples of `input` that these rules let no method write, whatever it estimates: 1 for each sample
// (frames × markers) in a whole-body drop-out at the trial's start or end or longer than dropout_interpolation_s,
// and, outside the brief drop-outs (which the interpolation may fill from the samples kept around them), for each
// sample of a frame where none of its marker's steadiest partners is measured that lies farther than
// partnerless_horizon_s from the marker's own samples (every sample, beyond that horizon, of a marker never
// measured or measured with the others on too few frames to know its partners); 0 elsewhere, measured samples
// included. What the other rules remove depends on the estimate, so a method may still leave a sample marked 0.
std::vector<std::uint8_t> BeyondTheData(const Trial& input, const FillOptions& options);

// The missing samples of `input` that its data check closely (frames × markers): 1 where at least three of the
// marker's steadiest partners are measured in the sample's frame whose allowed distance range (the range the trial
// measured, widened by the guard's tolerance) is at most 5 % of the measured volume's diagonal wide, the bound rule
// 6 puts on σ. A sample that passes their distances lies, along the direction to each, within that width of where
// the data allow it, up to a mirror image (which the orientation rule leaves where it is far); 0 elsewhere,
// measured samples included. auto lets such partners vouch for a sample only one candidate filled.
std::vector<std::uint8_t> PinnedByPartners(const Trial& input);

// The reason text of a code (kMethod has none: the method's reason is used).
std::string LeftCodeText(LeftCode code, const FillOptions& options);

// Appends `frame`, left for `reason`, to `left` (stretches in frame order): it extends the last stretch when that
// ends on the frame before with the same reason, and starts a new one otherwise. Fill()'s report, auto and the
// comparators build their stretches with it.
void ExtendLeft(std::vector<LeftStretch>& left, std::size_t frame, std::string reason);

// Applies the rules above to `out` (the method's result, its missing samples' states kFilled or kMissing and its
// measured samples those of `input`). `sigma_mm[i]` is the method's σ for the samples of `gaps[i]`
// (MethodContext::sigma_mm: empty, or one value in mm per frame of the gap, NaN where it estimated none); both are
// empty when the method estimates no σ. `codes` (frames × markers) receives the code of every sample the guard
// removed; samples it keeps or writes are left as they are. With `sigma_where_partners_loose` false, σ's bound is
// applied only where fewer than three partners are measured, not where they are measured but none confines the
// sample closely: auto guards its candidates so, and the guard then judges what auto wrote with auto's σ. A
// candidate's sample that only loose partners check may be far off, but it is also the evidence that another
// candidate there is (auto step 5: two candidates more than 100 mm apart write nothing); removed, it could not
// disagree.
void KeepPlausible(const Trial& input, const FillOptions& options, const std::vector<Gap>& gaps,
                   const std::vector<std::vector<double>>& sigma_mm, Trial& out, std::vector<LeftCode>& codes,
                   bool sigma_where_partners_loose = true);

}  // namespace gapfill
