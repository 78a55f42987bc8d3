#include "same_fill.h"

#include <cstring>

#include "gtest/gtest.h"

namespace gapfill::testing {

void ExpectSameFill(const FillResult& other, const FillResult& whole) {
  ASSERT_EQ(other.trial.xyz.size(), whole.trial.xyz.size());
  EXPECT_EQ(std::memcmp(other.trial.xyz.data(), whole.trial.xyz.data(), whole.trial.xyz.size() * sizeof(double)), 0)
      << "coordinates differ";
  EXPECT_TRUE(other.trial.state == whole.trial.state);
  EXPECT_EQ(other.trial.labels, whole.trial.labels);
  const FillReport &a = other.report, &b = whole.report;
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.samples_missing, b.samples_missing);
  EXPECT_EQ(a.samples_filled, b.samples_filled);
  EXPECT_EQ(a.cancelled, b.cancelled);
  EXPECT_EQ(a.notes, b.notes);
  ASSERT_EQ(a.gaps.size(), b.gaps.size());
  for (std::size_t i = 0; i < a.gaps.size(); ++i) {
    EXPECT_TRUE(a.gaps[i].gap == b.gaps[i].gap);
    EXPECT_EQ(a.gaps[i].status, b.gaps[i].status);
    EXPECT_EQ(a.gaps[i].filled_samples, b.gaps[i].filled_samples);
    EXPECT_EQ(a.gaps[i].reason, b.gaps[i].reason);
    EXPECT_EQ(a.gaps[i].method, b.gaps[i].method);
  }
}

}  // namespace gapfill::testing
