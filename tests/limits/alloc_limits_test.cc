// A reader never allocates more than a small multiple of the input's size, whatever the header claims.
//
// This executable replaces the global operator new/delete with counting versions (every allocation of the C++
// library and of gapfill goes through them) and measures the peak of live heap bytes while a reader runs, the
// returned Trial included. The budget, for an input of n bytes:
//
//     peak ≤ kBytesPerInputByte × n + kFixedBytes
//
// kBytesPerInputByte = 32, above the readers' worst honest cases (each is exercised below, measured ratio in
// brackets):
//   - a text file of only line breaks: each line is a 24-byte entry of the line table, and a line is ≥ 1 byte
//     (the table is sized once; a growing one briefly held old and new storage, 47 per byte) [24];
//   - text rows of empty cells: ",,," (3 bytes) is one marker sample of 3 doubles + 1 state (25 bytes) [17.5];
//   - a one-frame C3D of 20000 points: each label lives in several string vectors and a PointChannel [16.8];
//   - the real recordings of ../shared/data: samples (int16: 8 bytes give 25) and the kept file [at most 4.2].
// kFixedBytes = 1 MiB covers the messages, notes and small tables that do not grow with the input.
// A reader that sized anything by a header count (2^31 frames, 65535 points, 255×255×255 values) would blow
// through this by orders of magnitude: 2^31 frames of even one marker are 50 GiB.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "gapfill/c3d.h"
#include "gapfill/error.h"
#include "gapfill/formats.h"
#include "gapfill/text_formats.h"
#include "gtest/gtest.h"
#include "test_data.h"

