// Read -> write -> read keeps every sample bit for bit, the labels (duplicates too), rate, units and first frame, in
// every text format and across them. Generated trials make this meaningful without ../shared/data.
#include <cmath>
#include <cstring>

#include "c3d_builder.h"
#include "gapfill/error.h"
#include "gapfill/formats.h"
#include "gapfill/text_formats.h"
#include "gtest/gtest.h"
#include "synthetic.h"
#include "test_data.h"
#include "text_fixtures.h"

namespace gapfill {
namespace {

using testing::Bytes;
using testing::ExpectIdenticalTrials;
using testing::Text;

constexpr FileFormat kTextFormats[] = {FileFormat::kNexusCsv, FileFormat::kQualisysTsv, FileFormat::kTrc,
                                       FileFormat::kPlainCsv};

Trial RoundTrip(const Trial& t, FileFormat format) {
  const auto bytes = WriteTrial(t, format);
  EXPECT_EQ(DetectFormat(bytes), format) << FormatName(format);
  return ReadTrial(bytes);
}

TEST(TextRoundTrip, EveryFormatGivesBackIdenticalSamplesLabelsRateAndFirstFrame) {
  const Trial t = testing::AwkwardTrial();
  for (FileFormat f : kTextFormats) {
    SCOPED_TRACE(FormatName(f));
    const Trial once = RoundTrip(t, f);
    EXPECT_EQ(once.source.format, f);
    ExpectIdenticalTrials(t, once);
    ExpectIdenticalTrials(t, RoundTrip(once, f));  // and again from what was read
  }
}

TEST(TextRoundTrip, KeepsDuplicateFileLabelsAndTheirUniqueDisplayNames) {
  const Trial t = testing::AwkwardTrial();
  for (FileFormat f : kTextFormats) {
    const Trial r = RoundTrip(t, f);
    EXPECT_EQ(r.file_labels[0], "LASI");
    EXPECT_EQ(r.file_labels[2], "LASI");
    EXPECT_EQ(r.labels[2], "LASI (2)");
  }
}

TEST(TextRoundTrip, PrintsTheShortestTextThatReadsBackToTheSameDouble) {
  const Trial t = testing::AwkwardTrial();
  const std::string csv = Text(WritePlainCsv(t));
  EXPECT_NE(csv.find(",0.30000000000000004,"), std::string::npos);
  EXPECT_NE(csv.find(",-0,"), std::string::npos);
  EXPECT_NE(csv.find(",1e-300,"), std::string::npos);
  EXPECT_NE(csv.find(",123456789.12345679"), std::string::npos);
  EXPECT_NE(csv.find(",-5e-324,"), std::string::npos);
  const Trial r = ReadPlainCsv(Bytes(csv));
  EXPECT_TRUE(std::signbit(r.at(5, 3)[0]));
}

TEST(TextRoundTrip, MetresStayMetresExceptInQualisysTsvWhichIsMillimetres) {
  Trial t = testing::AwkwardTrial();
  ConvertUnits(t, Units::kMetres);
  for (FileFormat f : {FileFormat::kNexusCsv, FileFormat::kTrc, FileFormat::kPlainCsv}) {
    SCOPED_TRACE(FormatName(f));
    ExpectIdenticalTrials(t, RoundTrip(t, f));
  }
  const Trial tsv = RoundTrip(t, FileFormat::kQualisysTsv);
  EXPECT_EQ(tsv.units, Units::kMillimetres);
  testing::ExpectSameSamples(t, tsv, 1e-12);  // compared in metres
}

TEST(TextRoundTrip, CrossFormatChainKeepsEverySample) {
  const Trial t = testing::AwkwardTrial();
  Trial r = t;
  for (FileFormat f : {FileFormat::kTrc, FileFormat::kPlainCsv, FileFormat::kNexusCsv, FileFormat::kQualisysTsv,
                       FileFormat::kTrc, FileFormat::kNexusCsv, FileFormat::kPlainCsv}) {
    SCOPED_TRACE(FormatName(f));
    r = RoundTrip(r, f);
    ExpectIdenticalTrials(t, r);
  }
}

TEST(TextRoundTrip, LargeGeneratedTrialSurvivesEveryFormat) {
  Trial t = testing::RigidClusterTrial(1500, 12, 240.0, 3);
  for (std::size_t m = 0; m < 12; ++m) testing::RemoveSamples(t, m, 100 + 37 * m, 160 + 41 * m);
  for (FileFormat f : kTextFormats) {
    SCOPED_TRACE(FormatName(f));
    ExpectIdenticalTrials(t, RoundTrip(t, f));
  }
}

TEST(TextRoundTrip, QuotesCsvLabelsHoldingCommasAndQuotes) {
  Trial t = testing::RigidClusterTrial(5, 2);
  t.file_labels = {"a,b", "say \"hi\""};
  t.labels = t.file_labels;
  for (FileFormat f : {FileFormat::kPlainCsv, FileFormat::kNexusCsv}) {
    const Trial r = RoundTrip(t, f);
    EXPECT_EQ(r.file_labels, t.file_labels);
    ExpectIdenticalTrials(t, r);
  }
  EXPECT_NE(Text(WritePlainCsv(t)).find(",\"a,b_X\","), std::string::npos);
}

TEST(TextRoundTrip, TabSeparatedFormatsRefuseLabelsWithTabsNamingThem) {
  Trial t = testing::RigidClusterTrial(5, 1);
  t.file_labels = {"a\tb"};
  t.labels = t.file_labels;
  testing::ExpectError([&] { WriteTrc(t); }, ErrorKind::kUnsupported,
                       "the label 'a\\x09b' cannot be written in TRC (it holds a line break or separator)");
  testing::ExpectError([&] { WriteQualisysTsv(t); }, ErrorKind::kUnsupported,
                       "the label 'a\\x09b' cannot be written in Qualisys TSV (it holds a line break or separator)");
}

TEST(TextRoundTrip, TrcNamesPointsWithoutALabelAsTheC3dReaderShowsThem) {
  testing::C3dSpec spec;
  spec.labels = {"A", "", "Point 3", ""};  // the fourth would be "Point 4"; the second is the C3D reader's "Point 2"
  const Trial c3d = ReadTrial(testing::BuildC3d(spec));
  ASSERT_EQ(c3d.file_labels, (std::vector<std::string>{"A", "", "Point 3", ""}));
  const Trial trc = RoundTrip(c3d, FileFormat::kTrc);
  EXPECT_EQ(trc.labels, c3d.labels);
  EXPECT_EQ(trc.labels, (std::vector<std::string>{"A", "Point 2", "Point 3", "Point 4"}));
  EXPECT_EQ(trc.xyz, c3d.xyz);
  EXPECT_EQ(trc.state, c3d.state);

  // A trial from elsewhere whose only name for a marker is empty: "Point N", made unique against the others.
  Trial t = testing::RigidClusterTrial(5, 2);
  t.file_labels = {"Point 2", ""};
  t.labels = {"Point 2", ""};
  EXPECT_EQ(RoundTrip(t, FileFormat::kTrc).labels, (std::vector<std::string>{"Point 2", "Point 2 (2)"}));
}

TEST(TextRoundTrip, WritersRefuseAnInvalidTrial) {
  Trial t = testing::RigidClusterTrial(5, 1);
  t.rate = 0.0;
  for (FileFormat f : kTextFormats)
    testing::ExpectError([&] { WriteTrial(t, f); }, ErrorKind::kInvalidInput,
                         "invalid trial: frame rate 0.000000 is not positive");
}

TEST(TextRoundTrip, NexusOneLayoutIsKeptForATrialReadFromOne) {
  Trial t = testing::AwkwardTrial();
  t.source.format = FileFormat::kNexusCsv;
  t.source.variant = "Nexus 1.x";
  const std::string text = Text(WriteNexusCsv(t));
  EXPECT_EQ(text.rfind("TRAJECTORIES\n120,Hz\n,LASI,,,RASI,,,LASI,,,Sub ject:LKNE,,,R.Heel,,\nField #,X,Y,Z,", 0), 0u)
      << text.substr(0, 200);
  const Trial r = ReadTrial(Bytes(text));
  EXPECT_EQ(r.source.variant, "Nexus 1.x");
  ExpectIdenticalTrials(t, r);
  // In metres the 1.x layout (mm only, no units row) gives way to 2.x.
  ConvertUnits(t, Units::kMetres);
  const Trial m = ReadTrial(WriteNexusCsv(t));
  EXPECT_EQ(m.source.variant, "Nexus 2.x");
  ExpectIdenticalTrials(t, m);
}

// A Nexus 1.x export with its header lines, a model point, a gap and a Devices block after the trajectories.
const char* kNexusWithModelPoints =
    "Title\nDate:\nTime:\nType:\nDescription:,\"\"\nNotes:,\"\"\n\nTRAJECTORIES\n100,Hz\n"
    ",LASI,,,PELO,,,LKneeAngles,,,RASI,,,PELA,,,PELL,,,PELP,,,\n"
    "Field #,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,\n"
    "5,1.5,2.5,3.5,10.25,20,30,1.000001,2,3,7,8,9,1,1,1,2,2,2,3,3,3\n"
    "6,,,,11,21,31,1.1,2.1,3.1,7.5,8.5,9.5,1,1,1,2,2,2,3,3,3\n"
    "7,1.7,2.7,3.7,12,22,32,1.2,2.2,3.2,7.25,8.25,9.25,1,1,1,2,2,2,3,3,3\n"
    "\nDevices\n1000,Hz\n,Force Plate,\nSample #,Fx\n1,0.5\n";

TEST(TextRoundTrip, NexusRewriteChangesOnlyTheFilledSamplesAndKeepsModelPointsAndOtherBlocks) {
  const auto original = Bytes(kNexusWithModelPoints);
  Trial t = ReadNexusCsv(original);
  ASSERT_EQ(t.markers(), 2u);  // LASI, RASI; PELO is a segment axis, LKneeAngles an angle
  EXPECT_EQ(t.source.points[1].kind, PointKind::kSegmentAxis);
  EXPECT_EQ(t.source.points[2].kind, PointKind::kAngle);
  EXPECT_EQ(t.first_frame, 5);
  ASSERT_EQ(t.source.notes.size(), 1u);
  EXPECT_EQ(t.source.notes[0],
            "the file also holds the block 'Devices' (line 16); not read, kept when the trial is written back as "
            "Nexus CSV");
  EXPECT_EQ(Text(WriteNexusCsv(t)), kNexusWithModelPoints);  // unchanged trial: the same bytes
  // Fill LASI at frame 6 the way Fill() would.
  double* p = t.at(1, 0);
  p[0] = 1.6, p[1] = 2.6, p[2] = 3.6;
  t.state[t.sample(1, 0)] = SampleState::kFilled;
  std::string expected = kNexusWithModelPoints;
  expected.replace(expected.find("6,,,,"), 5, "6,1.6,2.6,3.6,");
  EXPECT_EQ(Text(WriteNexusCsv(t)), expected);
}

TEST(TextRoundTrip, EveryCorpusTextFileReadsBackIdenticallyFromItsOwnFormat) {
  const char* files[] = {"text/vicon_nexus18_trajectories_static.csv", "text/qualisys_tsv_measurement1.tsv",
                         "text/qualisys_tsv_measurement2.tsv",         "text/ktk_timeseries_tennis_serve.csv",
                         "text/mac_gait_gaps.trc",                     "text/mac_cortex_res16bits.trc",
                         "text/btk_knee_gaps.trc",                     "fullbody/motek_ballet_reduced.trc",
                         "fullbody/opensim_gait2392_subject01_walk1.trc", "fullbody/opensim_rajagopal_run.trc"};
  if (!testing::SharedDataDir()) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  for (const char* f : files) {
    SCOPED_TRACE(f);
    const auto path = testing::SharedFile(f);
    ASSERT_TRUE(path.has_value());
    const auto bytes = testing::ReadFileBytes(*path);
    const Trial t = ReadTrial(bytes);
    ExpectIdenticalTrials(t, RoundTrip(t, t.source.format));
    for (FileFormat other : kTextFormats) {
      if (other == FileFormat::kQualisysTsv && t.units != Units::kMillimetres) continue;
      ExpectIdenticalTrials(t, RoundTrip(t, other));
    }
  }
}

TEST(TextRoundTrip, Nexus18CsvIsWrittenBackByteForByte) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "text/vicon_nexus18_trajectories_static.csv");
  const auto bytes = testing::ReadFileBytes(path);
  EXPECT_TRUE(WriteNexusCsv(ReadNexusCsv(bytes)) == bytes);
}

}  // namespace
}  // namespace gapfill
