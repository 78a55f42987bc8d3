// The evaluation experiments (evaluation.h): the paper's protocol run once in core with its summary statistics, and
// real occlusions moved onto complete trials.
#include "gapfill/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gapfill/error.h"
#include "gapfill/gaps.h"
#include "gtest/gtest.h"
#include "synthetic.h"
#include "walker.h"

namespace gapfill {
namespace {

Trial Walker(std::size_t frames, std::uint64_t seed = 3) {
  synth::WalkerOptions o;
  o.frames = frames;
  o.seed = seed;
  return synth::MakeWalker(o);
}

ProtocolOptions SmallGrid(std::vector<std::string> methods) {
  ProtocolOptions o;
  o.methods = std::move(methods);
  o.lengths = {30};
  o.marker_counts = {1, 2};
  o.combinations = 2;
  o.seed = 7;
  return o;
}

void ExpectSameMetrics(const Metrics& a, const Metrics& b) {
  EXPECT_EQ(a.rmse_marker_mm, b.rmse_marker_mm);
  EXPECT_EQ(a.rmse_pose_mm, b.rmse_pose_mm);
  EXPECT_EQ(a.max_error_mm, b.max_error_mm);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.unfilled_samples, b.unfilled_samples);
}

// The run the protocol must have made: knockout with its seed, fill (calibrated or not), Evaluate.
Metrics Expected(const Trial& original, const ProtocolRun& run, const ProtocolOptions& o, const Trial* calibration) {
  Trial gapped = original;
  const KnockoutMask mask = Knockout(gapped, {run.length, run.markers, o.placement, run.seed});
  FillOptions fo;
  fo.method = run.method;
  return Evaluate(original, Fill(gapped, fo, {}, calibration).trial, mask);
}

TEST(RunProtocol, EachRunIsTheKnockoutFillAndEvaluateOfItsSeedInGridOrder) {
  const Trial original = Walker(240);
  const ProtocolOptions o = SmallGrid({"linear", "spline"});
  Progress progress;
  const ProtocolResult r = RunProtocol(original, "walk.csv", o, progress);
  ASSERT_EQ(r.runs.size(), 2u * 2u * 2u);
  EXPECT_FALSE(r.cancelled);
  EXPECT_TRUE(r.notes.empty());
  std::size_t i = 0;
  for (std::size_t n : {1, 2})
    for (std::size_t c = 0; c < 2; ++c)
      for (const char* method : {"linear", "spline"}) {
        const ProtocolRun& run = r.runs[i++];
        EXPECT_EQ(run.trial, "walk.csv");
        EXPECT_EQ(run.markers, n);
        EXPECT_EQ(run.combination, c);
        EXPECT_EQ(run.method, method);
        EXPECT_EQ(run.seed, KnockoutSeed(7, "walk.csv", 30, n, c));
        ExpectSameMetrics(run.metrics, Expected(original, run, o, &original));
      }
}

TEST(RunProtocol, TheOriginalCalibratesOnlyWhenItHasNoGaps) {
  // gomes2021 takes its auxiliary markers (§3.1.1) from the calibration trial, so the choice shows in the RMSE.
  Trial original = Walker(240);
  ProtocolOptions o = SmallGrid({"gomes2021"});
  o.marker_counts = {4};
  o.combinations = 1;
  Progress progress;
  const ProtocolRun calibrated = RunProtocol(original, "walk", o, progress).runs.at(0);
  ExpectSameMetrics(calibrated.metrics, Expected(original, calibrated, o, &original));

  o.calibrate_on_original = false;
  const ProtocolRun uncalibrated = RunProtocol(original, "walk", o, progress).runs.at(0);
  ExpectSameMetrics(uncalibrated.metrics, Expected(original, uncalibrated, o, nullptr));
  EXPECT_NE(calibrated.metrics.rmse_marker_mm, uncalibrated.metrics.rmse_marker_mm);  // the choice matters here

  // A trial with a gap of its own cannot calibrate: the knocked-out trial calibrates itself.
  o.calibrate_on_original = true;
  original.state[original.sample(0, 40)] = SampleState::kMissing;
  for (int k = 0; k < 3; ++k) original.at(0, 40)[k] = 0.0;
  const ProtocolRun gapped = RunProtocol(original, "walk", o, progress).runs.at(0);
  ExpectSameMetrics(gapped.metrics, Expected(original, gapped, o, nullptr));
}

TEST(RunProtocol, SkipsLengthsTheTrialIsTooShortForWithANote) {
  ProtocolOptions o = SmallGrid({"linear"});
  o.lengths = {30, 200};
  Progress progress;
  const ProtocolResult r = RunProtocol(Walker(240), "walk", o, progress);
  EXPECT_EQ(r.runs.size(), 4u);
  for (const ProtocolRun& run : r.runs) EXPECT_EQ(run.length, 30u);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "walk: skipped 200-frame gaps: the trial has 240 frames, they need at least 403");
}

