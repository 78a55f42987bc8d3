// Knockout (§4.2): placement, lengths, determinism, the mask file; and the synthetic walker it is tried on.
#include "gapfill/knockout.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "gapfill/error.h"
#include "gapfill/gaps.h"
#include "gtest/gtest.h"
#include "walker.h"

namespace gapfill {
namespace {

// frames × markers, every sample measured, coordinates (f, m, 0): knockout results depend only on the shape.
Trial FullTrial(std::size_t frames, std::size_t markers) {
  std::vector<std::string> labels;
  for (std::size_t m = 0; m < markers; ++m) labels.push_back("M" + std::to_string(m));
  Trial t = MakeEmptyTrial(labels, frames, 120.0, Units::kMillimetres);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < markers; ++m) {
      t.at(f, m)[0] = static_cast<double>(f);
      t.at(f, m)[1] = static_cast<double>(m);
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  return t;
}

std::string ErrorOf(Trial t, const KnockoutSpec& spec) {
  try {
    Knockout(t, spec);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    return e.what();
  }
  return "no error";
}

std::string JsonErrorOf(const std::string& json) {
  try {
    MaskFromJson(json);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    return e.what();
  }
  return "no error";
}

TEST(SplitMix64, MatchesTheReferenceSequence) {
  SplitMix64 rng(0);  // Vigna's splitmix64.c from state 0
  EXPECT_EQ(rng.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(rng.Next(), 0x06c45d188009454fULL);
}

TEST(Knockout, SameSeedGivesSameMaskAndPinnedValues) {
  KnockoutSpec spec{60, 4, GapPlacement::kMiddle, 7};
  Trial a = FullTrial(1000, 41), b = FullTrial(1000, 41);
  const KnockoutMask ma = Knockout(a, spec), mb = Knockout(b, spec);
  EXPECT_EQ(ma.removed, mb.removed);
  EXPECT_EQ(a.state, b.state);
  // Pinned so that every platform (native, WASM, other standard libraries) must draw the same mask.
  EXPECT_EQ(ma.marker_indices, (std::vector<std::size_t>{4, 12, 22, 29}));
  EXPECT_EQ(ma.windows, (std::vector<KnockoutWindow>{{562, 621}, {922, 981}}));
  spec.seed = 8;
  Trial c = FullTrial(1000, 41);
  EXPECT_NE(Knockout(c, spec).removed, ma.removed);
}

TEST(Knockout, MiddleGapsHaveTheLengthAvoidTheEndsAndStayTwoGaps) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Trial t = FullTrial(130, 6);  // 2 × 60 + 3 = 123 frames needed: little room, so the edges are exercised
    const KnockoutMask mask = Knockout(t, {60, 3, GapPlacement::kMiddle, seed});
    ASSERT_EQ(mask.windows.size(), 2u);
    const auto& w = mask.windows;
    EXPECT_EQ(w[0].last - w[0].first + 1, 60u);
    EXPECT_EQ(w[1].last - w[1].first + 1, 60u);
    EXPECT_GE(w[0].first, 1u);
    EXPECT_LE(w[1].last, 128u);
    EXPECT_GE(w[1].first, w[0].last + 2) << "seed " << seed;
    ASSERT_EQ(mask.marker_indices.size(), 3u);
    EXPECT_EQ(mask.removed_samples(), 2u * 60u * 3u);
    const auto gaps = FindGaps(t);
    ASSERT_EQ(gaps.size(), 6u);
    for (const Gap& g : gaps) {
      EXPECT_EQ(g.length(), 60u);
      EXPECT_TRUE(std::count(mask.marker_indices.begin(), mask.marker_indices.end(), g.marker));
    }
  }
}

TEST(Knockout, MiddlePlacementsCoverEveryStart) {
  std::set<std::size_t> firsts, seconds;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Trial t = FullTrial(14, 1);  // 2 × 5 + 3 = 13: starts s1 in {1, 2}, s2 in {7, 8}
    const KnockoutMask mask = Knockout(t, {5, 1, GapPlacement::kMiddle, seed});
    firsts.insert(mask.windows[0].first);
    seconds.insert(mask.windows[1].first);
  }
  EXPECT_EQ(firsts, (std::set<std::size_t>{1, 2}));
  EXPECT_EQ(seconds, (std::set<std::size_t>{7, 8}));
}

