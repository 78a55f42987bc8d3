// Helpers for the text-format tests: bytes from strings, trials with awkward values, and comparisons of trials
// sample by sample (within a tolerance in the trial's units; bit for bit is same_fill.h's ExpectIdenticalTrials).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/trial.h"
#include "gtest/gtest.h"
#include "same_fill.h"  // ExpectIdenticalTrials

namespace gapfill::testing {

std::vector<std::uint8_t> Bytes(const std::string& text);
std::string Text(const std::vector<std::uint8_t>& bytes);

// A rigid-cluster trial with gaps at the start, middle and end of markers, one marker missing throughout, a
// duplicated file label, first frame 17 and a rate of 120 Hz; some coordinates set to values that stress number
// printing (negative zero, 1e-300, 123456789.123456789, 0.1 + 0.2).
Trial AwkwardTrial();

// How ExpectSameSamples matches file labels.
enum class LabelMatch { kSame, kSameWithoutSubject /* "Derrick:C7" == "C7" */, kNotCompared };

// Same frames and states, marker by marker in order, with labels as `labels` says; coordinates within `tolerance`,
// in `expected`'s units (actual is converted).
void ExpectSameSamples(const Trial& expected, const Trial& actual, double tolerance,
                       LabelMatch labels = LabelMatch::kSame);

// Runs `f`, which must throw gapfill::Error of `kind` with exactly `message`.
void ExpectError(const std::function<void()>& f, ErrorKind kind, const std::string& message);

}  // namespace gapfill::testing
