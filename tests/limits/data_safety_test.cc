// Data safety over every file we have: read → fill (the real Fill) → write → read keeps
// every measured sample bit-identical, keeps what is not a marker sample (other point channels, labels, rate,
// units, first frame; in a C3D every byte but the filled samples' own), never writes NaN or infinity, and a
// writer refuses a trial it could not give back.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gtest/gtest.h"
#include "io/c3d_layout.h"
#include "test_data.h"
#include "walker.h"

namespace gapfill {
namespace {

using Bytes = std::vector<std::uint8_t>;

// No cell of a text file reads as NaN or infinity (what a reader would take as a number that is not one).
void ExpectNoNonFiniteCell(const Bytes& text) {
  std::string cell;
  auto check = [&] {
    std::string t;
    for (char c : cell)
      if (c != ' ' && c != '"') t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
    EXPECT_TRUE(t != "nan" && t != "inf" && t != "infinity") << "a cell holds '" << cell << "'";
    cell.clear();
  };
  for (std::uint8_t b : text) {
    if (b == ',' || b == '\t' || b == '\n' || b == '\r') check();
    else cell.push_back(static_cast<char>(b));
  }
  check();
}

// Every present sample of `t` is finite (what a writer was given).
void ExpectFinite(const Trial& t) {
  for (std::size_t s = 0; s < t.state.size(); ++s)
    if (t.state[s] != SampleState::kMissing)
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(std::isfinite(t.xyz[s * 3 + a])) << "sample " << s;
}

// The property for one input and one method. Adds to `changed` how many samples the fill changed.
void ExpectSafeThroughFill(const std::string& name, const Bytes& input, const std::string& method,
                           std::size_t& changed) {
  SCOPED_TRACE(name + " with " + method);
  const Trial in = ReadTrial(input);
  FillOptions options;
  options.method = method;
  const FillResult filled = Fill(in, options);
  const Trial& t = filled.trial;
  // The fill: measured samples bit-identical, missing ones missing or filled, nothing non-finite.
  EXPECT_EQ(t.labels, in.labels);
  EXPECT_EQ(t.frames, in.frames);
  for (std::size_t s = 0; s < in.state.size(); ++s) {
    if (in.state[s] == SampleState::kMeasured) {
      EXPECT_EQ(t.state[s], SampleState::kMeasured);
      EXPECT_EQ(std::memcmp(&t.xyz[s * 3], &in.xyz[s * 3], 3 * sizeof(double)), 0) << "measured sample " << s;
    } else {
      EXPECT_NE(t.state[s], SampleState::kMeasured);
      if (t.state[s] == SampleState::kFilled) ++changed;
    }
  }
  ExpectFinite(t);

  // Written in its own format, and as a plain CSV: both read back with every measured sample bit-identical. The
  // own format must take the trial; a plain CSV may refuse one it cannot hold (no marker, an empty file label),
  // saying so, which is the writer keeping its promise.
  for (FileFormat format : {in.source.format, FileFormat::kPlainCsv}) {
    SCOPED_TRACE(std::string(FormatName(format)));
    Bytes out;
    try {
      out = WriteTrial(t, format);
    } catch (const Error& e) {
      EXPECT_NE(format, in.source.format) << "its own format refused the filled trial: " << e.what();
      EXPECT_EQ(e.kind(), ErrorKind::kUnsupported) << e.what();
      continue;
    }
    if (format != FileFormat::kC3d) ExpectNoNonFiniteCell(out);
    const Trial back = ReadTrial(out);
    ASSERT_EQ(back.frames, t.frames);
    ASSERT_EQ(back.markers(), t.markers());
    EXPECT_EQ(back.labels, t.labels);
    EXPECT_EQ(back.file_labels, t.file_labels);
    EXPECT_EQ(back.first_frame, t.first_frame);
    EXPECT_EQ(back.units, t.units);
    if (format == in.source.format) {
      EXPECT_EQ(back.rate, t.rate);
      ASSERT_EQ(back.source.points.size(), in.source.points.size()) << "every point channel is kept";
      for (std::size_t p = 0; p < in.source.points.size(); ++p) {
        EXPECT_EQ(back.source.points[p].label, in.source.points[p].label);
        EXPECT_EQ(back.source.points[p].kind, in.source.points[p].kind);
      }
      EXPECT_EQ(back.source.analog_channels, in.source.analog_channels);
    }
    for (std::size_t s = 0; s < in.state.size(); ++s) {
      if (in.state[s] == SampleState::kMeasured) {
        ASSERT_EQ(back.state[s], SampleState::kMeasured) << "measured sample " << s;
        ASSERT_EQ(std::memcmp(&back.xyz[s * 3], &in.xyz[s * 3], 3 * sizeof(double)), 0) << "measured sample " << s;
      } else {
        ASSERT_EQ(back.state[s] != SampleState::kMissing, t.state[s] == SampleState::kFilled) << "sample " << s;
      }
    }
    ExpectFinite(back);
    if (format == FileFormat::kC3d) {
      // Every byte but those of the filled samples is the input's.
      ASSERT_EQ(out.size(), input.size());
      const c3d::Layout L = c3d::ParseLayout(input);
      std::vector<bool> filled_byte(input.size(), false);
      for (std::size_t f = 0; f < t.frames; ++f)
        for (std::size_t m = 0; m < t.markers(); ++m)
          if (t.state_at(f, m) == SampleState::kFilled) {
            const std::size_t at = L.SampleOffset(f, t.source.marker_points[m]);
            std::fill(filled_byte.begin() + static_cast<long>(at),
                      filled_byte.begin() + static_cast<long>(at + L.sample_bytes), true);
          }
      std::size_t other_changed = 0;
      for (std::size_t i = 0; i < input.size(); ++i)
        if (!filled_byte[i] && out[i] != input[i]) ++other_changed;
      EXPECT_EQ(other_changed, 0u) << "bytes changed outside the filled samples";
    }
  }
}

std::vector<std::string> TrialFilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".c3d" || ext == ".csv" || ext == ".tsv" || ext == ".trc"))
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(DataSafety, EverySharedRecordingKeepsItsMeasuredSamplesAndTheRestThroughFillAndWrite) {
  const auto dir = testing::SharedDataDir();
  if (!dir) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  std::size_t files = 0, changed = 0;
  for (const auto& f : TrialFilesUnder(*dir)) {
    const Bytes b = testing::ReadFileBytes(f);
    try {
      ReadTrial(b);
    } catch (const Error& e) {
      // The one recording that holds no marker trajectory at all (a Nexus export of model outputs only).
      EXPECT_NE(std::string(e.what()).find("no Trajectories block"), std::string::npos) << f << ": " << e.what();
      continue;
    }
    ++files;
    ExpectSafeThroughFill(f, b, "linear", changed);
  }
  EXPECT_GE(files, 45u);
  EXPECT_GT(changed, 10000u) << "the fills changed samples, so the property was tested on filled files";
}