TEST(Knockout, NeverChoosesAMarkerWhoseRemovedRunWouldJoinAGapOfTheTrial) {
  int constrained = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Trial t = FullTrial(14, 2);  // windows start at 1 or 2, then 7 or 8
    t.state[t.sample(0, 0)] = SampleState::kMissing;  // marker 0 has a gap at frame 0
    t.at(0, 0)[0] = 0.0;
    const KnockoutMask mask = Knockout(t, {5, 1, GapPlacement::kMiddle, seed});
    if (mask.windows[0].first != 1) continue;
    ++constrained;
    EXPECT_EQ(mask.marker_indices, (std::vector<std::size_t>{1}));
    for (const Gap& g : FindGaps(t)) EXPECT_TRUE(g.length() == 5 || (g.marker == 0 && g.first == 0));
  }
  EXPECT_GT(constrained, 50);
}

TEST(Knockout, EdgeGapTouchesTheFirstOrTheLastFrame) {
  int starts = 0, ends = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    Trial t = FullTrial(500, 10);
    const KnockoutMask mask = Knockout(t, {120, 2, GapPlacement::kEdge, seed});
    ASSERT_EQ(mask.windows.size(), 1u);
    const KnockoutWindow w = mask.windows[0];
    EXPECT_EQ(w.last - w.first + 1, 120u);
    if (w.first == 0) ++starts;
    else if (w.last == 499) ++ends;
    else ADD_FAILURE() << "edge window " << w.first << "-" << w.last;
  }
  EXPECT_GT(starts, 20);
  EXPECT_GT(ends, 20);
}

TEST(Knockout, RemovesOnlyMeasuredSamplesOfMarkersMeasuredThroughout) {
  synth::WalkerOptions o;
  o.frames = 900;
  Trial walker = synth::MakeWalker(o);
  synth::AddOcclusionGaps(walker, 3);
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Trial t = walker;
    const KnockoutMask mask = Knockout(t, {120, 14, GapPlacement::kMiddle, seed});
    for (std::size_t s = 0; s < t.state.size(); ++s) {
      if (mask.removed[s]) {
        EXPECT_EQ(walker.state[s], SampleState::kMeasured);
        EXPECT_EQ(t.state[s], SampleState::kMissing);
      } else {
        EXPECT_EQ(t.state[s], walker.state[s]);
        EXPECT_EQ(t.xyz[s * 3], walker.xyz[s * 3]);
      }
    }
    for (std::size_t i = 0; i < mask.marker_indices.size(); ++i)
      EXPECT_EQ(mask.labels[i], walker.labels[mask.marker_indices[i]]);
  }
}

TEST(Knockout, RejectsImpossibleSpecsSayingWhy) {
  EXPECT_EQ(ErrorOf(FullTrial(100, 3), {0, 1, GapPlacement::kMiddle, 1}),
            "knockout (middle, 0 frames, 1 markers): the gap length must be at least 1 frame");
  EXPECT_EQ(ErrorOf(FullTrial(100, 3), {10, 0, GapPlacement::kMiddle, 1}),
            "knockout (middle, 10 frames, 0 markers): at least 1 marker must lose samples");
  EXPECT_EQ(ErrorOf(FullTrial(100, 3), {10, 4, GapPlacement::kMiddle, 1}),
            "knockout (middle, 10 frames, 4 markers): the trial has only 3 markers");
  EXPECT_EQ(ErrorOf(FullTrial(122, 3), {60, 1, GapPlacement::kMiddle, 1}),
            "knockout (middle, 60 frames, 1 markers): the trial has 122 frames; this needs at least 123 (two gaps, "
            "one frame between them and one at each end)");
  EXPECT_EQ(ErrorOf(FullTrial(60, 3), {60, 1, GapPlacement::kEdge, 1}),
            "knockout (edge, 60 frames, 1 markers): the trial has 60 frames; this needs at least 61 (one gap and one "
            "frame left)");
  Trial holes = FullTrial(200, 3);
  for (std::size_t f = 0; f < 200; f += 7) holes.state[holes.sample(f, 1)] = SampleState::kMissing;
  EXPECT_EQ(ErrorOf(holes, {20, 3, GapPlacement::kMiddle, 1}),
            "knockout (middle, 20 frames, 3 markers): no placement found where 3 markers are measured throughout the "
            "gap window(s) (tried 64 placements; the trial has too many missing samples)");
}

