// The body from the data (bones.h): links that join markers which keep their distance, one connected sparse graph
// per body, usual lengths and tolerances in the trial's units, and the up axis guessed from gravity, on generated
// figures (whose segments are known from their labels) and on the shared full-body trials of five marker sets.
#include "gapfill/bones.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gapfill/formats.h"
#include "body_trial.h"
#include "synthetic.h"
#include "test_data.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

// The segment of a generated figure's marker: its label without the trailing number ("LSHANK2" → "LSHANK").
std::string SegmentOf(const std::string& label) { return label.substr(0, label.find_first_of("0123456789")); }

// Parent segment of each generated segment (tests/support/body_trial.cc's skeleton).
const std::map<std::string, std::string>& Parents() {
  static const std::map<std::string, std::string> p = {
      {"TORSO", "PELVIS"},       {"HEAD", "TORSO"},        {"LUPPERARM", "TORSO"},  {"LFOREARM", "LUPPERARM"},
      {"LHAND", "LFOREARM"},     {"RUPPERARM", "TORSO"},   {"RFOREARM", "RUPPERARM"}, {"RHAND", "RFOREARM"},
      {"LTHIGH", "PELVIS"},      {"LSHANK", "LTHIGH"},     {"LFOOT", "LSHANK"},     {"RTHIGH", "PELVIS"},
      {"RSHANK", "RTHIGH"},      {"RFOOT", "RSHANK"}};
  return p;
}

bool Adjacent(const std::string& s, const std::string& t) {
  const auto& p = Parents();
  return s == t || (p.count(s) && p.at(s) == t) || (p.count(t) && p.at(t) == s);
}

