// Broken text input: every problem gives a gapfill::Error naming line and column (or a partial read with a note),
// never a crash, a hang or an allocation sized by what a header claims.
#include <random>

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
using testing::ExpectError;

// Tabs written as '~' to keep the fixtures readable.
std::vector<std::uint8_t> Tsv(std::string text) {
  for (char& c : text)
    if (c == '~') c = '\t';
  return Bytes(text);
}

const std::string kTrcHeader =
    "PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~1~mm\n"
    "Frame#~Time~A~~\n~~X1~Y1~Z1\n\n";

void ExpectInvalid(const std::vector<std::uint8_t>& bytes, const std::string& message) {
  ExpectError([&] { ReadTrial(bytes); }, ErrorKind::kInvalidInput, message);
}
void ExpectUnsupported(const std::vector<std::uint8_t>& bytes, const std::string& message) {
  ExpectError([&] { ReadTrial(bytes); }, ErrorKind::kUnsupported, message);
}

TEST(TextErrors, AQuotedCellIsCutBetweenCharactersNotInsideOne) {
  // 39 letters, then "é" (two bytes in UTF-8) as the 40th character: cut at 40 bytes, the message would end in
  // half of it, which Error's UTF-8 repair turns into another letter ("Ã").
  const std::string cell = std::string(39, 'a') + "\xC3\xA9" + "tre";
  ExpectInvalid(Bytes("# units=" + cell + "\nFrame,A_X,A_Y,A_Z\n"),
                "line 1, column 9: the units '" + std::string(39, 'a') + "\xC3\xA9...' are not mm, cm or m");
}

TEST(TextErrors, TrcRowWithTooFewCellsNamesTheLine) {
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~2~3\n2~0.01~1~2\n3~0.02~1~2~3\n"),
                "line 8: the row has 4 cells; Frame#, Time and 3 per marker for 1 marker need 5");
}

TEST(TextErrors, NonNumericCellNamesLineColumnAndCoordinate) {
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~abc~3\n"), "line 7, column 4: A Y: 'abc' is not a number");
  ExpectInvalid(Tsv(kTrcHeader + "1~0~inf~2~3\n"), "line 7, column 3: A X: 'inf' is not a finite number");
  ExpectInvalid(Tsv(kTrcHeader + "x~0~1~2~3\n"), "line 7, column 1: the frame number 'x' is not a whole number");
  ExpectInvalid(Tsv(kTrcHeader + "1~soon~1~2~3\n"), "line 7, column 2: the time 'soon' is not a number");
}

TEST(TextErrors, NaNInPartOfASampleIsAnErrorButAllNaNIsMissing) {
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~nan~3\n"),
                "line 7, column 4: A Y is NaN while other coordinates of the sample hold numbers");
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~~3\n"),
                "line 7, column 4: A Y is empty while other coordinates of the sample hold numbers");
  const Trial t = ReadTrial(Tsv(kTrcHeader + "1~0~NaN~NaN~NaN\n2~0.01~1~2~3\n3~0.02~1~2~3\n"));
  EXPECT_FALSE(t.present(0, 0));
  EXPECT_TRUE(t.present(1, 0));
  EXPECT_EQ(t.source.notes, std::vector<std::string>{"1 marker sample written as NaN read as missing"});
}

TEST(TextErrors, HeaderClaimingMoreFramesReadsWhatIsThereWithANote) {
  const std::string header =
      "PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~999999999999~1~mm\n"
      "Frame#~Time~A~~\n~~X1~Y1~Z1\n\n";
  const Trial t = ReadTrial(Tsv(header + "1~0~1~2~3\n"));
  EXPECT_EQ(t.frames, 1u);
  EXPECT_EQ(t.source.declared_frames, 999999999999u);
  EXPECT_EQ(t.source.notes, std::vector<std::string>{
                                "the header claims 999999999999 frames, the file holds 1; read the 1 complete frame"});
  // Qualisys: absurd frame and marker counts are only compared.
  const Trial q = ReadTrial(Tsv("NO_OF_FRAMES~4000000000\nNO_OF_MARKERS~2000000000\nFREQUENCY~100\nMARKER_NAMES~A\n"
                                "Frame~Time~A X~A Y~A Z\n1~0~1~2~3\n"));
  EXPECT_EQ(q.frames, 1u);
  EXPECT_EQ(q.source.notes[0],
            "the header says NO_OF_MARKERS 2000000000 but MARKER_NAMES lists 1; read the 1 named marker");
}

