// The session (session.h): what a worker holds between requests. Loading, knocking out, filling, undoing and
// writing follow the rules the page relies on: a failed load keeps the trial; fills start from the trial as loaded
// or knocked out; the latest result is what is written, in the format asked for and under the engine's name; the
// three trials share one copy until one changes; split fills fused in the session equal its fill, bit for bit.
#include "gapfill/session.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "body_trial.h"
#include "synthetic.h"
#include "text_fixtures.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

using testing::ExpectError;

// A generated body trial with two gaps, as the bytes of `format`.
std::vector<std::uint8_t> GappedFile(FileFormat format = FileFormat::kPlainCsv) {
  Trial t = testing::BodyTrial(360);
  testing::RemoveSamples(t, 3, 100, 159);
  testing::RemoveSamples(t, 20, 200, 230);
  return WriteTrial(t, format);
}

FillOptions Method(const std::string& name) {
  FillOptions o;
  o.method = name;
  return o;
}

TEST(Session, EveryRequestBeforeALoadSaysNoTrialIsLoaded) {
  Session s;
  EXPECT_FALSE(s.has_trial());
  const std::string message = "no trial is loaded (send a file first)";
  ExpectError([&] { s.current(); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.Fill(FillOptions{}); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.Write("c3d"); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.Undo(); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.Knockout(KnockoutSpec{}); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.PreparedSplit(FillOptions{}); }, ErrorKind::kInvalidInput, message);
  ExpectError([&] { s.body(); }, ErrorKind::kInvalidInput, message);
}

TEST(Session, AFailedLoadKeepsTheTrialLoadedBefore) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const Trial* before = &s.loaded();
  ExpectError([&] { s.Load(testing::Bytes(""), "empty.csv"); }, ErrorKind::kInvalidInput, "the file is empty");
  EXPECT_EQ(&s.loaded(), before);
  EXPECT_EQ(s.name(), "walk.csv");
}

TEST(Session, HoldsTheBodyOfTheTrialAsLoadedThroughKnockoutsAndFills) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const Body expected = FindBody(s.loaded());
  ASSERT_FALSE(expected.bones.empty());
  s.Knockout(KnockoutSpec{30, 2});
  s.Fill(Method("linear"));
  ASSERT_EQ(s.body().bones.size(), expected.bones.size());
  for (std::size_t k = 0; k < expected.bones.size(); ++k) {
    EXPECT_EQ(s.body().bones[k].a, expected.bones[k].a);
    EXPECT_EQ(s.body().bones[k].b, expected.bones[k].b);
    EXPECT_EQ(s.body().bones[k].length, expected.bones[k].length);
  }
  EXPECT_EQ(s.body().up_axis, 2);
}

TEST(Session, LoadedBaseAndCurrentShareOneTrialUntilOneChanges) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  EXPECT_EQ(&s.loaded(), &s.base());
  EXPECT_EQ(&s.loaded(), &s.current());
  s.Knockout(KnockoutSpec{30, 2});
  EXPECT_NE(&s.base(), &s.loaded());
  EXPECT_EQ(&s.base(), &s.current());
  s.Fill(Method("linear"));
  EXPECT_NE(&s.current(), &s.base());
  s.Undo();
  EXPECT_EQ(&s.loaded(), &s.base());
  EXPECT_EQ(&s.loaded(), &s.current());
  EXPECT_EQ(s.mask(), nullptr);
}

TEST(Session, FillsStartFromTheTrialAsLoadedOrFromTheLatestResult) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const std::size_t gaps = FindGaps(s.loaded()).size();
  ASSERT_EQ(gaps, 2u);
  const FillReport first = s.Fill(Method("linear"));
  EXPECT_GT(first.samples_filled, 0u);
  EXPECT_EQ(first.samples_missing, 60u + 31u);
  const std::size_t left = FindGaps(s.current()).size();
  // A second fill of the loaded trial reports the loaded gaps again; one from the result reports what was left.
  EXPECT_EQ(s.Fill(Method("linear")).gaps.size(), gaps);
  EXPECT_EQ(s.Fill(Method("linear"), /*from_current=*/true).gaps.size(), left);
}