double MeasuredDistance(const Trial& t, std::size_t f, std::size_t a, std::size_t b) {
  const double* p = t.at(f, a);
  const double* q = t.at(f, b);
  return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

// Every marker linked, one connected graph, sparse, and no link varying beyond the threshold.
void ExpectOneSparseBody(const Trial& t, const Body& body, const BoneOptions& options = {}) {
  EXPECT_TRUE(body.unlinked.empty()) << body.unlinked.size() << " markers unlinked, the first " << t.labels[body.unlinked[0]];
  EXPECT_EQ(body.components, 1u);
  EXPECT_GE(body.bones.size(), t.markers() - 1);
  EXPECT_LE(body.bones.size(), 2 * t.markers()) << "a sparse graph: about two links per marker";
  std::vector<std::size_t> degree(t.markers(), 0);
  for (const Bone& b : body.bones) {
    EXPECT_LT(b.a, b.b);
    EXPECT_LE(b.variation, options.max_variation) << t.labels[b.a] << "–" << t.labels[b.b];
    ++degree[b.a], ++degree[b.b];
  }
  EXPECT_LE(*std::max_element(degree.begin(), degree.end()), options.max_degree + 2)
      << "only the spanning tree may exceed the degree cap, and it rarely needs to";
}

// The data cannot tell a joint from two segments that happen to move together (in the generated walk an upper
// arm swings in step with the head's nod), so a few links may skip a joint; nearly all follow the skeleton.
TEST(FindBody, LinksAGeneratedFigureMostlyWithinItsSegmentsAndAcrossItsJoints) {
  const Trial t = testing::BodyTrial(600);
  const Body body = FindBody(t);
  ExpectOneSparseBody(t, body);
  std::size_t along_skeleton = 0;
  for (const Bone& b : body.bones) along_skeleton += Adjacent(SegmentOf(t.labels[b.a]), SegmentOf(t.labels[b.b]));
  EXPECT_GE(along_skeleton, body.bones.size() * 85 / 100) << along_skeleton << " of " << body.bones.size();
  // Each segment's markers are linked to each other: every segment has a link inside it.
  std::set<std::string> linked_inside;
  for (const Bone& b : body.bones)
    if (SegmentOf(t.labels[b.a]) == SegmentOf(t.labels[b.b])) linked_inside.insert(SegmentOf(t.labels[b.a]));
  EXPECT_EQ(linked_inside.size(), 15u);
}

TEST(FindBody, GivesEachLinkItsMedianLengthAndATolerancePastItsNoise) {
  const Trial t = testing::BodyTrial(300);
  const Body body = FindBody(t);
  ASSERT_FALSE(body.bones.empty());
  for (const Bone& b : body.bones) {
    std::vector<double> d;
    for (std::size_t f = 0; f < t.frames; ++f) d.push_back(MeasuredDistance(t, f, b.a, b.b));
    std::sort(d.begin(), d.end());
    EXPECT_NEAR(b.length, d[d.size() / 2], 1e-9) << "300 frames are all read: the median of all of them";
    EXPECT_GE(b.tolerance, 10.0) << "the 10 mm floor";
    EXPECT_GE(b.tolerance, 3 * b.variation * b.length * 0.95);
    // The measured lengths themselves stay inside the tolerance in nearly every frame.
    const auto outside = std::count_if(d.begin(), d.end(), [&](double x) { return std::abs(x - b.length) > b.tolerance; });
    EXPECT_LE(outside, 3) << t.labels[b.a] << "–" << t.labels[b.b];
  }
}

TEST(FindBody, StatesToleranceInTheTrialsUnits) {
  Trial t = testing::RigidClusterTrial(200, 6);
  ConvertUnits(t, Units::kMetres);
  const Body body = FindBody(t);
  ExpectOneSparseBody(t, body);
  for (const Bone& b : body.bones) EXPECT_DOUBLE_EQ(b.tolerance, 0.010) << "10 mm floor, in metres";
}

TEST(FindBody, LeavesAMarkerThatMovesOnItsOwnOrIsNeverMeasuredUnlinked) {
  Trial t = testing::RigidClusterTrial(300, 5);
  Trial wide = MakeEmptyTrial({"A", "B", "C", "D", "E", "LOOSE", "GHOST"}, t.frames, t.rate, t.units);
  for (std::size_t f = 0; f < t.frames; ++f) {
    for (std::size_t m = 0; m < 5; ++m) {
      std::copy(t.at(f, m), t.at(f, m) + 3, wide.at(f, m));
      wide.state[wide.sample(f, m)] = SampleState::kMeasured;
    }
    // LOOSE swings 0.3–1.7 m away from the cluster: a distance that varies far beyond 10 %.
    const double* c = t.at(f, 0);
    const double r = 1000 + 700 * std::sin(0.05 * static_cast<double>(f));
    wide.at(f, 5)[0] = c[0] + r, wide.at(f, 5)[1] = c[1], wide.at(f, 5)[2] = c[2];
    wide.state[wide.sample(f, 5)] = SampleState::kMeasured;
  }
  const Body body = FindBody(wide);
  EXPECT_EQ(body.unlinked, (std::vector<std::size_t>{5, 6}));
  EXPECT_EQ(body.components, 1u);
  for (const Bone& b : body.bones) EXPECT_LT(b.b, 5u);
}

TEST(FindBody, FindsTheCaptureVolumeAndTheUpAxis) {
  const Trial t = testing::BodyTrial(600);
  const Body body = FindBody(t);
  EXPECT_EQ(body.up_axis, 2);
  for (int a = 0; a < 3; ++a) EXPECT_LT(body.low[a], body.high[a]);
  EXPECT_GT(body.high[2] - body.low[2], 1000.0) << "a standing figure is more than a metre tall";
}

// The generated figure (z up) with its axes permuted so that `up` is the vertical: x→?, keeping right-handedness.
Trial WithUpAxis(int up) {
  Trial t = testing::BodyTrial(600);
  for (std::size_t s = 0; s < t.state.size(); ++s) {
    double* p = &t.xyz[s * 3];
    const double x = p[0], y = p[1], z = p[2];
    if (up == 1) p[0] = y, p[1] = z, p[2] = x;   // z→y
    if (up == 0) p[0] = z, p[1] = x, p[2] = y;   // z→x
  }
  return t;
}

TEST(GuessUpAxis, FindsTheVerticalOfAGeneratedWalkerWhicheverAxisItIs) {
  EXPECT_EQ(GuessUpAxis(WithUpAxis(2)), 2);
  EXPECT_EQ(GuessUpAxis(WithUpAxis(1)), 1);
  EXPECT_EQ(GuessUpAxis(WithUpAxis(0)), 0);
}

TEST(GuessUpAxis, TakesTheFloorOfABodyLyingDownOverItsLength) {
  // 20 markers lying along Y (1.7 m long, up to 0.4 m above the floor), Z up; the lab's origin is mid-volume.
  const std::size_t frames = 100, markers = 20;
  std::vector<std::string> labels;
  for (std::size_t m = 0; m < markers; ++m) labels.push_back("M" + std::to_string(m));
  Trial t = MakeEmptyTrial(labels, frames, 100, Units::kMillimetres);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < markers; ++m) {
      double* p = t.at(f, m);
      p[0] = -900.0 + 3.0 * f + (m % 3) * 100.0, p[1] = -2000.0 + m * 85.0, p[2] = 20.0 + (m % 4) * 100.0 + (f % 7) * 20.0;
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  EXPECT_EQ(GuessUpAxis(t), 2);
  for (std::size_t s = 0; s < t.state.size(); ++s) {  // the same body with Y up (Y = Z before, Z = −Y before)
    double* p = &t.xyz[s * 3];
    const double y = p[1];
    p[1] = p[2], p[2] = -y;
  }
  EXPECT_EQ(GuessUpAxis(t), 1);
}

TEST(GuessUpAxis, SaysZWhenTooFewMarkersAreMeasured) {
  EXPECT_EQ(GuessUpAxis(MakeEmptyTrial({"A", "B"}, 50, 100, Units::kMillimetres)), 2);
}

// Shared trials whose up axis is known: OpenSim's TRCs are Y-up, the Vicon, Qualisys, OptiTrack (SOURCES.md: "Z is
// up") and CMU C3Ds Z-up; their marker sets are CMU's 41, Plug-in Gait, an ISB-style set and two OpenSim sets.
struct Known {
  const char* file;
  int up;
};
class SharedBody : public ::testing::TestWithParam<Known> {};

TEST_P(SharedBody, IsOneSparseConnectedBodyWithTheKnownUpAxis) {
  GAPFILL_REQUIRE_SHARED_FILE(path, GetParam().file);
  const Trial t = ReadTrial(testing::ReadFileBytes(path));
  const Body body = FindBody(t);
  ExpectOneSparseBody(t, body);
  EXPECT_EQ(body.up_axis, GetParam().up);
  EXPECT_EQ(GuessUpAxis(t), GetParam().up);
}

INSTANTIATE_TEST_SUITE_P(
    Trials, SharedBody,
    ::testing::Values(Known{"fullbody/cmu_85_02_jumptwist.c3d", 2}, Known{"fullbody/vicon_nexus26_pig_movement.c3d", 2},
                      Known{"fullbody/qualisys_qtm217_gait.c3d", 2}, Known{"fullbody/optitrack_tennis_serve.c3d", 2},
                      Known{"fullbody/opensim_gait2392_subject01_walk1.trc", 1},
                      Known{"fullbody/opensim_rajagopal_run.trc", 1}, Known{"fullbody/hdm05_mm_01-02_03.c3d", 2},
                      Known{"fullbody/mac_cortex8_jump.c3d", 2}));

}  // namespace
}  // namespace gapfill