TEST(TextErrors, TrcHeaderProblems) {
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n-5~100~3~1~mm\n"
                    "Frame#~Time~A~~\n~~X1~Y1~Z1\n"),
                "line 3, column 1: the frame rate '-5' is not positive");
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~1~mm\n"
                    "Frame#~Time\n~~X1~Y1~Z1\n"),
                "line 4, column 3: the names row (Frame#, Time, then one name per marker) names no marker");
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~1~furlong\n"),
                "line 3: the file ends inside the TRC header (it needs the PathFileType line, the keyword and value "
                "lines, the marker names and the X1/Y1/Z1 line)");
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~1~furlong\n"
                    "Frame#~Time~A~~\n~~X1~Y1~Z1\n"),
                "line 3, column 5: the units 'furlong' are not mm, cm or m");
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~2~mm\n"
                    "Frame#~Time~A~~~~~~B\n~~X1~Y1~Z1\n"),
                "line 4, column 6: the marker of columns 6-8 has no name");
  ExpectInvalid(Tsv("PathFileType~4~(X/Y/Z)~x\nDataRate~CameraRate~NumFrames~NumMarkers~Units\n100~100~3~1~mm\n"
                    "Frame#~Time~A~~\n~~X1~Q1~Z1\n"),
                "line 5, column 4: expected the coordinate name Y1, found 'Q1'");
  ExpectInvalid(Tsv(kTrcHeader), "no complete frame: the file ends at line 6 before any data row");
}

TEST(TextErrors, FramesMustBeConsecutiveAndDataUnbroken) {
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~2~3\n3~0~1~2~3\n"),
                "line 8, column 1: frame 3 follows frame 1; frames must be consecutive");
  ExpectInvalid(Tsv(kTrcHeader + "1~0~1~2~3\n\n2~0~1~2~3\n"),
                "line 8: an empty line inside the data (more data follows at line 9)");
}

TEST(TextErrors, QualisysHeaderProblems) {
  ExpectUnsupported(Tsv("NO_OF_FRAMES~5\nNO_OF_MARKERS~2\nFREQUENCY~EXT\n"),
                    "line 3, column 2: FREQUENCY is EXT (external timebase, edge triggered): the frame rate is not "
                    "in the file");
  ExpectUnsupported(Tsv("NO_OF_FRAMES~5\nDATA_INCLUDED~2D\n"),
                    "line 2, column 2: DATA_INCLUDED is '2D'; gapfill reads 3D marker data only");
  ExpectInvalid(Tsv("NO_OF_FRAMES~5\nFREQUENCY~100\nMARKER_NAMES~A~B\nFrame~Time~A X~A Y~A Z~B X~B Q~B Z\n"),
                "line 4, column 7: expected the column 'B Y' (from MARKER_NAMES), found 'B Q'");
  ExpectInvalid(Tsv("NO_OF_FRAMES~5\nFREQUENCY~100\nMARKER_NAMES~A~B\n1~2~3~4~5\n"),
                "line 4: the first data row has 5 cells; 2 markers need 6 (or 8 with Frame and Time)");
  ExpectInvalid(Tsv("NO_OF_FRAMES~5\nFREQUENCY~100\n1~2~3\n"), "line 3: the TSV header has no MARKER_NAMES line");
  ExpectInvalid(Tsv("NO_OF_FRAMES~5\nMARKER_NAMES~A\n1~2~3\n"), "line 3: the TSV header has no FREQUENCY line");
  ExpectInvalid(Tsv("NO_OF_FRAMES~many\n"), "line 1, column 2: NO_OF_FRAMES 'many' is not a whole number");
}

TEST(TextErrors, QualisysZerosAreGapsAndDataMayComeWithoutFrameAndTime) {
  const Trial t = ReadTrial(Tsv("NO_OF_FRAMES~2\nNO_OF_MARKERS~2\nFREQUENCY~100\nMARKER_NAMES~A~B\n"
                                "1~2~3~4~5~6\r\n0.000~0.000~0.000~4~5~6\r\n"));
  EXPECT_EQ(t.frames, 2u);
  EXPECT_EQ(t.first_frame, 1);
  EXPECT_TRUE(t.present(0, 0));
  EXPECT_FALSE(t.present(1, 0));
  EXPECT_EQ(t.source.notes,
            (std::vector<std::string>{"the data has no Frame and Time columns; the first frame is taken as 1",
                                      "1 marker sample at exactly (0, 0, 0) read as missing (Qualisys writes gaps as "
                                      "zeros)"}));
}