TEST(RunProtocol, StopsWhenTheProgressCallbackSaysSoAndReportsProgressUpToOne) {
  const ProtocolOptions o = SmallGrid({"linear"});
  double last = -1.0;
  bool monotone = true;
  Progress whole(
      [&](double f, std::string_view) {
        monotone = monotone && f >= last;
        last = f;
        return true;
      },
      0.0);
  EXPECT_EQ(RunProtocol(Walker(240), "walk", o, whole).runs.size(), 4u);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);

  int calls = 0;
  Progress stop([&](double, std::string_view) { return ++calls < 3; }, 0.0);
  const ProtocolResult r = RunProtocol(Walker(240), "walk", o, stop);
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(r.runs.size(), 4u);
}

TEST(RunProtocol, RejectsBadOptionsNamingTheField) {
  ProtocolOptions o = SmallGrid({"linear", "nosuch"});
  o.lengths = {};
  o.combinations = 0;
  const auto errors = ValidateProtocolOptions(o);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].rfind("methods: unknown method 'nosuch' (available: ", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1], "lengths: empty list");
  EXPECT_EQ(errors[2], "combinations = 0: must be at least 1");
  Progress progress;
  try {
    RunProtocol(Walker(240), "walk", o, progress);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
  }
}

TEST(Summarise, GivesThePapersStatisticsWithNumpysQuantiles) {
  const Summary s = Summarise({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));  // sample SD
  EXPECT_DOUBLE_EQ(s.iqr, 3.25 - 1.75);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(Summarise({2.0}).sd, 0.0);
  EXPECT_EQ(Summarise({}).n, 0u);
}

ProtocolRun HandRun(std::string trial, std::size_t length, std::size_t markers, std::string method, double rmse_mm) {
  ProtocolRun r;
  r.trial = std::move(trial);
  r.length = length;
  r.markers = markers;
  r.method = std::move(method);
  r.metrics.rmse_marker_mm = rmse_mm;
  r.metrics.rmse_pose_mm = 2 * rmse_mm;
  r.metrics.samples = 10;
  r.metrics.unfilled_samples = 1;
  r.seconds = 0.5;
  return r;
}

