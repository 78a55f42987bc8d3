// Corrupt C3D input: a clear Error saying where, or a noted partial read; never a crash, a hang or an allocation
// far beyond the input's size.
#include <algorithm>

#include "portable_random.h"
#include <cstring>
#include <random>

#include "c3d_builder.h"
#include "c3d_corpus.h"
#include "gapfill/c3d.h"
#include "gapfill/error.h"
#include "gtest/gtest.h"
#include "io/c3d_layout.h"
#include "test_data.h"

namespace gapfill {
namespace {

using testing::BuildC3d;
using testing::CorpusC3dFiles;
using testing::C3dSpec;

std::string ErrorOf(const std::vector<std::uint8_t>& bytes) {
  try {
    ReadC3d(bytes);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    return e.what();
  }
  return "(no error)";
}

// What every read of damaged bytes must satisfy: an Error of kind invalid input with a message, or a valid trial
// whose samples take at most 3 doubles per 8 input bytes (24 bytes of doubles per int16 sample).
enum class Outcome { kError, kTrial };
Outcome ReadDamaged(const std::vector<std::uint8_t>& bytes) {
  try {
    const Trial t = ReadC3d(bytes);
    EXPECT_NO_THROW(CheckTrial(t));
    EXPECT_LE(t.xyz.size() * sizeof(double), 3 * bytes.size() + 1024);
    EXPECT_LE(t.frames, t.source.declared_frames);
    return Outcome::kTrial;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_GT(std::strlen(e.what()), 20u);
    return Outcome::kError;
  }
}


TEST(C3dCorrupt, EveryCorpusFileTruncatedAtTenPointsIsAnErrorOrANotedPartialRead) {
  const auto files = CorpusC3dFiles();
  if (files.empty()) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  for (const auto& path : files) {
    SCOPED_TRACE(path);
    const auto bytes = testing::ReadFileBytes(path);
    const Trial whole = ReadC3d(bytes);
    for (int k = 0; k < 10; ++k) {
      const std::size_t cut = bytes.size() * static_cast<std::size_t>(k) / 10 + (k % 3) * 7;
      SCOPED_TRACE("cut at byte " + std::to_string(cut));
      const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(cut));
      if (ReadDamaged(part) == Outcome::kTrial) {
        const Trial t = ReadC3d(part);
        ASSERT_LE(t.frames, whole.frames);
        if (t.frames == whole.frames) continue;  // the cut fell after the last frame (padding, trailing blocks)
        const std::string note = "the header claims " + std::to_string(whole.source.declared_frames) + " frames, the file holds " +
                                 std::to_string(t.frames) + " complete frames; read those";
        EXPECT_NE(std::find(t.source.notes.begin(), t.source.notes.end(), note), t.source.notes.end()) << note;
        for (std::size_t s = 0; s < t.state.size(); ++s) ASSERT_EQ(t.state[s], whole.state[s]);
        EXPECT_TRUE(std::equal(t.xyz.begin(), t.xyz.end(), whole.xyz.begin()));
      }
    }
  }
}

TEST(C3dCorrupt, EveryCorpusFileWithFlippedHeaderBytesNeverCrashes) {
  const auto files = CorpusC3dFiles();
  if (files.empty()) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  for (const auto& path : files) {
    SCOPED_TRACE(path);
    const auto bytes = testing::ReadFileBytes(path);
    for (std::size_t i = 0; i < 24; ++i) {  // header words 1-12: pointers, counts, frames, scale, rate
      auto damaged = bytes;
      damaged[i] ^= 0xFF;
      ReadDamaged(damaged);
    }
  }
}

TEST(C3dCorrupt, EveryCorpusFileWithAbsurdCountsNeverCrashes) {
  const auto files = CorpusC3dFiles();
  if (files.empty()) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  for (const auto& path : files) {
    SCOPED_TRACE(path);
    const auto bytes = testing::ReadFileBytes(path);
    const c3d::Layout L = c3d::ParseLayout(bytes);
    // Header words: points, analog values, last frame, data start, analog samples per frame.
    for (std::size_t at : {2u, 4u, 8u, 16u, 18u})
      for (std::uint16_t v : {0xFFFF, 0x7FFF, 0x0000}) {
        auto damaged = bytes;
        L.codec.PutU16(damaged.data() + at, v);
        ReadDamaged(damaged);
      }
    // Parameter dimensions and counts set to their maximum: every parameter the reader uses, and 40 others.
    std::size_t others = 0;
    for (const auto& p : L.parameters) {
      if (p.group != "POINT" && p.group != "ANALOG" && p.group != "TRIAL" && ++others > 40) continue;
      auto damaged = bytes;
      for (std::size_t d = 0; d < p.dims.size(); ++d) damaged[p.data_offset - p.dims.size() + d] = 0xFF;
      if (p.type == 2 && p.data_size >= 2) L.codec.PutU16(damaged.data() + p.data_offset, 0xFFFF);
      ReadDamaged(damaged);
    }
  }
}

TEST(C3dCorrupt, RandomByteDamageToGeneratedFilesNeverCrashes) {
  testing::PortableRandom rng(12345);
  for (int processor : {84, 85, 86})
    for (bool float_storage : {true, false}) {
      C3dSpec spec;
      spec.processor = processor;
      spec.float_storage = float_storage;
      spec.labels = {"A", "B", "C"};
      spec.analog_channels = 2;
      spec.point_string_lists = {{"ANGLES", {"A"}}};
      const auto bytes = BuildC3d(spec);
      std::size_t errors = 0;
      for (int trial = 0; trial < 400; ++trial) {
        auto damaged = bytes;
        for (int k = 0; k < 3; ++k) damaged[std::min(rng.Index(0, 1100), damaged.size() - 1)] = static_cast<std::uint8_t>(rng.Index(0, 255));  // header, parameters
        errors += ReadDamaged(damaged) == Outcome::kError;
      }
      EXPECT_GT(errors, 0u);
    }
}

// ---- exact messages, on generated files ----

TEST(C3dCorrupt, TooShortForAHeader) {
  EXPECT_EQ(ErrorOf(std::vector<std::uint8_t>(100, 0x50)), "the file is 100 bytes, shorter than the 512-byte C3D header");
}

TEST(C3dCorrupt, WrongKeyByte) {
  auto bytes = BuildC3d(C3dSpec{});
  bytes[1] = 0x51;
  EXPECT_EQ(ErrorOf(bytes), "not a C3D file: header byte 1 is 0x51, not the C3D key 0x50");
}

TEST(C3dCorrupt, ParameterBlockBeyondTheFile) {
  auto bytes = BuildC3d(C3dSpec{});
  bytes[0] = 200;
  EXPECT_EQ(ErrorOf(bytes), "header byte 0 puts the parameter section at block 200 (byte 101888), past the end of "
                            "the 1344-byte file");
}

TEST(C3dCorrupt, UnknownProcessorType) {
  auto bytes = BuildC3d(C3dSpec{});
  bytes[512 + 3] = 0;
  EXPECT_EQ(ErrorOf(bytes), "parameter section at byte 512: processor type 0 is not 84 (Intel), 85 (DEC) or 86 (MIPS)");
}

TEST(C3dCorrupt, ParameterOffsetPointingBackIsALoop) {
  auto bytes = BuildC3d(C3dSpec{});
  // The first record is the POINT group at byte 516: name length, id, "POINT", then its offset word.
  bytes[516 + 7] = 0xF0;
  bytes[516 + 8] = 0xFF;  // -16
  EXPECT_EQ(ErrorOf(bytes), "parameter section: record \"POINT\" at byte 516: its offset to the next record is -16, "
                            "pointing back into the section (a loop)");
}

TEST(C3dCorrupt, ParameterDimensionsBeyondTheFile) {
  const auto bytes = BuildC3d(C3dSpec{});
  const c3d::Layout L = c3d::ParseLayout(bytes);
  const c3d::Parameter* labels = L.Find("POINT", "LABELS");
  ASSERT_NE(labels, nullptr);
  auto damaged = bytes;
  damaged[labels->data_offset - 2] = 255;
  damaged[labels->data_offset - 1] = 255;
  const std::string where = "parameter section: record \"LABELS\" at byte " + std::to_string(labels->record_offset);
  EXPECT_EQ(ErrorOf(damaged), where + ": its dimensions claim 65025 bytes of values but only 791 remain in the file");
  damaged[labels->data_offset - 2] = 3;
  damaged[labels->data_offset - 1] = 100;  // 300 bytes: within the file, but over the next records
  EXPECT_EQ(ErrorOf(damaged), where + ": its dimensions claim 300 bytes of values but the next record starts after 3");
}

TEST(C3dCorrupt, ParameterWithUnknownTypeOrTooManyDimensions) {
  const auto bytes = BuildC3d(C3dSpec{});
  const c3d::Layout L = c3d::ParseLayout(bytes);
  const c3d::Parameter* used = L.Find("POINT", "USED");
  ASSERT_NE(used, nullptr);
  const std::size_t type_at = used->data_offset - 2;  // USED is a scalar: type, ndims 0, then the value
  auto damaged = bytes;
  damaged[type_at] = 7;
  const std::string where = "parameter section: record \"USED\" at byte " + std::to_string(used->record_offset);
  EXPECT_EQ(ErrorOf(damaged), where + ": data type 7 is not -1 (char), 1 (byte), 2 (int16) or 4 (float)");
  damaged = bytes;
  damaged[type_at + 1] = 9;
  EXPECT_EQ(ErrorOf(damaged), where + ": 9 dimensions (at most 7 are allowed)");
  // A name holding a byte that is not UTF-8 (0xC9, Latin-1 "É") is quoted as that character: the message stays
  // valid UTF-8 for the terminal and the page.
  damaged = bytes;
  damaged[used->record_offset + 3] = 0xC9;
  damaged[type_at] = 7;
  EXPECT_EQ(ErrorOf(damaged), "parameter section: record \"U\xc3\x89" "ED\" at byte " + std::to_string(used->record_offset) +
                                  ": data type 7 is not -1 (char), 1 (byte), 2 (int16) or 4 (float)");
}

TEST(C3dCorrupt, AbsurdPointCountLeavesNoCompleteFrame) {
  auto bytes = BuildC3d(C3dSpec{});
  bytes[2] = 0xFF;
  bytes[3] = 0xFF;  // 65535 points
  EXPECT_EQ(ErrorOf(bytes), "the data section (block 3, byte 1024) holds no complete frame: the header claims 10 "
                            "frames of 1048560 bytes and 320 bytes remain");
}

TEST(C3dCorrupt, AbsurdLastFrameIsAPartialRead) {
  auto bytes = BuildC3d(C3dSpec{});
  bytes[8] = 0xFE;
  bytes[9] = 0xFF;  // last frame 65534
  const Trial t = ReadC3d(bytes);
  EXPECT_EQ(t.frames, 10u);
  EXPECT_EQ(t.source.declared_frames, 65534u);
  EXPECT_EQ(t.source.notes.back(), "the header claims 65534 frames, the file holds 10 complete frames; read those");
}

TEST(C3dCorrupt, DataStartInTheHeaderBlock) {
  C3dSpec spec;
  spec.point_parameters = false;  // no POINT:DATA_START to fall back on
  auto bytes = BuildC3d(spec);
  bytes[16] = 1;
  bytes[17] = 0;
  EXPECT_EQ(ErrorOf(bytes), "the data section start (header word 9, POINT:DATA_START) is block 1; block 1 is the header");
}

TEST(C3dCorrupt, ZeroFrameRate) {
  C3dSpec spec;
  spec.rate = 0.0;
  EXPECT_EQ(ErrorOf(BuildC3d(spec)), "the frame rate (header words 11-12 and POINT:RATE) is 0, not a positive rate");
}

TEST(C3dCorrupt, RecordCutByTheEndOfTheFile) {
  C3dSpec spec;
  spec.frames = 0;
  auto bytes = BuildC3d(spec);
  bytes.resize(530);  // the POINT group record (516-525) is whole; POINT:USED, from 526, is cut
  EXPECT_EQ(ErrorOf(bytes), "parameter section: the record at byte 526 is cut off by the end of the file");
}

}  // namespace
}  // namespace gapfill