TEST(TextErrors, NexusProblems) {
  const std::string head2 = "Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n";
  ExpectInvalid(Bytes("TRAJECTORIES\n100,Hz\n,A,,,B,,\nField #,X,Y,Z,X,Y,Z\n1,1,2,3,4,5,6\n2,1,2,3,4,5\n"),
                "line 6: the row has 6 cells; Field # and 3 per trajectory for 2 trajectories need 7");
  ExpectUnsupported(Bytes(head2 + ",,mm,mm,mm,mm,mm,m\n"),
                    "line 5, column 8: trajectory columns in different units (mm and m)");
  ExpectUnsupported(Bytes(head2 + ",,mm,mm,mm,mm,mm,deg\n"),
                    "line 5, column 8: the unit 'deg' of a trajectory column is not a length (mm, cm or m)");
  ExpectInvalid(Bytes("Trajectories\n100\n,,S:A,,,,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n"),
                "line 3, column 6: the trajectory of columns 6-8 has no name");
  ExpectInvalid(Bytes("Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,Z,X,Y\n"),
                "line 4, column 7: the coordinate columns do not come in X,Y,Z triples (5 columns)");
  ExpectInvalid(Bytes("Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,X,X,Y,Z\n"),
                "line 4, column 5: expected the column 'Z', found 'X'");
  ExpectInvalid(Bytes(head2 + ",,mm,mm,mm,mm,mm,mm\n1,0,1,2,3,4,5,6,7\n"),
                "line 6, column 9: a value beyond the last trajectory column");
  ExpectInvalid(Bytes(head2 + "1,x,1,2,3,4,5,6\n"), "line 5, column 2: the sub frame 'x' is not a whole number");
  ExpectUnsupported(Bytes("Devices\n1000\n,,Force,,\nFrame,Sub Frame,Fx\n1,0,3\n"),
                    "no Trajectories block: the file holds only the block 'Devices' (line 1); gapfill reads marker "
                    "trajectories from the Trajectories block of a Nexus CSV export");
  ExpectInvalid(Bytes("Trajectories\n100\n"), "line 2: the file ends inside the Trajectories block header");
  ExpectInvalid(Bytes(head2 + ",,mm,mm,mm,mm,mm,mm\n1,0,1,2,3,4,5,6\n,,,,,,,\n2,0,1,2,3,4,5,6\n"),
                "line 7: an empty line inside the Trajectories data (more rows follow at line 8)");
  ExpectInvalid(Bytes("TRAJECTORIES\n100,Hz\n,LKneeAngles,,\nField #,X,Y,Z\n1,1,2,3\n"),
                "none of the 1 point columns is a marker (all are model outputs)");
}

TEST(TextErrors, NexusTwoTrajectoriesAfterADevicesBlockAreFound) {
  const Trial t = ReadTrial(Bytes("Devices\n1000\n,,Plate,,\nFrame,Sub Frame,Fx\n,,N\n1,0,3\n1,1,4\n\n"
                                  "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,m,m,m\n7,0,1,2,3\n8,0,,,\n"));
  EXPECT_EQ(t.source.variant, "Nexus 2.x");
  EXPECT_EQ(t.labels, std::vector<std::string>{"S:A"});
  EXPECT_EQ(t.units, Units::kMetres);
  EXPECT_EQ(t.first_frame, 7);
  EXPECT_EQ(t.frames, 2u);
  EXPECT_FALSE(t.present(1, 0));
  EXPECT_EQ(t.source.notes, std::vector<std::string>{"the file also holds the block 'Devices' (line 1); not read, "
                                                     "kept when the trial is written back as Nexus CSV"});
}

