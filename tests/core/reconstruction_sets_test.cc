// R_i(f) and the joint problems (§3.2.1, §3.2.2), checked against the paper's Table 1.
#include "fill/gomes2021/reconstruction_sets.h"

#include "gtest/gtest.h"

namespace gapfill::gomes {
namespace {

using Markers = std::vector<std::size_t>;

// Table 1: markers 1–5 missing at f, a_thr = 6. Index 0 is unused so that indices read as in the paper.
struct Table1 {
  std::vector<MarkerAt> at = std::vector<MarkerAt>(18, MarkerAt::kKnown);
  std::vector<Markers> aux = std::vector<Markers>(18);
  Table1() {
    for (std::size_t m = 1; m <= 5; ++m) at[m] = MarkerAt::kToEstimate;
    aux[1] = {2, 6, 7, 8, 9, 10};
    aux[2] = {1, 6, 7, 8, 9, 10};
    aux[3] = {8, 9, 10, 11, 12, 13};
    aux[4] = {5, 14, 15, 16};
    aux[5] = {4, 17, 14, 15, 16};
  }
};

TEST(ReconstructionSets, ReproducesTable1) {
  const Table1 t;
  const Markers expected[] = {{}, {6, 7, 8, 9, 10}, {6, 7, 8, 9, 10}, {8, 9, 10, 11, 12, 13}, {5, 14, 15, 16},
                              {4, 17, 14, 15, 16}};
  const bool condition2[] = {false, false, false, false, true, true};
  for (std::size_t m = 1; m <= 5; ++m) {
    const ReconstructionSet r = SelectReconstructionMarkers(m, t.aux[m], t.at);
    EXPECT_EQ(r.marker, m);
    EXPECT_EQ(r.markers, expected[m]) << "R_" << m << "(f)";
    EXPECT_EQ(r.may_include_missing, condition2[m]) << "marker " << m;
  }
}

TEST(ReconstructionSets, Table1MarkersFourAndFiveFormOneJointProblem) {
  const Table1 t;
  std::vector<ReconstructionSet> sets;
  for (std::size_t m = 5; m >= 1; --m) sets.push_back(SelectReconstructionMarkers(m, t.aux[m], t.at));  // any order
  const std::vector<Markers> groups = JointProblems(sets);
  EXPECT_EQ(groups, (std::vector<Markers>{{1}, {2}, {3}, {4, 5}}));
}

TEST(ReconstructionSets, ExactlyFourKnownMarkersIsConditionTwo) {
  std::vector<MarkerAt> at(8, MarkerAt::kKnown);
  at[0] = at[5] = MarkerAt::kToEstimate;
  const ReconstructionSet four = SelectReconstructionMarkers(0, {1, 2, 3, 4, 5}, at);  // 4 known: not "more than 4"
  EXPECT_TRUE(four.may_include_missing);
  EXPECT_EQ(four.markers, (Markers{1, 2, 3, 4, 5}));
  const ReconstructionSet five = SelectReconstructionMarkers(0, {1, 2, 3, 4, 5, 6}, at);
  EXPECT_FALSE(five.may_include_missing);
  EXPECT_EQ(five.markers, (Markers{1, 2, 3, 4, 6}));
}

TEST(ReconstructionSets, UnavailableMarkersNeverJoinASet) {
  std::vector<MarkerAt> at(6, MarkerAt::kKnown);
  at[0] = MarkerAt::kToEstimate;
  at[2] = MarkerAt::kUnavailable;
  const ReconstructionSet r = SelectReconstructionMarkers(0, {1, 2, 3}, at);
  EXPECT_TRUE(r.may_include_missing);
  EXPECT_EQ(r.markers, (Markers{1, 3}));
}

TEST(ReconstructionSets, MarkersInEachOthersSetsAreSolvedTogetherTransitively) {
  std::vector<MarkerAt> at(10, MarkerAt::kKnown);
  for (std::size_t m : {0, 1, 2, 3}) at[m] = MarkerAt::kToEstimate;
  std::vector<ReconstructionSet> sets = {
      SelectReconstructionMarkers(0, {1, 5, 6}, at),     // 0 ↔ 1
      SelectReconstructionMarkers(1, {0, 2, 7}, at),     // 1 ↔ 0, 1 ↔ 2
      SelectReconstructionMarkers(2, {1, 8}, at),        // 2 ↔ 1
      SelectReconstructionMarkers(3, {0, 8, 9}, at),     // names 0, but 0 does not name 3: alone
  };
  EXPECT_EQ(JointProblems(sets), (std::vector<Markers>{{0, 1, 2}, {3}}));
}

}  // namespace
}  // namespace gapfill::gomes