TEST(SummariseProtocol, FillsEachTableCellFromItsRunsInCentimetres) {
  ProtocolOptions o;
  o.methods = {"linear", "auto"};
  o.lengths = {60, 120};
  o.marker_counts = {1, 2};
  std::vector<ProtocolRun> runs{HandRun("a", 60, 1, "linear", 10), HandRun("a", 60, 2, "linear", 30),
                                HandRun("b", 120, 1, "linear", 50), HandRun("a", 60, 1, "auto", 20)};
  runs[3].gaps = {{0, 1, 2, "rigid", 3.0, 2.0}, {1, 1, 2, "pca", 9.0, 2.0}};
  const ProtocolSummary s = SummariseProtocol(runs, {"a", "b"}, o, RmseReading::kMarker);
  EXPECT_DOUBLE_EQ(s.per_method[0].mean, 3.0);  // (1 + 3 + 5) / 3 cm
  EXPECT_EQ(s.per_method[1].n, 1u);
  EXPECT_DOUBLE_EQ(s.per_trial[0][0].mean, 2.0);
  EXPECT_DOUBLE_EQ(s.per_trial[0][1].mean, 5.0);
  EXPECT_EQ(s.per_trial[1][1].n, 0u);
  EXPECT_DOUBLE_EQ(s.per_condition[0][0][1].mean, 3.0);
  EXPECT_EQ(s.per_condition[0][1][1].n, 0u);
  EXPECT_DOUBLE_EQ(s.per_length[0][0].mean, 2.0);
  EXPECT_DOUBLE_EQ(s.per_count[0][0].mean, 3.0);
  EXPECT_EQ(s.time[0].fills, 3u);
  EXPECT_DOUBLE_EQ(s.time[0].total_seconds, 1.5);
  EXPECT_EQ(s.time[0].samples, 30u);
  EXPECT_EQ(s.time[0].unfilled, 3u);
  EXPECT_EQ(s.estimates[0].gaps, 0u);
  EXPECT_EQ(s.estimates[1].gaps, 2u);
  EXPECT_EQ(s.estimates[1].within_factor_2, 1u);  // 3/2 is within, 9/2 is not
  EXPECT_DOUBLE_EQ(s.estimates[1].median_ratio, (1.5 + 4.5) / 2);
  EXPECT_EQ(s.estimates[1].chosen.at("pca"), 1u);
  EXPECT_DOUBLE_EQ(SummariseProtocol(runs, {"a", "b"}, o, RmseReading::kPose).per_method[0].mean, 6.0);
}


// --- Real occlusions moved onto a complete trial -------------------------------------------------------------

// A recording of `frames` frames and `markers` markers, every sample measured, then `gaps` removed: only the
// pattern of missing samples matters here.
Trial Recording(std::size_t frames, std::size_t markers, const std::vector<Gap>& gaps) {
  Trial t = testing::RigidClusterTrial(frames, markers);
  for (const Gap& g : gaps) testing::RemoveSamples(t, g.marker, g.first, g.last);
  return t;
}

Trial Gapped(const MovedOcclusions& moved) {
  Trial t = moved.truth;
  ApplyMask(t, moved.mask);
  return t;
}

// Gaps of marker m of `t` as (first, last) pairs.
std::vector<std::pair<std::size_t, std::size_t>> GapsOf(const Trial& t, std::size_t m) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const Gap& g : FindGaps(t))
    if (g.marker == m) out.push_back({g.first, g.last});
  return out;
}

// R0: a middle gap; R1: a drop-out at the start; R2: one at the end; R3: never measured (an unused label).
Trial FourMarkerRecording() {
  return Recording(100, 4, {{0, 10, 19}, {1, 0, 4}, {2, 95, 99}, {3, 0, 99}});
}

TEST(MoveOcclusions, EachMarkerTakesAMeasuredSourcesGapsWithTheirLengthsAndEnds) {
  const Trial recording = FourMarkerRecording();
  const Trial complete = Walker(300);
  const MovedOcclusions moved = MoveOcclusions(recording, complete, 11);
  ASSERT_EQ(moved.truth.frames, 100u);
  EXPECT_FALSE(moved.joined);
  EXPECT_LE(moved.offset, 200u);
  // The window is the complete trial's frames [offset, offset + 100), every sample measured.
  EXPECT_EQ(moved.truth.at(0, 5)[0], complete.at(moved.offset, 5)[0]);
  EXPECT_EQ(moved.truth.at(99, 40)[2], complete.at(moved.offset + 99, 40)[2]);
  const Trial gapped = Gapped(moved);
  const std::vector<std::vector<std::pair<std::size_t, std::size_t>>> expected{{{10, 19}}, {{0, 4}}, {{95, 99}}};
  std::vector<int> used(3, 0);
  for (std::size_t m = 0; m < complete.markers(); ++m) {
    const std::size_t source = moved.source_marker[m];
    ASSERT_LT(source, 3u) << "R3 is never measured and must not be a source";
    ++used[source];
    EXPECT_EQ(GapsOf(gapped, m), expected[source]) << complete.labels[m];
    EXPECT_EQ(source, moved.source_marker[m % 3]) << "the permutation is cycled";
  }
  std::sort(used.begin(), used.end());
  EXPECT_EQ(used, (std::vector<int>{13, 14, 14}));  // 41 markers cycled over a pool of 3
}