TEST(TextErrors, PlainCsvProblems) {
  ExpectInvalid(Bytes("# rate=100\nFrame,A_X,A_Y,A_Z\n1,1,2,3\n2,1,\"2,3\n"),
                "line 4, column 3: a quoted cell has no closing quote on this line");
  ExpectInvalid(Bytes("# rate=100\nFrame,A_X,A_Y,B_Z\n1,1,2,3\n"),
                "line 2, column 4: expected the column 'A_Z', found 'B_Z'");
  ExpectInvalid(Bytes("Frame,Time,A_X,A_Y,A_Z\n1,0,1,2,3\n2,0.01,1,2,3\n3,0.02,1,2,3\n4,0.5,1,2,3\n"),
                "line 5, column 2: the time 0.5 breaks the uniform step of 0.01 s of the Time column");
  ExpectInvalid(Bytes("Frame,A_X,A_Y,A_Z\n1,1,2,3\n"),
                "no frame rate: the file has neither a '# rate=<Hz>' line nor a Time column");
  ExpectInvalid(Bytes("# rate=fast\nFrame,A_X,A_Y,A_Z\n"), "line 1, column 8: the frame rate 'fast' is not a number");
  ExpectInvalid(Bytes("# units=furlong\nFrame,A_X,A_Y,A_Z\n"),
                "line 1, column 9: the units 'furlong' are not mm, cm or m");
  ExpectInvalid(Bytes("Frame,Time\n1,0\n"), "line 1, column 3: the header row has no marker columns");
  ExpectInvalid(Bytes("Frame,Time,A_X,A_Y,A_Z\n1,0,1,2,3\n2,0.01,1,2,3,4\n"),
                "line 3, column 6: a value beyond the last marker column");
  ExpectUnsupported(Bytes("Time,C7[0],C7[1],C7[2],C7[3]\n0,1,2,3,1\n0.02,1,2,3,0\n"),
                    "line 3, column 5: C7[3] is '0', not 1: only points (4th coordinate 1) are read from a Kinetics "
                    "Toolkit TimeSeries");
  ExpectInvalid(Bytes("Time,C7[0],C7[1],C7[2]\n0,1,2,3\n"),
                "line 1, column 4: the columns after Time do not come in groups of four (<name>[0] .. <name>[3])");
}

TEST(TextErrors, PlainCsvReadsItsCommentAndTimeColumn) {
  const Trial t = ReadTrial(Bytes("# rate=250, units=cm\nFrame,A_X,A_Y,A_Z\n-3,1,2,3\n-2,,,\n"));
  EXPECT_EQ(t.rate, 250.0);
  EXPECT_EQ(t.units, Units::kCentimetres);
  EXPECT_EQ(t.first_frame, -3);
  EXPECT_FALSE(t.present(1, 0));
  const Trial u = ReadTrial(Bytes("Frame,Time,A_X,A_Y,A_Z\n1,0.000,1,2,3\n2,0.00833,1,2,3\n3,0.01667,1,2,3\n"
                                  "4,0.02500,1,2,3\n"));
  EXPECT_EQ(u.rate, 120.0);  // 1 / (0.025 / 3), rounded to the whole number it is within 1e-6 of
}

TEST(TextErrors, LabelsThatAreNotUtf8AreShownAsLatin1AndControlCharactersRefused) {
  const Trial t = ReadTrial(Bytes("Frame,Time,\xe9t\xe9_X,\xe9t\xe9_Y,\xe9t\xe9_Z\n1,0,1,2,3\n2,0.01,1,2,3\n"));
  EXPECT_EQ(t.labels[0], "\xc3\xa9t\xc3\xa9");   // "été" in UTF-8
  EXPECT_EQ(t.file_labels[0], "\xe9t\xe9");       // the file's bytes, written back as they were
  EXPECT_EQ(t.source.notes, std::vector<std::string>{"some labels are not UTF-8; they were read as Latin-1 for "
                                                     "display (file labels kept as bytes)"});
  EXPECT_EQ(testing::Text(WritePlainCsv(t)).find("\xe9t\xe9_X") != std::string::npos, true);
  ExpectInvalid(Bytes("Frame,Time,a\x01_X,a\x01_Y,a\x01_Z\n1,0,1,2,3\n"),
                "line 1, column 3: the label 'a\\x01_X' holds the control character 0x01");
  ExpectInvalid(Tsv("NO_OF_FRAMES~1\nFREQUENCY~100\nMARKER_NAMES~A\x1b[2J\n1~2~3\n"),
                "line 3, column 2: the label 'A\\x1B[2J' holds the control character 0x1B");
}

TEST(TextErrors, MessagesQuotingLabelsThatAreNotUtf8AreValidUtf8) {
  // A Latin-1 label is quoted as the characters it stands for, as the page and the CLI show it.
  ExpectInvalid(Bytes("Frame,Time,\xe9t\xe9\x01_X,\xe9t\xe9\x01_Y,\xe9t\xe9\x01_Z\n1,0,1,2,3\n"),
                "line 1, column 3: the label '\xc3\xa9t\xc3\xa9\\x01_X' holds the control character 0x01");
  ExpectInvalid(Tsv("NO_OF_FRAMES~1\nFREQUENCY~100\nMARKER_NAMES~T\xeate\x7f\n1~2~3\n"),
                "line 3, column 2: the label 'T\xc3\xaate\\x7F' holds the control character 0x7F");
}

