// A synthetic full-body walker: the CMU 41-marker set driven by an articulated model, for tests, benchmarks and the
// page's demo trial. Portable (no files, no printing), so the CLI, the tests and a WASM build can share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gapfill/gaps.h"
#include "gapfill/trial.h"

namespace gapfill::synth {

struct WalkerOptions {
  std::size_t frames = 1200;  // 10 s at 120 Hz
  double rate = 120.0;        // frames per second
  std::uint64_t seed = 1;     // body proportions within ±6 %, cadence, gait phase, soft-tissue noise, gaps
};

// The 41 labels, CMU / Vicon "Full Body Model" naming (the set of the paper's CMU and HDM05 trials): head LFHD RFHD
// LBHD RBHD; trunk C7 T10 CLAV STRN RBAC; arms [LR]SHO UPA ELB FRM WRA WRB FIN; pelvis [LR]FWT [LR]BWT;
// legs [LR]THI KNE SHN ANK HEE TOE MT5. UPA/FRM/THI/SHN are the segment (wand/cluster) markers.
const std::vector<std::string>& WalkerLabels();

// A person walking along +X at about 1.0-1.35 m/s (stride 1.25 m ± 11 %, 1.1 s ± 6 % per gait cycle): mm, Z up,
// ground at Z = 0, every sample measured. The model: pelvis, trunk, head, two 3-segment arms and two 3-segment
// legs with fixed segment lengths. Each foot follows the gait cycle (heel rocker, foot flat, heel rise and toe
// rocker to toe-off at 62 %, minimum-jerk swing to the next heel strike), so a stance foot never slides; the legs
// reach it by two-link inverse kinematics, and the pelvis is as high as both legs allow (the vertical bob of
// walking). Pelvis rotation and lateral sway, trunk lean and counter-rotation, arm swing opposite to the legs.
// Markers sit at fixed offsets from their segment plus smooth soft-tissue motion (1-2 mm) and 0.2 mm white noise.
// Deterministic for options.seed (up to the last bits of the platform's sin/cos/exp). Throws
// Error(kInvalidOptions) for frames outside [1, 10^6] or a rate outside (0, 10000] Hz.
Trial MakeWalker(const WalkerOptions& options);

// Realistic occlusion gaps: markers that bodies and arms hide (wrists, hands, waist, heels, toes, elbows, back),
// log-uniform lengths from 3 frames up to min(240, frames / 5), about one gap per 150 frames (at least 3): the
// first gap touches frame 0, the second and third hide both wrist markers of one arm over overlapping frames, the
// rest fall anywhere (they may touch or merge with others). Returns the gaps made (FindGaps afterwards may merge
// touching ones). Deterministic for the seed. Throws Error(kInvalidOptions) for a trial of fewer than 20 frames
// or without the walker's labels.
std::vector<Gap> AddOcclusionGaps(Trial& trial, std::uint64_t seed);

// Adds technical cluster markers until the trial has `markers` markers (for big-trial runs: the walker has 41).
// Each extra marker is fixed to one of 11 body segments, in the frame of three of that segment's markers
// (origin at their centroid, axes by Gram-Schmidt), at a seeded offset 40-90 mm from the centroid, plus 0.2 mm
// white noise: so it moves rigidly with its segment as a real cluster marker does. Labels "<segment><n>", e.g.
// "LSHANK1", "PELVIS3"; the segments take turns. A sample is missing when one of its three markers is.
// Throws Error(kInvalidOptions) when `markers` is below the trial's count or above 1000, or the trial lacks the
// walker's labels.
void AddClusterMarkers(Trial& trial, std::size_t markers, std::uint64_t seed);

}  // namespace gapfill::synth