TEST(MoveOcclusions, ARecordingLongerThanTheTrialGivesItsFirstAndLastHalves) {
  const Trial recording = FourMarkerRecording();
  const Trial complete = Walker(61);
  const MovedOcclusions moved = MoveOcclusions(recording, complete, 11);
  EXPECT_TRUE(moved.joined);
  EXPECT_EQ(moved.offset, 0u);
  ASSERT_EQ(moved.truth.frames, 61u);
  // Mask frames 0-29 are the recording's 0-29, frames 30-60 its last 31 (69-99): the end drop-out is at the end.
  const Trial gapped = Gapped(moved);
  const std::vector<std::vector<std::pair<std::size_t, std::size_t>>> expected{{{10, 19}}, {{0, 4}}, {{56, 60}}};
  for (std::size_t m = 0; m < complete.markers(); ++m)
    EXPECT_EQ(GapsOf(gapped, m), expected[moved.source_marker[m]]) << complete.labels[m];
}

TEST(MoveOcclusions, AWholeBodyDropOutStaysWholeBody) {
  // Frames 40-44: no marker measured (the subject left the volume); R3 is never measured.
  const Trial recording = Recording(100, 4, {{0, 40, 44}, {1, 40, 44}, {2, 38, 46}, {3, 0, 99}, {0, 70, 72}});
  for (std::size_t trial_markers : {41, 2}) {
    Trial complete = Walker(150);
    if (trial_markers == 2) {
      Trial two = MakeEmptyTrial({complete.labels[0], complete.labels[1]}, complete.frames, complete.rate,
                                 complete.units);
      for (std::size_t f = 0; f < complete.frames; ++f)
        for (std::size_t m = 0; m < 2; ++m) {
          std::copy_n(complete.at(f, m), 3, two.at(f, m));
          two.state[two.sample(f, m)] = SampleState::kMeasured;
        }
      complete = two;
    }
    const Trial gapped = Gapped(MoveOcclusions(recording, complete, 5));
    for (std::size_t f = 40; f <= 44; ++f)
      for (std::size_t m = 0; m < gapped.markers(); ++m)
        EXPECT_FALSE(gapped.present(f, m)) << "frame " << f << ", " << gapped.labels[m];
    bool some_measured = false;
    for (std::size_t m = 0; m < gapped.markers(); ++m) some_measured = some_measured || gapped.present(39, m);
    EXPECT_TRUE(some_measured);
  }
}

TEST(MoveOcclusions, TheSeedReproducesTheMoveAndAnotherSeedMovesElsewhere) {
  const Trial recording = FourMarkerRecording();
  const Trial complete = Walker(600);
  const MovedOcclusions a = MoveOcclusions(recording, complete, 21), b = MoveOcclusions(recording, complete, 21);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.source_marker, b.source_marker);
  EXPECT_EQ(a.mask.removed, b.mask.removed);
  EXPECT_EQ(a.truth.xyz, b.truth.xyz);
  bool differs = false;
  for (std::uint64_t seed = 22; seed < 26; ++seed) {
    const MovedOcclusions c = MoveOcclusions(recording, complete, seed);
    differs = differs || c.offset != a.offset || c.source_marker != a.source_marker;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(OcclusionSeed(1, "rec.c3d", "walk.c3d", 0), OcclusionSeed(1, "rec.c3d", "walk.c3d", 0));
  EXPECT_NE(OcclusionSeed(1, "rec.c3d", "walk.c3d", 0), OcclusionSeed(1, "walk.c3d", "rec.c3d", 0));
  EXPECT_NE(OcclusionSeed(1, "rec.c3d", "walk.c3d", 0), OcclusionSeed(1, "rec.c3d", "walk.c3d", 1));
  EXPECT_NE(OcclusionSeed(1, "rec.c3d", "walk.c3d", 0), OcclusionSeed(2, "rec.c3d", "walk.c3d", 0));
}