TEST(Session, ACancelledFillKeepsTheLatestResult) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  s.Fill(Method("linear"));
  const Trial* filled = &s.current();
  const FillReport r = s.Fill(FillOptions{}, false, [](double, std::string_view) { return false; });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(&s.current(), filled);
}

TEST(Session, WritesTheLatestResultUnderTheEnginesName) {
  Session s;
  s.Load(GappedFile(), "dir/walk.trial.csv");
  Session::Written w = s.Write("trc");
  EXPECT_EQ(w.format, FileFormat::kTrc);
  EXPECT_EQ(w.filled_samples, 0u);
  EXPECT_EQ(w.suggested_name, "walk.trial.trc");
  EXPECT_EQ(ReadTrial(w.bytes).source.format, FileFormat::kTrc);
  s.Fill(Method("linear"));
  w = s.Write("c3d");
  EXPECT_EQ(w.format, FileFormat::kC3d);
  EXPECT_GT(w.filled_samples, 0u);
  EXPECT_EQ(w.filled_samples, static_cast<std::size_t>(std::count(s.current().state.begin(), s.current().state.end(),
                                                                  SampleState::kFilled)));
  EXPECT_EQ(w.suggested_name, "walk.trial-filled.c3d");
  EXPECT_EQ(FindGaps(ReadTrial(w.bytes)).size(), FindGaps(s.current()).size());
  ExpectError([&] { s.Write("xlsx"); }, ErrorKind::kInvalidOptions,
              "unknown output format 'xlsx' (use c3d, csv, tsv or trc)");
}

TEST(Session, EveryFileIsWrittenBackInItsOwnFormat) {
  for (FileFormat f : {FileFormat::kC3d, FileFormat::kNexusCsv, FileFormat::kQualisysTsv, FileFormat::kTrc,
                       FileFormat::kPlainCsv}) {
    SCOPED_TRACE(std::string(FormatName(f)));
    Session s;
    s.Load(GappedFile(f), "take");
    s.Fill(Method("linear"));
    const Session::Written w = s.Write(WriteBackFormat(s.loaded().source.format));
    EXPECT_EQ(w.format, f);
    EXPECT_EQ(ReadTrial(w.bytes).source.format, f);
  }
}

TEST(Session, MeasuresTheLatestFillAgainstTheTrialAsLoaded) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  ExpectError([&] { s.Measure(); }, ErrorKind::kInvalidOptions, "no knock-out to evaluate (call knockout first)");
  const KnockoutMask& mask = s.Knockout(KnockoutSpec{30, 2});
  EXPECT_EQ(mask.removed_samples(), 2u * 2u * 30u);
  s.Fill(Method("linear"));
  const Metrics m = s.Measure();
  EXPECT_EQ(m.samples, 120u);
  EXPECT_GT(m.rmse_marker_mm, 0.0);  // linear across 30 frames of a walking body is not exact
  EXPECT_EQ(m.rmse_marker_mm, Evaluate(s.loaded(), s.current(), *s.mask()).rmse_marker_mm);
  s.Undo();
  ExpectError([&] { s.Measure(); }, ErrorKind::kInvalidOptions, "no knock-out to evaluate (call knockout first)");
}

TEST(Session, ExplainsAKnockedOutSampleWithItsTruth) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const KnockoutMask& mask = s.Knockout(KnockoutSpec{30, 1});
  const std::size_t m = mask.marker_indices[0], f = mask.windows[0].first + 10;
  const Explanation e = s.Explain(m, f, FillOptions{});
  ASSERT_TRUE(e.truth.has_value());
  const double* truth = s.loaded().at(f, m);
  EXPECT_EQ((*e.truth)[0], truth[0]);
  ASSERT_TRUE(e.error_mm.has_value());
  // A gap the file itself had has no truth.
  EXPECT_FALSE(s.Explain(3, 130, FillOptions{}).truth.has_value());
}

