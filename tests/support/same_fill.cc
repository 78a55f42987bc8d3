#include "same_fill.h"

#include <cstring>
#include <tuple>

#include "gtest/gtest.h"

namespace gapfill::testing {

void ExpectIdenticalTrials(const Trial& e, const Trial& a) {
  ASSERT_EQ(e.markers(), a.markers());
  ASSERT_EQ(e.frames, a.frames);
  EXPECT_EQ(e.labels, a.labels);
  EXPECT_EQ(e.file_labels, a.file_labels);
  EXPECT_EQ(e.rate, a.rate);
  EXPECT_EQ(e.units, a.units);
  EXPECT_EQ(e.first_frame, a.first_frame);
  ASSERT_EQ(e.state.size(), a.state.size());
  std::size_t differing = 0;
  for (std::size_t s = 0; s < e.state.size(); ++s) {
    if (e.state[s] != a.state[s]) ++differing;
    for (int k = 0; k < 3; ++k)
      if (std::memcmp(&e.xyz[s * 3 + k], &a.xyz[s * 3 + k], sizeof(double)) != 0) {
        if (++differing <= 5)
          ADD_FAILURE() << "sample " << s << " axis " << k << ": " << e.xyz[s * 3 + k] << " vs " << a.xyz[s * 3 + k];
      }
  }
  EXPECT_EQ(differing, 0u) << "samples differ in state or bits";
}

void ExpectSameFill(const FillResult& other, const FillResult& whole) {
  ExpectIdenticalTrials(whole.trial, other.trial);
  const FillReport &a = other.report, &b = whole.report;
  EXPECT_EQ(std::tie(a.method, a.samples_missing, a.samples_filled, a.cancelled, a.notes),
            std::tie(b.method, b.samples_missing, b.samples_filled, b.cancelled, b.notes))
      << "report (method, samples missing, samples filled, cancelled, notes)";
  ASSERT_EQ(a.gaps.size(), b.gaps.size());
  for (std::size_t i = 0; i < a.gaps.size(); ++i) {
    EXPECT_TRUE(a.gaps[i].gap == b.gaps[i].gap);
    EXPECT_EQ(a.gaps[i].status, b.gaps[i].status);
    EXPECT_EQ(a.gaps[i].filled_samples, b.gaps[i].filled_samples);
    EXPECT_EQ(a.gaps[i].reason, b.gaps[i].reason);
    EXPECT_EQ(a.gaps[i].method, b.gaps[i].method);
    EXPECT_EQ(std::memcmp(&a.gaps[i].estimated_error_mm, &b.gaps[i].estimated_error_mm, sizeof(double)), 0)
        << "gap " << i << ": estimated error " << a.gaps[i].estimated_error_mm << " vs "
        << b.gaps[i].estimated_error_mm;
    ASSERT_EQ(a.gaps[i].sigma_mm.size(), b.gaps[i].sigma_mm.size()) << "gap " << i;
    if (!a.gaps[i].sigma_mm.empty())  // memcmp takes no null pointer, which an empty vector's data() may be
      EXPECT_EQ(std::memcmp(a.gaps[i].sigma_mm.data(), b.gaps[i].sigma_mm.data(),
                            a.gaps[i].sigma_mm.size() * sizeof(double)),
                0)
          << "gap " << i << ": σ differs";
  }
}

}  // namespace gapfill::testing