std::string MoveError(const Trial& recording, const Trial& complete) {
  try {
    MoveOcclusions(recording, complete, 1);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    return e.what();
  }
  return "no error";
}

TEST(MoveOcclusions, RejectsAnIncompleteTrialAndARecordingWithoutNaturalGaps) {
  Trial incomplete = Walker(200);
  incomplete.state[incomplete.sample(3, 4)] = SampleState::kMissing;
  for (int k = 0; k < 3; ++k) incomplete.at(3, 4)[k] = 0.0;
  EXPECT_EQ(MoveError(FourMarkerRecording(), incomplete),
            "not a complete trial: 1 of 8200 samples are missing (the truth of every sample a moved occlusion "
            "removes must be known)");
  // Missing only where a label is never measured: no occlusion at all.
  EXPECT_EQ(MoveError(Recording(100, 3, {{2, 0, 99}}), Walker(200)),
            "the recording has no natural gap: every marker it measures at all is measured in every frame");
  EXPECT_EQ(MoveError(Recording(100, 3, {{0, 0, 99}, {1, 0, 99}, {2, 0, 99}}), Walker(200)),
            "the recording has no natural gap: every marker it measures at all is measured in every frame");
}

// 4 markers × 3 frames, marker m at (1000 · m, 0, 0) mm in every frame: the box is 3000 × 0 × 0 mm, so the
// implausibility limit is 10 % of 3000 = 300 mm.
Trial Line() {
  Trial t = MakeEmptyTrial({"A", "B", "C", "D"}, 3, 100.0, Units::kMillimetres);
  for (std::size_t f = 0; f < 3; ++f)
    for (std::size_t m = 0; m < 4; ++m) {
      t.at(f, m)[0] = 1000.0 * static_cast<double>(m);
      t.state[t.sample(f, m)] = SampleState::kMeasured;
    }
  return t;
}