TEST(KnockoutSeed, DependsOnEveryInputButNotOnListOrder) {
  const std::uint64_t s = KnockoutSeed(1, "walk.c3d", 60, 4, 0);
  EXPECT_EQ(s, KnockoutSeed(1, "walk.c3d", 60, 4, 0));
  std::set<std::uint64_t> all{s, KnockoutSeed(2, "walk.c3d", 60, 4, 0), KnockoutSeed(1, "run.c3d", 60, 4, 0),
                              KnockoutSeed(1, "walk.c3d", 120, 4, 0), KnockoutSeed(1, "walk.c3d", 60, 2, 0),
                              KnockoutSeed(1, "walk.c3d", 60, 4, 1)};
  EXPECT_EQ(all.size(), 6u);
}

TEST(MaskJson, RoundTripsAndApplyMaskReproducesTheKnockout) {
  Trial t = FullTrial(400, 12);
  const Trial truth = t;
  const KnockoutMask mask = Knockout(t, {50, 5, GapPlacement::kMiddle, 0xfedcba9876543210ULL});
  const KnockoutMask back = MaskFromJson(MaskToJson(mask), 400, 12);
  EXPECT_EQ(back.removed, mask.removed);
  EXPECT_EQ(back.marker_indices, mask.marker_indices);
  EXPECT_EQ(back.labels, mask.labels);
  EXPECT_EQ(back.windows, mask.windows);
  EXPECT_EQ(back.spec.seed, 0xfedcba9876543210ULL);
  EXPECT_EQ(back.spec.length, 50u);
  EXPECT_EQ(back.spec.markers, 5u);
  Trial again = truth;
  ApplyMask(again, back);
  EXPECT_EQ(again.state, t.state);
  EXPECT_EQ(again.xyz, t.xyz);
}

TEST(MaskJson, RejectsMalformedInputSayingWhereAndWhat) {
  const std::string ok = MaskToJson(Knockout(*std::make_unique<Trial>(FullTrial(100, 2)), {10, 1, GapPlacement::kEdge, 1}));
  // Syntax: the JSON library's reason and the byte offset where it stopped.
  EXPECT_EQ(JsonErrorOf(ok.substr(0, 40)),
            "mask JSON: syntax error while parsing object key - unexpected end of input; expected string literal "
            "(at byte 40)");
  EXPECT_EQ(JsonErrorOf("{\"a\": \"unterminated"),
            "mask JSON: syntax error while parsing value - invalid string: missing closing quote; last read: "
            "'\"unterminated' (at byte 19)");
  EXPECT_EQ(JsonErrorOf("{\"labels\": [\"T\xeate\"]}"),
            "mask JSON: syntax error while parsing value - invalid string: ill-formed UTF-8 byte; last read: "
            "'\"T\xc3\xaat' (at byte 15)");  // the library stops at the byte after 0xEA; the message shows it as Latin-1
  EXPECT_EQ(JsonErrorOf("{\"format\": 1, \"format\": 2}"), "mask JSON: member \"format\" appears twice");
  EXPECT_EQ(JsonErrorOf(std::string(40, '[') + std::string(40, ']')), "mask JSON: nested too deeply");
  // Content: the member or the element (removed[i], windows[i]) and the rule it breaks.
  EXPECT_EQ(JsonErrorOf("[1, 2]"), "mask JSON: the mask must be a JSON object");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"x\"}"), "mask JSON: \"format\" must be \"gapfill-knockout-mask\"");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 10, \"markers\": 2, "
                        "\"removed\": [{\"marker\": 2, \"first\": 0, \"last\": 3}]}"),
            "mask JSON: removed[0]: marker 2 is not below markers = 2");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 10, \"markers\": 2, "
                        "\"removed\": [{\"marker\": 1, \"first\": 0, \"last\": 3}, {\"marker\": 1, \"first\": 5, \"last\": 10}]}"),
            "mask JSON: removed[1]: run 5-10 is not within 10 frames");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 10, \"markers\": 2, "
                        "\"windows\": [[0, 1.5]], \"removed\": []}"),
            "mask JSON: windows[0]: window last must be a non-negative integer, not 1.5");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 100000000, "
                        "\"markers\": 200, \"removed\": []}"),
            "mask JSON: 100000000 frames x 200 markers is more than the 2^27 samples a mask may have");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": -3, \"markers\": 2}"),
            "mask JSON: frames must be a non-negative integer, not -3");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 1e20, \"markers\": 2}"),
            "mask JSON: frames must be a non-negative integer, not 1e+20");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"version\": 1, \"frames\": 10000000000000000, \"markers\": 2}"),
            "mask JSON: frames = 10000000000000000 is too large");
  EXPECT_EQ(JsonErrorOf("{\"format\": \"gapfill-knockout-mask\", \"colour\": 1}"), "mask JSON: unknown member \"colour\"");
  try {
    MaskFromJson(ok, 101, 2);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "mask JSON: the mask is for 100 frames, the trial has 101");
  }
}