TEST(Session, ReusesThePreparedSplitFillUntilTheTrialOrTheOptionsChange) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const SplitFill* first = &s.PreparedSplit(FillOptions{});
  EXPECT_EQ(&s.PreparedSplit(FillOptions{}), first);
  FillOptions other;
  other.bidirectional = false;
  EXPECT_TRUE(s.PreparedSplit(other).PreparedFor(s.base(), other, nullptr));
  s.Knockout(KnockoutSpec{30, 1});
  EXPECT_TRUE(s.PreparedSplit(FillOptions{}).PreparedFor(s.base(), FillOptions{}, nullptr));
}

TEST(Session, FusedPassesGiveTheSessionsFillBitForBit) {
  Session s;
  s.Load(GappedFile(), "walk.csv");
  const FillOptions o;
  const SplitFill& split = s.PreparedSplit(o);
  const PassEstimates f = split.RunAll(PassDirection::kForward);
  const PassEstimates b = split.RunAll(PassDirection::kBackward);
  const FillReport fused = s.Fuse(o, {&f, &b});
  const std::vector<double> fused_xyz = s.current().xyz;
  const FillReport filled = s.Fill(o);
  EXPECT_EQ(fused.samples_filled, filled.samples_filled);
  ASSERT_EQ(fused_xyz.size(), s.current().xyz.size());
  EXPECT_EQ(std::memcmp(fused_xyz.data(), s.current().xyz.data(), fused_xyz.size() * sizeof(double)), 0);
}

TEST(Session, EvaluatesAsGapfillBenchDoesUnderTheFilesName) {
  // gapfill bench runs RunProtocol on each file under its base name; the page's Validate runs the session's.
  const std::vector<std::uint8_t> file = GappedFile(FileFormat::kC3d);
  Session s;
  s.Load(file, "walk.c3d");
  ProtocolOptions o;
  o.methods = {"linear", "spline"};
  o.lengths = {20};
  o.marker_counts = {1, 2};
  o.combinations = 2;
  Progress quiet;
  const ProtocolResult session = s.Evaluate(o, quiet);
  Progress quiet_too;
  const ProtocolResult bench = RunProtocol(ReadTrial(file), "walk.c3d", o, quiet_too);
  ASSERT_EQ(session.runs.size(), 8u);
  ASSERT_EQ(session.runs.size(), bench.runs.size());
  for (std::size_t i = 0; i < bench.runs.size(); ++i) {
    EXPECT_EQ(session.runs[i].method, bench.runs[i].method);
    EXPECT_EQ(session.runs[i].seed, bench.runs[i].seed);
    EXPECT_EQ(session.runs[i].metrics.rmse_marker_mm, bench.runs[i].metrics.rmse_marker_mm);
  }
  EXPECT_EQ(&s.current(), &s.loaded());  // the held trials are unchanged
}

TEST(SuggestedFileName, KeepsTheStemAndMarksFilledFiles) {
  EXPECT_EQ(SuggestedFileName("walk.c3d", FileFormat::kPlainCsv, 12), "walk-filled.csv");
  EXPECT_EQ(SuggestedFileName("walk.csv", FileFormat::kNexusCsv, 1), "walk-filled.csv");
  EXPECT_EQ(SuggestedFileName("C:\\data\\run.tsv", FileFormat::kQualisysTsv, 3), "run-filled.tsv");
  EXPECT_EQ(SuggestedFileName("dir/run.trial.trc", FileFormat::kC3d, 0), "run.trial.c3d");
  EXPECT_EQ(SuggestedFileName("", FileFormat::kTrc, 1), "trial-filled.trc");
  EXPECT_EQ(SuggestedFileName(".hidden", FileFormat::kTrc, 0), ".hidden.trc");
}

TEST(ExportFormats, NameEveryFormatAPageCanOfferOnceWithItsExtension) {
  std::vector<std::string> names;
  for (const ExportFormat& f : ExportFormats()) names.emplace_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"c3d", "csv", "tsv", "trc"}));
  for (FileFormat f : {FileFormat::kC3d, FileFormat::kNexusCsv, FileFormat::kQualisysTsv, FileFormat::kTrc,
                       FileFormat::kPlainCsv})
    EXPECT_NE(std::find(names.begin(), names.end(), std::string(WriteBackFormat(f))), names.end());
}

}  // namespace
}  // namespace gapfill