TEST(ScoreOcclusions, CountsCoverageImplausibleSamplesAndErrorsExactly) {
  const Trial truth = Line();
  KnockoutMask mask;
  mask.frames = 3;
  mask.markers = 4;
  mask.removed.assign(12, 0);
  // Frame 0 loses A (3 markers left: supported); frame 1 loses A and B (2 left: not supported); frame 2 loses C.
  for (auto [f, m] : std::vector<std::pair<std::size_t, std::size_t>>{{0, 0}, {1, 0}, {1, 1}, {2, 2}})
    mask.removed[f * 4 + m] = 1;
  Trial filled = truth;
  auto set = [&](std::size_t f, std::size_t m, double dx, double dy, SampleState s) {
    filled.at(f, m)[0] += dx;
    filled.at(f, m)[1] += dy;
    filled.state[filled.sample(f, m)] = s;
  };
  set(0, 0, 3.0, 4.0, SampleState::kFilled);    // 5 mm off
  set(1, 0, 1e5, 0.0, SampleState::kFilled);    // 100 m off: implausible
  set(1, 1, 0.0, 0.0, SampleState::kMissing);   // left unfilled
  set(2, 2, 0.0, 299.0, SampleState::kFilled);  // 299 mm off: within 10 % of the diagonal
  filled.at(1, 1)[0] = 0.0;
  const OcclusionScore s = ScoreOcclusions(truth, filled, mask);
  EXPECT_EQ(s.diagonal_mm, 3000.0);
  EXPECT_EQ(s.removed, 4u);
  EXPECT_EQ(s.filled, 3u);
  EXPECT_DOUBLE_EQ(s.coverage(), 0.75);
  EXPECT_EQ(s.removed_supported, 2u);  // frames 0 and 2
  EXPECT_EQ(s.filled_supported, 2u);
  EXPECT_DOUBLE_EQ(s.coverage_supported(), 1.0);
  EXPECT_EQ(s.implausible, 1u);
  EXPECT_DOUBLE_EQ(s.worst_error_mm, 1e5);
  EXPECT_DOUBLE_EQ(s.rmse_mm, std::sqrt((25.0 + 1e10 + 299.0 * 299.0) / 3.0));

  set(2, 2, 0.0, 2.0, SampleState::kFilled);  // now 301 mm off: implausible too
  EXPECT_EQ(ScoreOcclusions(truth, filled, mask).implausible, 2u);
  filled.at(0, 0)[0] = std::numeric_limits<double>::quiet_NaN();  // a non-finite sample is implausible
  const OcclusionScore n = ScoreOcclusions(truth, filled, mask);
  EXPECT_EQ(n.implausible, 3u);
  EXPECT_TRUE(std::isinf(n.worst_error_mm));
  EXPECT_DOUBLE_EQ(n.rmse_mm, std::sqrt((1e10 + 301.0 * 301.0) / 2.0));  // over the finite ones

  // Without `beyond`, every supported sample is fillable; with frame 2's C marked beyond the data, only frame 0's
  // A is, and it was filled.
  EXPECT_EQ(n.removed_fillable, 2u);
  EXPECT_EQ(n.filled_fillable, 2u);
  std::vector<std::uint8_t> beyond(12, 0);
  beyond[2 * 4 + 2] = 1;
  beyond[1 * 4 + 1] = 1;  // not a supported frame: no count changes for it
  const OcclusionScore b = ScoreOcclusions(truth, filled, mask, beyond);
  EXPECT_EQ(b.removed_supported, 2u);
  EXPECT_EQ(b.removed_fillable, 1u);
  EXPECT_EQ(b.filled_fillable, 1u);
  EXPECT_DOUBLE_EQ(b.coverage_fillable(), 1.0);
  EXPECT_EQ(b.implausible, n.implausible);  // the other scores do not depend on it
  EXPECT_THROW(ScoreOcclusions(truth, filled, mask, std::vector<std::uint8_t>(11, 0)), Error);

  Trial unfilled = truth;
  ApplyMask(unfilled, mask);
  const OcclusionScore none = ScoreOcclusions(truth, unfilled, mask);
  EXPECT_TRUE(std::isnan(ScoreOcclusions(truth, unfilled, mask, std::vector<std::uint8_t>(12, 1)).coverage_fillable()));
  EXPECT_EQ(none.filled, 0u);
  EXPECT_EQ(none.coverage(), 0.0);
  EXPECT_TRUE(std::isnan(none.rmse_mm));
  EXPECT_EQ(none.worst_error_mm, 0.0);
}

TEST(RunOcclusions, FillsTheMovedOcclusionsWithEveryMethodForEachSeededMove) {
  Trial recording = Walker(200, 8);
  synth::AddOcclusionGaps(recording, 8);
  const Trial complete = Walker(300, 9);
  OcclusionOptions o;
  o.methods = {"linear", "spline"};
  o.seed = 4;
  o.combinations = 2;
  Progress progress;
  const OcclusionResult r = RunOcclusions(recording, "rec", complete, "walk", o, progress);
  ASSERT_EQ(r.runs.size(), 4u);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const OcclusionRun& run = r.runs[i];
    EXPECT_EQ(run.combination, i / 2);
    EXPECT_EQ(run.method, o.methods[i % 2]);
    EXPECT_EQ(run.seed, OcclusionSeed(4, "rec", "walk", i / 2));
    const MovedOcclusions moved = MoveOcclusions(recording, complete, run.seed);
    EXPECT_EQ(run.offset, moved.offset);
    FillOptions fo;
    fo.method = run.method;
    const OcclusionScore expected = ScoreOcclusions(moved.truth, Fill(Gapped(moved), fo).trial, moved.mask);
    EXPECT_EQ(run.score.filled, expected.filled);
    EXPECT_EQ(run.score.rmse_mm, expected.rmse_mm);
    EXPECT_EQ(run.score.removed, moved.mask.removed_samples());
  }
  EXPECT_NE(r.runs[0].offset, r.runs[2].offset);

  const OcclusionSummary s = SummariseOcclusions({&r.runs[0], &r.runs[2]});
  EXPECT_EQ(s.fills, 2u);
  EXPECT_DOUBLE_EQ(s.mean_rmse_mm, (r.runs[0].score.rmse_mm + r.runs[2].score.rmse_mm) / 2);
  EXPECT_DOUBLE_EQ(s.mean_coverage, (r.runs[0].score.coverage() + r.runs[2].score.coverage()) / 2);
  EXPECT_DOUBLE_EQ(s.mean_coverage_fillable,
                   (r.runs[0].score.coverage_fillable() + r.runs[2].score.coverage_fillable()) / 2);
  EXPECT_EQ(s.max_seconds, std::max(r.runs[0].seconds, r.runs[2].seconds));
  EXPECT_EQ(ValidateOcclusionOptions({{}, 1, 0}),
            (std::vector<std::string>{"methods: empty list", "combinations = 0: must be at least 1"}));
}