TEST(MaskJson, IsWrittenInGapfillsJsonLayout) {
  KnockoutMask mask;
  mask.frames = 10, mask.markers = 3;
  mask.removed.assign(30, 0);
  for (std::size_t f = 2; f <= 4; ++f) mask.removed[f * 3 + 1] = 1;
  mask.removed[9 * 3 + 2] = 1;
  mask.marker_indices = {1, 2};
  mask.labels = {"B", "T\xc3\xaate"};
  mask.windows = {{2, 4}};
  mask.spec = {3, 2, GapPlacement::kMiddle, 18446744073709551615ULL};
  EXPECT_EQ(MaskToJson(mask),
            "{\n  \"format\": \"gapfill-knockout-mask\",\n  \"version\": 1,\n  \"frames\": 10,\n  \"markers\": 3,\n"
            "  \"placement\": \"middle\",\n  \"length\": 3,\n  \"count\": 2,\n  \"seed\": \"18446744073709551615\",\n"
            "  \"marker_indices\": [1, 2],\n  \"labels\": [\"B\", \"T\xc3\xaate\"],\n  \"windows\": [[2, 4]],\n"
            "  \"removed\": [\n    {\"marker\": 1, \"first\": 2, \"last\": 4},\n    {\"marker\": 2, \"first\": 9, \"last\": 9}\n  ]\n}\n");
}

TEST(ApplyMask, RefusesToRemoveASampleTheTrialDoesNotHave) {
  Trial t = FullTrial(100, 2);
  const KnockoutMask mask = Knockout(t, {10, 1, GapPlacement::kEdge, 1});
  try {
    ApplyMask(t, mask);  // already removed
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("which the trial does not have as a measured sample"), std::string::npos);
  }
}

// ---- the synthetic walker (tools/synth) ---------------------------------------------------------------------