TEST(TextErrors, UnknownContentIsNamedAsSuch) {
  ExpectInvalid(Bytes("hello world\n"),
                "not a C3D, Vicon Nexus CSV, Qualisys TSV, TRC or plain CSV file (judged from its first bytes)");
  ExpectInvalid(Bytes(""), "the file is empty");
  ExpectInvalid(Bytes("\n\n\n"),
                "not a C3D, Vicon Nexus CSV, Qualisys TSV, TRC or plain CSV file (judged from its first bytes)");
}

TEST(TextErrors, TruncatedLastRowIsDroppedWithANote) {
  const std::string full = kTrcHeader + "1~0~1~2~3\n2~0.01~4~5~6\n3~0.02~7~8~9\n";
  const std::string cut = full.substr(0, full.size() - 5);  // inside "7~8~9"
  const Trial t = ReadTrial(Tsv(cut));
  EXPECT_EQ(t.frames, 2u);
  EXPECT_EQ(t.source.notes,
            (std::vector<std::string>{"line 9 is incomplete (3 of 5 cells; the file ends inside it): it was dropped",
                                      "the header claims 3 frames, the file holds 2; read the 2 complete frames"}));
}

// Every prefix of a file (at a spread of cut points) reads, giving complete frames only, or fails with an Error.
void ExpectEveryTruncationHandled(const std::vector<std::uint8_t>& full, std::size_t full_frames,
                                  std::size_t cuts) {
  for (std::size_t k = 0; k < cuts; ++k) {
    const std::size_t n = full.size() * k / cuts + (k % 7);
    if (n >= full.size()) continue;
    const std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      const Trial t = ReadTrial(part);
      EXPECT_LE(t.frames, full_frames) << "cut at " << n;
      CheckTrial(t);
    } catch (const Error& e) {
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
}

TEST(TextErrors, TruncationAtManyPointsNeverCrashes) {
  const Trial t = testing::AwkwardTrial();
  for (FileFormat f : {FileFormat::kNexusCsv, FileFormat::kQualisysTsv, FileFormat::kTrc, FileFormat::kPlainCsv}) {
    SCOPED_TRACE(FormatName(f));
    ExpectEveryTruncationHandled(WriteTrial(t, f), t.frames, 400);
  }
  for (const char* file : {"text/vicon_nexus18_trajectories_static.csv", "text/mac_gait_gaps.trc",
                           "text/qualisys_tsv_measurement1.tsv", "text/ktk_timeseries_tennis_serve.csv"}) {
    const auto path = testing::SharedFile(file);
    if (!path) continue;  // bare clone: the generated files above still ran
    SCOPED_TRACE(file);
    const auto bytes = testing::ReadFileBytes(*path);
    ExpectEveryTruncationHandled(bytes, ReadTrial(bytes).frames, 40);
  }
}

TEST(TextErrors, GarbageBytesAfterEachHeaderGiveErrorsNotCrashes) {
  const Trial t = testing::AwkwardTrial();
  std::mt19937 rng(5);
  for (FileFormat f : {FileFormat::kNexusCsv, FileFormat::kQualisysTsv, FileFormat::kTrc, FileFormat::kPlainCsv}) {
    SCOPED_TRACE(FormatName(f));
    const auto good = WriteTrial(t, f);
    for (int trial = 0; trial < 200; ++trial) {
      auto bad = good;
      // Overwrite a few bytes at random places with random bytes (NUL, control characters, high bytes included).
      for (int k = 0; k < 1 + trial % 8; ++k) bad[rng() % bad.size()] = static_cast<std::uint8_t>(rng() % 256);
      try {
        CheckTrial(ReadTrial(bad));
      } catch (const Error&) {
      }
    }
  }
}

TEST(TextErrors, GarbageAfterGarbageStillDetectedAsNothing) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> junk(1 + rng() % 2000);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng() % 256);
    if (junk.size() >= 2 && junk[1] == 0x50) junk[1] = 0x51;  // not a C3D key (the C3D reader is not tested here)
    try {
      ReadTrial(junk);
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace gapfill