// --- counting allocator ------------------------------------------------------------------------------------------
namespace {

std::atomic<std::size_t> g_live{0};
std::atomic<std::size_t> g_peak{0};

// Each block carries a header of max(16, alignment) bytes; its last 8 bytes hold the requested size.
void* Allocate(std::size_t n, std::size_t align) {
  const std::size_t head = align > 16 ? align : 16;
  void* raw = nullptr;
  if (align > 16) {
    const std::size_t total = (n + head + align - 1) / align * align;
    raw = std::aligned_alloc(align, total);
  } else {
    raw = std::malloc(n + head);
  }
  if (!raw) return nullptr;
  auto* p = static_cast<unsigned char*>(raw) + head;
  std::memcpy(p - sizeof(std::size_t), &n, sizeof n);
  const std::size_t live = g_live.fetch_add(n) + n;
  std::size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p;
}

void Release(void* p, std::size_t align) {
  if (!p) return;
  const std::size_t head = align > 16 ? align : 16;
  std::size_t n;
  std::memcpy(&n, static_cast<unsigned char*>(p) - sizeof(std::size_t), sizeof n);
  g_live.fetch_sub(n);
  std::free(static_cast<unsigned char*>(p) - head);
}

void* AllocateOrThrow(std::size_t n, std::size_t align) {
  if (void* p = Allocate(n, align)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return AllocateOrThrow(n, 0); }
void* operator new[](std::size_t n) { return AllocateOrThrow(n, 0); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return Allocate(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return Allocate(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return AllocateOrThrow(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return AllocateOrThrow(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return Allocate(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return Allocate(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { Release(p, 0); }
void operator delete[](void* p) noexcept { Release(p, 0); }
void operator delete(void* p, std::size_t) noexcept { Release(p, 0); }
void operator delete[](void* p, std::size_t) noexcept { Release(p, 0); }
void operator delete(void* p, const std::nothrow_t&) noexcept { Release(p, 0); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { Release(p, 0); }
void operator delete(void* p, std::align_val_t a) noexcept { Release(p, static_cast<std::size_t>(a)); }
void operator delete[](void* p, std::align_val_t a) noexcept { Release(p, static_cast<std::size_t>(a)); }
void operator delete(void* p, std::size_t, std::align_val_t a) noexcept { Release(p, static_cast<std::size_t>(a)); }
void operator delete[](void* p, std::size_t, std::align_val_t a) noexcept { Release(p, static_cast<std::size_t>(a)); }
void operator delete(void* p, std::align_val_t a, const std::nothrow_t&) noexcept {
  Release(p, static_cast<std::size_t>(a));
}
void operator delete[](void* p, std::align_val_t a, const std::nothrow_t&) noexcept {
  Release(p, static_cast<std::size_t>(a));
}

namespace gapfill {
namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr std::size_t kBytesPerInputByte = 32;
constexpr std::size_t kFixedBytes = std::size_t{1} << 20;

// What one reader did with one input: the peak of live heap bytes above what was live before (the returned Trial
// included, as it is destroyed inside), and its message when it threw gapfill::Error.
struct Outcome {
  std::size_t peak = 0;
  bool read = false;
  std::string message;
};

Outcome Measure(const std::function<Trial(ByteSpan)>& reader, const Bytes& input) {
  Outcome o;
  const std::size_t before = g_live.load();
  g_peak.store(before);
  try {
    const Trial t = reader(ByteSpan(input));
    o.read = true;
  } catch (const Error& e) {
    o.message = e.what();
  }
  o.peak = g_peak.load() - before;
  return o;
}

struct NamedReader {
  const char* name;
  Trial (*read)(ByteSpan);
};
const NamedReader kReaders[] = {{"ReadTrial", ReadTrial},         {"ReadC3d", ReadC3d},
                                {"ReadNexusCsv", ReadNexusCsv},   {"ReadQualisysTsv", ReadQualisysTsv},
                                {"ReadTrc", ReadTrc},             {"ReadPlainCsv", ReadPlainCsv}};

std::size_t Budget(std::size_t input_bytes) { return kBytesPerInputByte * input_bytes + kFixedBytes; }

// Every reader on `input` stays within the budget. Returns the ReadTrial outcome.
Outcome ExpectWithinBudget(const std::string& name, const Bytes& input) {
  Outcome first;
  for (const auto& r : kReaders) {
    const Outcome o = Measure(r.read, input);
    EXPECT_LE(o.peak, Budget(input.size()))
        << name << " (" << input.size() << " bytes) through " << r.name << ": peak " << o.peak << " bytes, "
        << (o.read ? "read" : "error: " + o.message);
    if (&r == &kReaders[0]) first = o;
  }
  return first;
}

// --- raw C3D files, written here byte by byte so that any header value can be absurd ------------------------------

void PutU16(Bytes& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void PutF32(Bytes& b, std::size_t at, float v) { std::memcpy(&b[at], &v, 4); }

// One parameter record (Intel). `dims` as stored (each 0-255); `data` follows them; `next` is the stored offset to
// the next record (a signed 16-bit value), by default "just after this record".
struct Record {
  int group = 1;  // negative: a group record
  std::string name;
  int type = 2;
  std::vector<int> dims;
  Bytes data;
  std::optional<int> next;
};

Record Int16(const std::string& name, int v) {
  Record r{1, name, 2, {}, Bytes(2)};
  PutU16(r.data, 0, static_cast<std::uint16_t>(v));
  return r;
}
Record Float(const std::string& name, float v) {
  Record r{1, name, 4, {}, Bytes(4)};
  PutF32(r.data, 0, v);
  return r;
}
Record Chars(int group, const std::string& name, std::vector<int> dims, const std::string& text) {
  return {group, name, -1, std::move(dims), Bytes(text.begin(), text.end())};
}

Bytes RecordBytes(const Record& r) {
  Bytes b = {static_cast<std::uint8_t>(r.name.size()), static_cast<std::uint8_t>(static_cast<std::int8_t>(r.group))};
  b.insert(b.end(), r.name.begin(), r.name.end());
  Bytes body;
  if (r.group > 0) {
    body = {static_cast<std::uint8_t>(static_cast<std::int8_t>(r.type)), static_cast<std::uint8_t>(r.dims.size())};
    for (int d : r.dims) body.push_back(static_cast<std::uint8_t>(d));
    body.insert(body.end(), r.data.begin(), r.data.end());
  }
  body.push_back(0);  // description length
  const std::size_t at = b.size();
  b.resize(at + 2);
  PutU16(b, at, static_cast<std::uint16_t>(r.next ? *r.next : static_cast<int>(body.size() + 2)));
  b.insert(b.end(), body.begin(), body.end());
  return b;
}

// A float-storage Intel C3D: header words, the parameter section from `records` (after group POINT), then
// `frames_present` frames of `points_present` valid points. The header may claim anything.
struct RawC3d {
  std::uint16_t header_points = 2;
  std::uint16_t header_first = 1;
  std::uint16_t header_last = 10;
  std::size_t points_present = 2;
  std::size_t frames_present = 10;
  std::vector<Record> records;
};

Bytes Build(const RawC3d& spec) {
  Bytes params;
  const Bytes group = RecordBytes({-1, "POINT", 0, {}, {}});
  params.insert(params.end(), group.begin(), group.end());
  for (const auto& r : spec.records) {
    const Bytes b = RecordBytes(r);
    params.insert(params.end(), b.begin(), b.end());
  }
  params.push_back(0);  // terminating record: name length 0
  params.push_back(0);
  const std::size_t blocks = (4 + params.size() + 511) / 512;
  const std::size_t data_block = 2 + blocks;
  Bytes out((data_block - 1) * 512 + spec.frames_present * spec.points_present * 16, 0);
  out[0] = 2;
  out[1] = 0x50;
  PutU16(out, 2, spec.header_points);
  PutU16(out, 6, spec.header_first);
  PutU16(out, 8, spec.header_last);
  PutF32(out, 12, -1.0f);
  PutU16(out, 16, static_cast<std::uint16_t>(data_block));
  PutU16(out, 18, 1);
  PutF32(out, 20, 100.0f);
  out[512 + 1] = 0x50;
  out[512 + 2] = static_cast<std::uint8_t>(blocks);
  out[512 + 3] = 84;
  std::copy(params.begin(), params.end(), out.begin() + 512 + 4);
  std::size_t at = (data_block - 1) * 512;
  for (std::size_t f = 0; f < spec.frames_present; ++f)
    for (std::size_t p = 0; p < spec.points_present; ++p, at += 16) {
      PutF32(out, at, 100.0f + static_cast<float>(f));
      PutF32(out, at + 4, 10.0f * static_cast<float>(p + 1));
      PutF32(out, at + 8, 1000.0f);
    }
  return out;
}

std::vector<Record> PointRecords(int used, const std::string& labels) {
  return {Int16("USED", used), Float("SCALE", -1.0f), Float("RATE", 100.0f),
          Chars(1, "LABELS", {4, static_cast<int>(labels.size() / 4)}, labels)};
}

// --- the corpus ----------------------------------------------------------------------------------------------------

std::vector<std::string> FilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "EXPECTED.tsv") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ReaderMemory, TheCountingAllocatorSeesTheReadersAllocations) {
  // The measurement itself: a 40-frame, 2-point file allocates at least its samples (and its copy of the file).
  RawC3d spec;
  spec.header_last = 40;
  spec.frames_present = 40;
  spec.records = PointRecords(2, "AAA BBB ");
  const Bytes file = Build(spec);
  const Outcome o = Measure(ReadC3d, file);
  ASSERT_TRUE(o.read) << o.message;
  EXPECT_GE(o.peak, file.size() + 40 * 2 * (3 * sizeof(double) + 1));
}

TEST(ReaderMemory, EveryMalformedCorpusFileStaysWithinItsBudgetInEveryReader) {
  const auto files = FilesUnder(GAPFILL_MALFORMED_CORPUS);
  ASSERT_GE(files.size(), 27u);
  for (const auto& f : files) ExpectWithinBudget(f, testing::ReadFileBytes(f));
}

TEST(ReaderMemory, EverySharedRecordingStaysWithinItsBudgetInEveryReader) {
  const auto dir = testing::SharedDataDir();
  if (!dir) GTEST_SKIP() << "SKIPPED: ../shared/data not found (bare clone)";
  const auto files = FilesUnder(*dir);
  ASSERT_GE(files.size(), 40u);
  double worst = 0;
  for (const auto& f : files) {
    if (f.size() > 3 && f.compare(f.size() - 3, 3, ".md") == 0) continue;
    const Bytes b = testing::ReadFileBytes(f);
    const Outcome o = ExpectWithinBudget(f, b);  // read or not (a Nexus model-outputs-only file is an error)
    worst = std::max(worst, static_cast<double>(o.peak) / static_cast<double>(b.size()));
  }
  RecordProperty("worst_peak_per_input_byte", std::to_string(worst));
}

// --- absurd C3D headers ----------------------------------------------------------------------------------------------

TEST(ReaderMemory, C3dClaimingTwoToThe31FramesReadsTheFramesPresent) {
  for (const char* how : {"POINT:FRAMES", "POINT:LONG_FRAMES", "TRIAL:ACTUAL_END_FIELD"}) {
    SCOPED_TRACE(how);
    RawC3d spec;
    spec.header_last = 0xFFFF;  // saturated: the count comes from a parameter
    spec.records = PointRecords(2, "AAA BBB ");
    if (std::string(how) == "POINT:FRAMES") spec.records.push_back(Float("FRAMES", 2147483648.0f));
    if (std::string(how) == "POINT:LONG_FRAMES") spec.records.push_back(Float("LONG_FRAMES", 2147483648.0f));
    if (std::string(how) == "TRIAL:ACTUAL_END_FIELD") {
      spec.records.push_back({-2, "TRIAL", 0, {}, {}});
      Record start{2, "ACTUAL_START_FIELD", 2, {2}, Bytes(4)};
      PutU16(start.data, 0, 1);
      Record end{2, "ACTUAL_END_FIELD", 2, {2}, Bytes(4)};
      PutU16(end.data, 0, 0xFFFF);
      PutU16(end.data, 2, 0x7FFF);  // 2^31 - 1
      spec.records.push_back(start);
      spec.records.push_back(end);
    }
    const Bytes file = Build(spec);
    const Outcome o = ExpectWithinBudget(how, file);
    ASSERT_TRUE(o.read) << o.message;
    const Trial t = ReadC3d(file);
    EXPECT_EQ(t.frames, 10u);
    EXPECT_GE(t.source.declared_frames, 2147483647u);
  }
}

TEST(ReaderMemory, C3dClaiming65535PointsInASmallFileIsRejected) {
  RawC3d spec;
  spec.header_points = 65535;
  spec.records = PointRecords(65535, "AAA BBB ");
  const Bytes file = Build(spec);
  const Outcome o = ExpectWithinBudget("65535 points", file);
  EXPECT_FALSE(o.read);
  EXPECT_EQ(o.message, "the data section (block 3, byte 1024) holds no complete frame: the header claims 10 frames "
                       "of 1048560 bytes and 320 bytes remain");
}

TEST(ReaderMemory, C3dOfOneFrameAndManyPointsStaysWithinItsBudget) {
  // The worst honest case per input byte: labels cost far more than one frame of samples.
  RawC3d spec;
  spec.header_points = 20000;
  spec.points_present = 20000;
  spec.header_last = 1;
  spec.frames_present = 1;
  spec.records = {Int16("USED", 20000), Float("SCALE", -1.0f), Float("RATE", 100.0f)};
  for (int k = 0; k < 80; ++k) {  // 80 LABELS parameters of 250 labels "Pnnnnnnn"
    std::string labels;
    for (int i = 0; i < 250; ++i) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "P%07d", k * 250 + i);
      labels += buf;
    }
    spec.records.push_back(Chars(1, k == 0 ? "LABELS" : "LABELS" + std::to_string(k + 1), {8, 250}, labels));
  }
  const Bytes file = Build(spec);
  const Outcome o = ExpectWithinBudget("one frame, 20000 points", file);
  ASSERT_TRUE(o.read) << o.message;
  RecordProperty("peak_per_input_byte", std::to_string(static_cast<double>(o.peak) / static_cast<double>(file.size())));
}

TEST(ReaderMemory, C3dParameterClaiming255Cubed255ValuesIsRejectedNamingIt) {
  for (int ndims : {3, 7}) {
    RawC3d spec;
    spec.records = PointRecords(2, "AAA BBB ");
    spec.records.push_back({1, "HUGE", 4, std::vector<int>(static_cast<std::size_t>(ndims), 255), Bytes(16)});
    const Bytes file = Build(spec);
    const Outcome o = ExpectWithinBudget("255^" + std::to_string(ndims), file);
    EXPECT_FALSE(o.read);
    const std::string claimed = ndims == 3 ? "66325500" : "280440836828437500";  // 4 × 255^n bytes
    EXPECT_NE(o.message.find("parameter section: record \"HUGE\" at byte "), std::string::npos) << o.message;
    EXPECT_NE(o.message.find(": its dimensions claim " + claimed + " bytes of values"), std::string::npos) << o.message;
  }
}

TEST(ReaderMemory, C3dCharParametersOf255By255OneByteStringsStayWithinTheBudget) {
  // 65025 one-byte strings: as std::strings they would cost 32 bytes each; the readers must not keep them all.
  for (const char* name : {"LABELS", "ANGLES", "UNITS"}) {
    SCOPED_TRACE(name);
    RawC3d spec;
    spec.records = {Int16("USED", 2), Float("SCALE", -1.0f), Float("RATE", 100.0f)};
    if (std::string(name) != "LABELS") spec.records.push_back(Chars(1, "LABELS", {4, 2}, "AAA BBB "));
    spec.records.push_back(Chars(1, name, {1, 255, 255}, std::string(65025, 'x')));
    const Bytes file = Build(spec);
    const Outcome o = ExpectWithinBudget(name, file);
    EXPECT_TRUE(o.read) << o.message;
  }
}

TEST(ReaderMemory, C3dWithTheMostParameterRecordsTheSectionCanHoldStaysWithinTheBudget) {
  // 255 blocks of the smallest records: every one becomes a Parameter.
  RawC3d spec;
  spec.records = PointRecords(2, "AAA BBB ");
  for (int i = 0; i < 17000; ++i) spec.records.push_back({1, "Z", 1, {}, Bytes(1)});
  const Bytes file = Build(spec);
  const Outcome o = ExpectWithinBudget("17000 records", file);
  EXPECT_TRUE(o.read) << o.message;
}

TEST(ReaderMemory, C3dParameterLoopsAndOverlapsAreRejectedSayingWhere) {
  struct Case {
    const char* what;
    int next;               // the "next" offset of the record HUGE
    std::vector<int> dims;  // HUGE's dimensions (int16)
    const char* message;
  };
  // POINT group at byte 516, then USED, SCALE, RATE, LABELS; HUGE follows at byte 593.
  const Case cases[] = {
      {"loop", -9, {}, "parameter section: record \"HUGE\" at byte 593: its offset to the next record is -9, "
                       "pointing back into the section (a loop)"},
      {"points inside itself", 1, {}, "parameter section: record \"HUGE\" at byte 593: its offset to the next "
                                      "record (1) points inside the record"},
      {"overlaps the next record", 8, {4}, "parameter section: record \"HUGE\" at byte 593: its dimensions claim 8 "
                                           "bytes of values but the next record starts after 3"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    RawC3d spec;
    spec.records = PointRecords(2, "AAA BBB ");
    Record r{1, "HUGE", 2, c.dims, Bytes(c.dims.empty() ? 2 : 8), c.next};
    spec.records.push_back(r);
    const Bytes file = Build(spec);
    const Outcome o = ExpectWithinBudget(c.what, file);
    EXPECT_FALSE(o.read);
    EXPECT_EQ(o.message, c.message);
  }
}

// --- absurd text headers ---------------------------------------------------------------------------------------------

TEST(ReaderMemory, TextHeadersClaimingTwoToThe31FramesAnd65535MarkersReadWhatIsThere) {
  std::string tsv = "NO_OF_FRAMES\t2147483648\nNO_OF_CAMERAS\t8\nNO_OF_MARKERS\t65535\nFREQUENCY\t100\n"
                    "NO_OF_ANALOG\t0\nANALOG_FREQUENCY\t0\nDESCRIPTION\t--\nTIME_STAMP\t2020-01-01, 00:00:00\n"
                    "DATA_INCLUDED\t3D\nMARKER_NAMES\tA\tB\n";
  std::string trc = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t"
                    "OrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t2147483648\t65535\tmm\t100\t1\t"
                    "2147483648\nFrame#\tTime\tA\t\t\tB\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n";
  for (int f = 0; f < 10; ++f) {
    const std::string v = std::to_string(100 + f) + "\t10\t1000\t" + std::to_string(200 + f) + "\t20\t1000";
    tsv += v + "\n";
    trc += std::to_string(f + 1) + "\t" + std::to_string(f / 100.0) + "\t" + v + "\n";
  }
  for (const auto& [name, text] : {std::pair{"tsv", tsv}, std::pair{"trc", trc}}) {
    SCOPED_TRACE(name);
    const Bytes b(text.begin(), text.end());
    const Outcome o = ExpectWithinBudget(name, b);
    ASSERT_TRUE(o.read) << o.message;
    const Trial t = ReadTrial(b);
    EXPECT_EQ(t.frames, 10u);
    EXPECT_EQ(t.markers(), 2u);
  }
}

TEST(ReaderMemory, CsvOfManyMarkersAndEmptyCellsStaysWithinTheBudget) {
  // 5000 markers, every cell empty: 3 bytes of input per sample, the text readers' worst honest ratio.
  std::string csv = "Frame";
  for (int m = 0; m < 5000; ++m) csv += ",M" + std::to_string(m) + "_X,M" + std::to_string(m) + "_Y,M" + std::to_string(m) + "_Z";
  csv = "# rate=100, units=mm\n" + csv + "\n";
  for (int f = 1; f <= 40; ++f) {
    csv += std::to_string(f) + ",1,2,3";
    for (int m = 1; m < 5000; ++m) csv += ",,,";
    csv += "\n";
  }
  const Bytes b(csv.begin(), csv.end());
  const Outcome o = ExpectWithinBudget("5000 markers", b);
  ASSERT_TRUE(o.read) << o.message;
  RecordProperty("peak_per_input_byte", std::to_string(static_cast<double>(o.peak) / static_cast<double>(b.size())));
}

TEST(ReaderMemory, TextOfOnlyLineBreaksStaysWithinTheBudget) {
  for (const char* start : {"Frame,A_X,A_Y,A_Z\n", "PathFileType\t4\t(X/Y/Z)\tx.trc\n", "NO_OF_FRAMES\t1\n"}) {
    std::string text = start;
    text += std::string(200000, '\n');
    const Bytes b(text.begin(), text.end());
    ExpectWithinBudget(start, b);
  }
}

// --- a big trial, quickly ------------------------------------------------------------------------------------------

TEST(ReaderMemory, TrialsBeyond65535FramesReadInEveryFormatWithinTheBudget) {
  Trial t = MakeEmptyTrial({"A", "B"}, 70000, 120.0, Units::kMillimetres);
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t m = 0; m < 2; ++m) {
      double* p = t.at(f, m);
      p[0] = 0.5 * static_cast<double>(f);
      p[1] = 100.0 * static_cast<double>(m + 1);
      p[2] = 1000.0 + std::sin(0.01 * static_cast<double>(f));
      if ((f + 13 * m) % 997 >= 5) t.state[t.sample(f, m)] = SampleState::kMeasured;
      else p[0] = p[1] = p[2] = 0.0;
    }
  for (FileFormat format : {FileFormat::kC3d, FileFormat::kTrc}) {  // binary, and text (the readers share lines)
    SCOPED_TRACE(FormatName(format));
    const Bytes file = WriteTrial(t, format);
    const Outcome o = Measure(ReadTrial, file);
    ASSERT_TRUE(o.read) << o.message;
    EXPECT_LE(o.peak, Budget(file.size()));
    const Trial back = ReadTrial(file);
    EXPECT_EQ(back.frames, 70000u);
    EXPECT_EQ(back.state, t.state);
  }
}

}  // namespace
}  // namespace gapfill
