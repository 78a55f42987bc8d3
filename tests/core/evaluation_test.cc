// The evaluation experiments (evaluation.h): the paper's protocol run once in core, and its summary statistics.
#include "gapfill/evaluation.h"

#include <cmath>

#include "gapfill/error.h"
#include "gtest/gtest.h"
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

}  // namespace
}  // namespace gapfill