TEST(RunOcclusions, SkipsAMoveThatRemovesNoSampleAndScoresTheOthers) {
  // The recording (600 frames) is longer than the trial (300), so each move takes its first 150 and last 150
  // frames; its one gap, on frames 250-349, falls between them. Every move removes nothing: each is skipped with
  // a note that says why, instead of stopping a benchmark over many recordings and trials.
  Trial recording = Walker(600, 8);
  for (std::size_t f = 250; f < 350; ++f) recording.state[recording.sample(f, 2)] = SampleState::kMissing;
  OcclusionOptions o;
  o.methods = {"linear"};
  o.combinations = 2;
  Progress progress;
  const OcclusionResult none = RunOcclusions(recording, "rec", Walker(300, 9), "walk", o, progress);
  EXPECT_TRUE(none.runs.empty());
  ASSERT_EQ(none.notes.size(), 2u);
  EXPECT_EQ(none.notes[0], "rec on walk, move 0: skipped, the moved occlusions remove no sample: the recording's "
                           "markers chosen for the trial's 41 markers are measured in every frame moved (its first "
                           "150 and last 150 frames)");
  EXPECT_THROW(MoveOcclusions(recording, Walker(300, 9), OcclusionSeed(1, "rec", "walk", 0)), Error);
  // A gap the window reaches is scored as before.
  for (std::size_t f = 10; f < 40; ++f) recording.state[recording.sample(f, 2)] = SampleState::kMissing;
  const OcclusionResult some = RunOcclusions(recording, "rec", Walker(300, 9), "walk", o, progress);
  std::size_t scored = 0;
  for (const OcclusionRun& run : some.runs) scored += run.score.removed > 0;
  EXPECT_EQ(scored + some.notes.size(), 2u);
  EXPECT_GT(scored, 0u);
}

TEST(RunOcclusions, CountsAsFillableOnlyTheSamplesTheGuardLetsAFillWrite) {
  // The recording's T10 is a ghost label, measured on its first 8 frames: the marker that takes its pattern has
  // 192 samples removed in frames where the others are measured, 168 of them beyond 0.2 s of its own samples,
  // where nothing ties it to the body. They are supported, not fillable, and no method writes them.
  Trial recording = Walker(200, 8);
  synth::AddOcclusionGaps(recording, 8);
  const std::size_t t10 = 5;
  ASSERT_EQ(recording.labels[t10], "T10");
  for (std::size_t f = 8; f < recording.frames; ++f) recording.state[recording.sample(f, t10)] = SampleState::kMissing;
  OcclusionOptions o;
  o.methods = {"gomes2021", "rigid"};
  Progress progress;
  const OcclusionResult r = RunOcclusions(recording, "rec", Walker(300, 9), "walk", o, progress);
  ASSERT_EQ(r.runs.size(), 2u);
  for (const OcclusionRun& run : r.runs) {
    EXPECT_GE(run.score.removed_supported, run.score.removed_fillable + 168) << run.method;
    EXPECT_EQ(run.score.filled_fillable, run.score.filled_supported) << run.method;
    EXPECT_GT(run.score.coverage_fillable(), run.score.coverage_supported()) << run.method;
  }
}

}  // namespace
}  // namespace gapfill