TEST(DataSafety, EveryReadableMalformedCorpusFileKeepsItsMeasuredSamplesThroughFillAndWrite) {
  std::size_t files = 0;
  for (const auto& f : TrialFilesUnder(GAPFILL_MALFORMED_CORPUS)) {
    const Bytes b = testing::ReadFileBytes(f);
    try {
      ReadTrial(b);
    } catch (const Error&) {
      continue;  // rejected with its message (tests/cli/malformed_corpus.sh pins each one)
    }
    ++files;
    std::size_t changed = 0;
    for (const char* method : {"linear", "spline"}) ExpectSafeThroughFill(f, b, method, changed);
  }
  EXPECT_GE(files, 8u);  // one frame, all missing, zero markers, partial reads, ...
}

TEST(DataSafety, GeneratedWalkersWithGapsKeepTheirMeasuredSamplesInEveryFormatAndMethod) {
  for (std::uint64_t seed : {1u, 2u}) {
    synth::WalkerOptions o;
    o.frames = 360;
    o.seed = seed;
    Trial walker = synth::MakeWalker(o);
    synth::AddOcclusionGaps(walker, seed);
    for (FileFormat format : {FileFormat::kC3d, FileFormat::kTrc, FileFormat::kQualisysTsv, FileFormat::kPlainCsv}) {
      // Written once (a new C3D stores float32): that file is the recording the property starts from.
      const Bytes file = WriteTrial(walker, format);
      for (const char* method : {"gomes2021", "linear", "rigid", "pca"}) {
        std::size_t changed = 0;
        ExpectSafeThroughFill("walker seed " + std::to_string(seed) + " as " + std::string(FormatName(format)), file,
                              method, changed);
        EXPECT_GT(changed, 0u) << method;
      }
    }
  }
}

TEST(DataSafety, EveryWriterRefusesATrialItCouldNotGiveBack) {
  synth::WalkerOptions o;
  o.frames = 40;
  const Trial walker = synth::MakeWalker(o);
  const FileFormat formats[] = {FileFormat::kC3d, FileFormat::kTrc, FileFormat::kQualisysTsv, FileFormat::kPlainCsv,
                                FileFormat::kNexusCsv};
  auto expect_refused = [&](const Trial& t, const char* what) {
    for (FileFormat f : formats) {
      SCOPED_TRACE(std::string(what) + " as " + std::string(FormatName(f)));
      EXPECT_THROW(WriteTrial(t, f), Error);
    }
  };
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Trial t = walker;
    t.at(7, 3)[1] = bad;
    t.state[t.sample(7, 3)] = SampleState::kFilled;
    expect_refused(t, std::isnan(bad) ? "a NaN filled sample" : "an infinite filled sample");
  }
  Trial label = walker;  // a text row cannot hold it (C3D labels are fixed-width fields: it reads back there)
  label.file_labels[2] = label.labels[2] = "LF\nHD";
  for (FileFormat f : formats)
    if (f != FileFormat::kC3d) EXPECT_THROW(WriteTrial(label, f), Error) << FormatName(f);
  // A control character (a C3D label may hold NUL bytes): the text readers refuse it, so the writers must
  // (found by fuzz_roundtrip; its regression input is tests/fuzz/corpus/malformed/c3d_label_with_nul.c3d).
  label.file_labels[2] = label.labels[2] = std::string("LA\0HD", 5);
  for (FileFormat f : formats)
    if (f != FileFormat::kC3d) {
      try {
        WriteTrial(label, f);
        ADD_FAILURE() << FormatName(f) << " wrote a label holding NUL";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("(it holds the control character 0x00)"), std::string::npos) << e.what();
      }
    }
  // C3D stores float32: a value beyond its range cannot be written (it would read back as infinity).
  Trial huge = walker;
  huge.at(5, 0)[0] = 1e39;
  huge.state[huge.sample(5, 0)] = SampleState::kFilled;
  try {
    WriteTrial(huge, FileFormat::kC3d);
    ADD_FAILURE() << "a C3D holding 1e39 was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("marker LFHD at frame 5 does not fit a float"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gapfill
