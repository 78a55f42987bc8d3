// Generated trials with known answers, so the suite means something on a bare clone.
#pragma once

#include <cstddef>
#include <cstdint>

#include "gapfill/trial.h"

namespace gapfill::testing {

// `markers` markers on a rigid body (a cluster of radius ~100 mm) that translates along a smooth curve and rotates
// about a tilted axis; every sample measured. Positions in mm, deterministic for a seed.
Trial RigidClusterTrial(std::size_t frames, std::size_t markers, double rate = 100.0, std::uint64_t seed = 1);

// One marker on a smooth curve (sums of sines), every sample measured.
Trial SmoothCurveTrial(std::size_t frames, double rate = 100.0);

// The same curve (marker 0, "CURVE") beside a second marker ("STILL", 2 m away, standing still) that is always
// measured, so that a gap of the curve is no whole-body drop-out: what a test of an interpolating method on a
// lone moving marker needs (Fill() fills frames where nothing at all is measured only across brief drop-outs).
Trial SmoothCurveBesideStillMarker(std::size_t frames, double rate = 100.0);

// Marks frames [first, last] of `marker` missing (coordinates set to 0).
void RemoveSamples(Trial& trial, std::size_t marker, std::size_t first, std::size_t last);

}  // namespace gapfill::testing