double Distance(const Trial& t, std::size_t f, const char* a, const char* b) {
  const double* p = t.at(f, *FindMarker(t, a));
  const double* q = t.at(f, *FindMarker(t, b));
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

TEST(SyntheticWalker, IsACompleteCmuStyleTrialDeterministicForASeed) {
  synth::WalkerOptions o;
  o.frames = 600;
  const Trial a = synth::MakeWalker(o), b = synth::MakeWalker(o);
  EXPECT_EQ(a.markers(), 41u);
  EXPECT_EQ(a.labels, synth::WalkerLabels());
  EXPECT_EQ(a.frames, 600u);
  EXPECT_EQ(a.rate, 120.0);
  EXPECT_EQ(a.units, Units::kMillimetres);
  EXPECT_NO_THROW(CheckTrial(a));
  EXPECT_EQ(MissingFraction(a), 0.0);
  EXPECT_EQ(a.xyz, b.xyz);
  o.seed = 2;
  EXPECT_NE(synth::MakeWalker(o).xyz, a.xyz);
}

TEST(SyntheticWalker, WalksForwardOnTheGroundWithRigidSegments) {
  synth::WalkerOptions o;
  o.frames = 1200;  // 10 s
  const Trial t = synth::MakeWalker(o);
  const std::size_t pelvis = *FindMarker(t, "LBWT"), heel = *FindMarker(t, "RHEE"), head = *FindMarker(t, "LFHD");
  const double speed = (t.at(1199, pelvis)[0] - t.at(0, pelvis)[0]) / (1199 / 120.0);  // mm/s
  EXPECT_GT(speed, 900.0);
  EXPECT_LT(speed, 1600.0);
  double heel_min = 1e9, heel_max = -1e9, head_min = 1e9, trunk_min = 1e9, trunk_max = -1e9;
  std::size_t heel_still = 0;
  for (std::size_t f = 0; f < t.frames; ++f) {
    heel_min = std::min(heel_min, t.at(f, heel)[2]);
    heel_max = std::max(heel_max, t.at(f, heel)[2]);
    head_min = std::min(head_min, t.at(f, head)[2]);
    const double d = Distance(t, f, "C7", "STRN");  // both on the rigid trunk
    trunk_min = std::min(trunk_min, d);
    trunk_max = std::max(trunk_max, d);
    if (f > 0 && std::abs(t.at(f, heel)[0] - t.at(f - 1, heel)[0]) < 0.5) ++heel_still;  // < 60 mm/s
  }
  EXPECT_GT(heel_min, 20.0);  // a heel marker sits 35-45 mm above the floor when the foot is flat
  EXPECT_LT(heel_min, 50.0);
  EXPECT_GT(heel_max, 150.0);  // and rises in swing
  EXPECT_GT(head_min, 1450.0);
  EXPECT_LT(trunk_max - trunk_min, 12.0);  // soft-tissue motion only
  EXPECT_GT(heel_still, 1200u / 4);  // the stance heel stays put for a good part of the cycle (no sliding)
}

TEST(SyntheticWalker, OcclusionGapsIncludeOneAtTheStartAndAnOverlappingPair) {
  synth::WalkerOptions o;
  o.frames = 1200;
  Trial t = synth::MakeWalker(o);
  const auto made = synth::AddOcclusionGaps(t, 5);
  ASSERT_GE(made.size(), 8u);
  EXPECT_EQ(made[0].first, 0u);
  EXPECT_NE(t.labels[made[1].marker], t.labels[made[2].marker]);
  EXPECT_LE(made[2].first, made[1].last);  // overlapping in time
  EXPECT_GE(made[2].first, made[1].first);
  std::set<std::size_t> lengths;
  for (const Gap& g : made) {
    lengths.insert(g.length());
    EXPECT_LE(g.length(), 240u);
    for (std::size_t f = g.first; f <= g.last; ++f) EXPECT_EQ(t.state_at(f, g.marker), SampleState::kMissing);
  }
  EXPECT_GE(lengths.size(), 5u);  // varied
  EXPECT_NO_THROW(CheckTrial(t));
}

TEST(SyntheticWalker, RejectsAbsurdOptions) {
  synth::WalkerOptions o;
  o.frames = 0;
  try {
    synth::MakeWalker(o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "walker: frames = 0: must be in [1, 1000000]");
  }
  o.frames = 10;
  o.rate = std::nan("");
  EXPECT_THROW(synth::MakeWalker(o), Error);
  o.rate = 120;
  Trial t = synth::MakeWalker(o);
  try {
    synth::AddOcclusionGaps(t, 1);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "walker gaps: the trial has 10 frames; gaps need at least 20");
  }
}

}  // namespace
}  // namespace gapfill
