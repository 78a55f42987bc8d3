// Real recordings with natural gaps (subjects walking out of the capture volume, whole-body drop-outs, occlusions):
// every method, through Fill() and back through the file's own format, writes only what the data support. No
// written sample lies outside the measured volume by more than 10 % of its diagonal, none is non-finite, and the
// report counts exactly the samples the written file holds.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "c3d_corpus.h"
#include "comparator_checks.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "gapfill/metrics.h"
#include "test_data.h"

namespace gapfill {
namespace {

// A recording has natural gaps when some marker it measures at least once is missing somewhere.
bool HasNaturalGaps(const Trial& t) {
  for (const Gap& g : FindGaps(t))
    if (g.length() < t.frames) return true;
  return false;
}

std::string Base(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

class NaturalGaps : public ::testing::TestWithParam<std::string> {};

TEST_P(NaturalGaps, WritesOnlyPlausibleSamplesAndReportsWhatItWrote) {
  const std::vector<std::string> files = testing::CorpusRecordings();
  if (files.empty()) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  FillOptions options;
  options.method = GetParam();
  std::size_t recordings = 0;
  for (const std::string& path : files) {
    const std::vector<std::uint8_t> bytes = testing::ReadFileBytes(path);
    Trial input;
    try {
      input = ReadTrial({bytes.data(), bytes.size()});
    } catch (const std::exception&) {
      continue;  // the corpus holds deliberately unreadable variants; their errors are tested elsewhere
    }
    if (input.markers() == 0 || !HasNaturalGaps(input)) continue;
    ++recordings;
    SCOPED_TRACE(Base(path));
    const FillResult filled = Fill(input, options);
    std::vector<std::uint8_t> written;
    try {
      written = WriteTrial(filled.trial, input.source.format);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "writing it back failed: " << e.what();
      continue;
    }
    const Trial back = ReadTrial({written.data(), written.size()});
    const VolumeCheck check = CheckAgainstVolume(input, back);
    EXPECT_EQ(check.non_finite, 0u);
    EXPECT_EQ(check.outside, 0u) << "worst " << check.worst_outside_mm << " mm outside a box of diagonal "
                                 << check.diagonal_mm << " mm";
    EXPECT_EQ(check.written, filled.report.samples_filled);
    std::size_t in_gaps = 0;
    for (const GapReport& g : filled.report.gaps) {
      in_gaps += g.filled_samples;
      std::size_t left = 0;
      for (const LeftStretch& s : g.left) left += s.last - s.first + 1;
      EXPECT_EQ(g.filled_samples + left, g.gap.length()) << "every frame of a gap is filled or left with a reason";
    }
    EXPECT_EQ(in_gaps, filled.report.samples_filled);
    std::printf("  %-45s %s: %zu of %zu missing samples written, worst %.0f mm outside (diagonal %.0f mm)\n",
                Base(path).c_str(), options.method.c_str(), filled.report.samples_filled,
                filled.report.samples_missing, check.worst_outside_mm, check.diagonal_mm);
  }
  EXPECT_GE(recordings, 10u) << "the shared data holds more recordings with natural gaps than were found";
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, NaturalGaps, ::testing::ValuesIn(testing::EveryMethodName()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace gapfill
