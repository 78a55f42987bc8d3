#include "io/c3d_layout.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "gapfill/error.h"

namespace gapfill::c3d {
namespace {

constexpr std::size_t kBlock = 512;

[[noreturn]] void Fail(const std::string& message) { throw Error(ErrorKind::kInvalidInput, message); }

std::uint32_t Bits32(const Codec& c, const std::uint8_t* p) {
  if (c.processor == Processor::kMips)
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
  return (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) | p[0];
}

double VaxToDouble(const std::uint8_t* p) {
  // Word 0 (little-endian) holds sign, exponent and the high 7 mantissa bits; word 1 the low 16.
  const std::uint32_t bits = (std::uint32_t{p[1]} << 24) | (std::uint32_t{p[0]} << 16) |
                             (std::uint32_t{p[3]} << 8) | p[2];
  const bool negative = bits >> 31;
  const int exponent = static_cast<int>((bits >> 23) & 0xFF);
  if (exponent == 0) return negative ? std::nan("") : 0.0;  // sign 1, exponent 0: VAX reserved operand
  const double mantissa = static_cast<double>(0x800000u | (bits & 0x7FFFFFu));  // 0.1m × 2^24
  const double v = std::ldexp(mantissa, exponent - 128 - 24);
  return negative ? -v : v;
}

bool DoubleToVax(double v, std::uint8_t* p) {
  if (!std::isfinite(v)) return false;
  std::uint32_t bits = 0;
  if (v != 0.0) {
    int e = 0;
    const double f = std::frexp(std::fabs(v), &e);  // |v| = f × 2^e, f in [0.5, 1): VAX's 0.1m
    auto m = static_cast<std::uint64_t>(std::nearbyint(std::ldexp(f, 24)));
    if (m == (std::uint64_t{1} << 24)) {
      m >>= 1;
      ++e;
    }
    const int exponent = e + 128;
    if (exponent > 255) return false;
    if (exponent >= 1)
      bits = (v < 0 ? 0x80000000u : 0u) | (static_cast<std::uint32_t>(exponent) << 23) |
             static_cast<std::uint32_t>(m & 0x7FFFFFu);
    // exponent < 1: below the smallest VAX F (2^-128); stored as 0
  }
  p[0] = static_cast<std::uint8_t>(bits >> 16);
  p[1] = static_cast<std::uint8_t>(bits >> 24);
  p[2] = static_cast<std::uint8_t>(bits);
  p[3] = static_cast<std::uint8_t>(bits >> 8);
  return true;
}

}  // namespace

std::string TrimBlanks(std::string s) {
  auto blank = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.back())) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && blank(s[i])) ++i;
  return s.substr(i);
}

std::string UpperAscii(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string ProcessorName(Processor processor) {
  switch (processor) {
    case Processor::kIntel: return "Intel";
    case Processor::kDec: return "DEC";
    case Processor::kMips: return "MIPS";
  }
  return "unknown";
}

std::uint16_t Codec::U16(const std::uint8_t* p) const {
  if (processor == Processor::kMips) return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
  return static_cast<std::uint16_t>((p[1] << 8) | p[0]);
}

double Codec::F32(const std::uint8_t* p) const {
  if (processor == Processor::kDec) return VaxToDouble(p);
  const std::uint32_t bits = Bits32(*this, p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

void Codec::PutU16(std::uint8_t* p, std::uint16_t v) const {
  if (processor == Processor::kMips) {
    p[0] = static_cast<std::uint8_t>(v >> 8);
    p[1] = static_cast<std::uint8_t>(v);
  } else {
    p[0] = static_cast<std::uint8_t>(v);
    p[1] = static_cast<std::uint8_t>(v >> 8);
  }
}

bool Codec::PutF32(std::uint8_t* p, double v) const {
  if (processor == Processor::kDec) return DoubleToVax(v, p);
  if (!std::isfinite(v) || std::fabs(v) > FLT_MAX) return false;
  const float f = static_cast<float>(v);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  if (processor == Processor::kMips) {
    p[0] = static_cast<std::uint8_t>(bits >> 24);
    p[1] = static_cast<std::uint8_t>(bits >> 16);
    p[2] = static_cast<std::uint8_t>(bits >> 8);
    p[3] = static_cast<std::uint8_t>(bits);
  } else {
    p[0] = static_cast<std::uint8_t>(bits);
    p[1] = static_cast<std::uint8_t>(bits >> 8);
    p[2] = static_cast<std::uint8_t>(bits >> 16);
    p[3] = static_cast<std::uint8_t>(bits >> 24);
  }
  return true;
}

double RoundToF32(Processor processor, double v) {
  Codec c{processor};
  std::uint8_t b[4];
  if (!c.PutF32(b, v)) return std::nan("");
  return c.F32(b);
}

std::size_t Parameter::count() const {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

std::string Parameter::where() const {
  return (group.empty() ? std::string("?") : group) + ":" + name + " (at byte " + std::to_string(record_offset) + ")";
}

const Parameter* Layout::Find(const std::string& group, const std::string& name) const {
  // Group names can repeat (bigparlove has two PROCESSING groups): the first match wins.
  for (const auto& p : parameters)
    if (p.group == group && p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> Strings(ByteSpan bytes, const Layout&, const Parameter& p, std::size_t limit) {
  std::vector<std::string> out;
  if (p.type != -1 || p.data_size == 0) return out;
  const char* d = reinterpret_cast<const char*>(bytes.data + p.data_offset);
  if (p.dims.size() <= 1) {
    out.push_back(TrimBlanks(std::string(d, p.data_size)));
    return out;
  }
  const std::size_t len = p.dims[0];
  if (len == 0) return out;
  const std::size_t n = std::min(limit, p.data_size / len);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(TrimBlanks(std::string(d + i * len, len)));
  return out;
}

std::vector<double> Numbers(ByteSpan bytes, const Layout& layout, const Parameter& p, bool unsigned16) {
  std::vector<double> out;
  const std::uint8_t* d = bytes.data + p.data_offset;
  const std::size_t width = p.type == 4 ? 4 : p.type == 2 ? 2 : 1;
  const std::size_t n = p.data_size / width;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* q = d + i * width;
    if (p.type == 4) out.push_back(layout.codec.F32(q));
    else if (p.type == 2) out.push_back(unsigned16 ? layout.codec.U16(q) : layout.codec.I16(q));
    else out.push_back(q[0]);
  }
  return out;
}

namespace {

// The parameter records, from the section's 4-byte header to the terminating record (name length 0 or offset
// 0). Every count is checked against the bytes present before it is used.
std::vector<Parameter> ParseParameters(ByteSpan bytes, const Codec& codec, std::size_t start, std::size_t stop) {
  const std::uint8_t* b = bytes.data;
  const std::size_t size = bytes.size;
  std::vector<Parameter> params;
  std::map<int, std::string> groups;
  std::vector<int> group_ids;
  std::size_t pos = start;
  while (pos < stop) {
    if (pos + 2 > size) Fail("parameter section: the record at byte " + std::to_string(pos) + " is cut off by the end of the file");
    const int name_length = static_cast<std::int8_t>(b[pos]);
    if (name_length == 0) break;
    const int id = static_cast<std::int8_t>(b[pos + 1]);
    const std::size_t n = static_cast<std::size_t>(std::abs(name_length));
    const std::size_t offset_pos = pos + 2 + n;
    if (offset_pos + 2 > size)
      Fail("parameter section: the record at byte " + std::to_string(pos) + " is cut off by the end of the file");
    const std::string name = UpperAscii(TrimBlanks(std::string(reinterpret_cast<const char*>(b + pos + 2), n)));
    // The offset is unsigned 16-bit (records may exceed 32767 bytes), so it can only point forward; a value that
    // was meant as negative lands past the end of the section (or of the file) and is reported as a loop.
    const std::uint16_t offset = codec.U16(b + offset_pos);
    const std::size_t next = offset == 0 ? 0 : offset_pos + offset;
    const std::string here = "parameter section: record \"" + name + "\" at byte " + std::to_string(pos);
    if (next != 0 && (next > size || (next > stop && static_cast<std::int16_t>(offset) < 0))) {
      if (static_cast<std::int16_t>(offset) < 0)
        Fail(here + ": its offset to the next record is " + std::to_string(static_cast<std::int16_t>(offset)) +
             ", pointing back into the section (a loop)");
      Fail(here + ": the next record would start at byte " + std::to_string(next) + ", past the end of the " +
           std::to_string(size) + "-byte file");
    }
    if (next != 0 && offset < 2) Fail(here + ": its offset to the next record (" + std::to_string(offset) + ") points inside the record");
    const std::size_t body = offset_pos + 2;
    if (id == 0) Fail(here + ": group id 0 is neither a group (negative) nor a parameter (positive)");
    if (id < 0) {
      if (!groups.count(-id)) groups[-id] = name;
    } else {
      Parameter p;
      p.name = name;
      p.record_offset = pos;
      if (body + 2 > size) Fail(here + " is cut off by the end of the file");
      p.type = static_cast<std::int8_t>(b[body]);
      const int ndims = static_cast<std::int8_t>(b[body + 1]);
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        Fail(here + ": data type " + std::to_string(p.type) + " is not -1 (char), 1 (byte), 2 (int16) or 4 (float)");
      if (ndims < 0 || ndims > 7) Fail(here + ": " + std::to_string(ndims) + " dimensions (at most 7 are allowed)");
      if (body + 2 + static_cast<std::size_t>(ndims) > size) Fail(here + " is cut off by the end of the file");
      std::size_t values = 1;
      for (int d = 0; d < ndims; ++d) {
        p.dims.push_back(b[body + 2 + d]);
        values *= p.dims.back();  // at most 255^7: no overflow in 64 bits
      }
      p.data_offset = body + 2 + static_cast<std::size_t>(ndims);
      p.data_size = values * static_cast<std::size_t>(std::abs(p.type));
      const std::size_t end = p.data_offset + p.data_size;
      if (end > size)
        Fail(here + ": its dimensions claim " + std::to_string(p.data_size) + " bytes of values but only " +
             std::to_string(size - std::min(size, p.data_offset)) + " remain in the file");
      if (next != 0 && end > next)
        Fail(here + ": its dimensions claim " + std::to_string(p.data_size) + " bytes of values but the next record starts after " +
             std::to_string(next - p.data_offset));
      params.push_back(std::move(p));
      group_ids.push_back(id);
    }
    if (next == 0) break;
    pos = next;
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    auto g = groups.find(group_ids[i]);
    if (g != groups.end()) params[i].group = g->second;
  }
  return params;
}

}  // namespace

Layout ParseLayout(ByteSpan bytes) {
  const std::uint8_t* b = bytes.data;
  const std::size_t size = bytes.size;
  if (size < kBlock)
    Fail("the file is " + std::to_string(size) + " bytes, shorter than the 512-byte C3D header");
  if (b[1] != 0x50) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "not a C3D file: header byte 1 is 0x%02X, not the C3D key 0x50", b[1]);
    Fail(buf);
  }
  Layout L;
  const std::size_t parameter_block = b[0];
  if (parameter_block == 0) Fail("header byte 0 gives parameter block 0 (blocks are numbered from 1)");
  L.parameter_offset = (parameter_block - 1) * kBlock;
  if (L.parameter_offset + 4 > size)
    Fail("header byte 0 puts the parameter section at block " + std::to_string(parameter_block) + " (byte " +
         std::to_string(L.parameter_offset) + "), past the end of the " + std::to_string(size) + "-byte file");
  const int processor = b[L.parameter_offset + 3];
  if (processor < 84 || processor > 86)
    Fail("parameter section at byte " + std::to_string(L.parameter_offset) + ": processor type " +
         std::to_string(processor) + " is not 84 (Intel), 85 (DEC) or 86 (MIPS)");
  L.codec.processor = static_cast<Processor>(processor);
  const Codec& c = L.codec;

  // Header words (1-based, 16-bit): 2 points, 3 analog values per frame, 4 first frame, 5 last frame,
  // 7-8 scale, 9 data start block, 10 analog samples per frame, 11-12 frame rate.
  const std::size_t header_points = c.U16(b + 2);
  const std::size_t header_analog = c.U16(b + 4);
  const std::size_t header_first = c.U16(b + 6);
  const std::size_t header_last = c.U16(b + 8);
  const double header_scale = c.F32(b + 12);
  const std::size_t header_data_start = c.U16(b + 16);
  const std::size_t header_analog_per_frame = c.U16(b + 18);
  const double header_rate = c.F32(b + 20);

  // The parameter section ends at its terminating record; never read into the data section, nor beyond the 255
  // blocks its one-byte block count allows (which also bounds the records, and their memory, to about 21000).
  const std::size_t data_guess = header_data_start >= 2 ? (header_data_start - 1) * kBlock : size;
  std::size_t stop = data_guess > L.parameter_offset ? std::min(size, data_guess) : size;
  stop = std::min(stop, L.parameter_offset + 255 * kBlock);
  L.parameters = ParseParameters(bytes, c, L.parameter_offset + 4, stop);
  L.has_parameter_section = !L.parameters.empty();
  if (!L.has_parameter_section)
    L.notes.push_back("the file has no parameter groups: counts, scale, rate and data start come from the header");

  auto first_number = [&](const char* group, const char* name, bool unsigned16) -> std::optional<double> {
    const Parameter* p = L.Find(group, name);
    if (!p || p->type == -1 || p->data_size == 0) return std::nullopt;
    const double v = Numbers(bytes, L, *p, unsigned16).front();
    if (!std::isfinite(v)) return std::nullopt;
    return v;
  };

  // Points: the header count lays out the data; POINT:USED should agree.
  L.points = header_points;
  if (auto used = first_number("POINT", "USED", true); used && static_cast<std::size_t>(*used) != header_points)
    L.notes.push_back("POINT:USED is " + FormatNumber(*used) + " but the header says " + std::to_string(header_points) +
                      " points; the header count lays out the data");

  L.scale = header_scale;
  if (auto s = first_number("POINT", "SCALE", false)) L.scale = *s;
  if (!std::isfinite(L.scale) || std::fabs(L.scale) > 1e6)
    Fail("the point scale factor (header words 7-8 / POINT:SCALE) is " + FormatNumber(L.scale) + ", not a usable scale");
  L.float_storage = L.scale < 0;
  L.sample_bytes = L.float_storage ? 16 : 8;

  L.rate = header_rate;
  if (auto r = first_number("POINT", "RATE", false); r && *r > 0) L.rate = *r;
  if (!(L.rate > 0) || !std::isfinite(L.rate) || L.rate > 1e6)
    Fail("the frame rate (header words 11-12 and POINT:RATE) is " + FormatNumber(L.rate) + ", not a positive rate");

  // DATA_START is unsigned: bigparlove stores 188 (> 127), long files exceed 32767 blocks.
  std::size_t data_start = header_data_start;
  if (auto d = first_number("POINT", "DATA_START", true)) {
    if (header_data_start < 2) data_start = static_cast<std::size_t>(*d);
    else if (static_cast<std::size_t>(*d) != header_data_start)
      L.notes.push_back("POINT:DATA_START is " + FormatNumber(*d) + " but header word 9 says block " +
                        std::to_string(header_data_start) + "; the header is used");
  }
  if (data_start < 2)
    Fail("the data section start (header word 9, POINT:DATA_START) is block " + std::to_string(data_start) +
         "; block 1 is the header");
  L.data_offset = (data_start - 1) * kBlock;

  L.analog_values_per_frame = header_analog;
  L.analog_channels = header_analog_per_frame ? header_analog / header_analog_per_frame : 0;
  if (auto used = first_number("ANALOG", "USED", true)) L.analog_channels = static_cast<std::size_t>(*used);
  L.analog_rate = L.rate * static_cast<double>(header_analog_per_frame);
  if (auto r = first_number("ANALOG", "RATE", false); r && *r > 0) L.analog_rate = *r;
  if (L.analog_channels == 0) L.analog_rate = 0.0;

  // Frames. The header's 16-bit first/last frame numbers saturate at 65535 for long trials (or wrap); then the
  // count comes from POINT:LONG_FRAMES, TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (two 16-bit halves, low first)
  // or POINT:FRAMES (float, or two 16-bit halves), in that order; with none of them, every complete frame of the
  // data section is read (ezc3d writes POINT:FRAMES -1 beyond 65535 frames).
  L.first_frame = static_cast<std::int64_t>(header_first);
  std::optional<std::size_t> param_frames;
  bool param_frames_wide = false;  // stored so that it can exceed 65535
  if (const Parameter* p = L.Find("POINT", "FRAMES"); p && p->type != -1 && p->data_size) {
    const auto v = Numbers(bytes, L, *p, true);
    double n = v.front();
    param_frames_wide = p->type == 4 || (p->type == 2 && v.size() >= 2);
    if (p->type == 2 && v.size() >= 2) n = v[0] + 65536.0 * v[1];
    if (std::isfinite(n) && n >= 0 && n < 4294967296.0) param_frames = static_cast<std::size_t>(n);
  }
  std::optional<std::size_t> long_frames;
  if (auto v = first_number("POINT", "LONG_FRAMES", false); v && *v >= 0 && *v < 4294967296.0)
    long_frames = static_cast<std::size_t>(*v);
  auto field32 = [&](const char* name) -> std::optional<std::uint32_t> {
    const Parameter* p = L.Find("TRIAL", name);
    if (!p || p->type != 2 || p->data_size < 4) return std::nullopt;
    const auto v = Numbers(bytes, L, *p, true);
    return static_cast<std::uint32_t>(v[0]) | (static_cast<std::uint32_t>(v[1]) << 16);
  };
  const auto trial_start = field32("ACTUAL_START_FIELD");
  const auto trial_end = field32("ACTUAL_END_FIELD");

  const bool saturated = header_last == 0xFFFF || header_last < header_first ||
                         (param_frames_wide && param_frames && *param_frames > 0xFFFF);
  bool read_to_end = false;
  if (!saturated) {
    L.declared_frames = header_last - header_first + 1;
    if (param_frames && *param_frames != L.declared_frames)
      L.notes.push_back("POINT:FRAMES is " + std::to_string(*param_frames) + " but the header's frames " +
                        std::to_string(header_first) + "-" + std::to_string(header_last) + " make " +
                        std::to_string(L.declared_frames) + "; the header is used");
  } else if (long_frames) {
    L.declared_frames = *long_frames;
    L.notes.push_back("long trial: frame count from POINT:LONG_FRAMES");
  } else if (trial_start && trial_end && *trial_end >= *trial_start) {
    L.declared_frames = *trial_end - *trial_start + 1;
    L.first_frame = *trial_start;
    L.notes.push_back("long trial: frames from TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD");
  } else if (param_frames && *param_frames > 0 && (param_frames_wide || *param_frames != 0xFFFF)) {
    L.declared_frames = *param_frames;
    L.notes.push_back("long trial: frame count from POINT:FRAMES (header last frame " + std::to_string(header_last) + ")");
  } else {
    read_to_end = true;
  }

  L.frame_bytes = (L.points * 4 + L.analog_values_per_frame) * (L.float_storage ? 4 : 2);
  if (L.frame_bytes == 0) {
    L.frames = 0;
    if (read_to_end) L.declared_frames = 0;
    if (L.declared_frames) L.notes.push_back("the file has no points and no analog channels: no frames read");
    return L;
  }
  const std::size_t remaining = L.data_offset < size ? size - L.data_offset : 0;
  const std::size_t present = remaining / L.frame_bytes;
  if (read_to_end) {
    if (present == 0)
      Fail("the data section (block " + std::to_string(data_start) + ", byte " + std::to_string(L.data_offset) +
           ") holds no complete frame of " + std::to_string(L.frame_bytes) + " bytes");
    L.declared_frames = present;
    L.notes.push_back("the header's last frame is " + std::to_string(header_last) + " (first " +
                      std::to_string(header_first) + ") and no parameter gives the frame count: read the " +
                      std::to_string(present) + " complete frames of the data section");
  }
  L.frames = std::min(L.declared_frames, present);
  if (L.frames < L.declared_frames) {
    if (L.frames == 0)
      Fail("the data section (block " + std::to_string(data_start) + ", byte " + std::to_string(L.data_offset) +
           ") holds no complete frame: the header claims " + std::to_string(L.declared_frames) + " frames of " +
           std::to_string(L.frame_bytes) + " bytes and " + std::to_string(remaining) + " bytes remain");
    L.notes.push_back("the header claims " + std::to_string(L.declared_frames) + " frames, the file holds " +
                      std::to_string(L.frames) + " complete frames; read those");
  }
  return L;
}

Sample DecodeSample(const Layout& L, const std::uint8_t* p) {
  Sample s;
  const Codec& c = L.codec;
  if (L.float_storage) {
    for (int a = 0; a < 3; ++a) s.xyz[a] = c.F32(p + 4 * a);
    const double r = c.F32(p + 12);
    // The float holds the 16-bit residual/camera word's value: < 0, or ≥ 32768 (the word's sign bit, as in
    // Qualisys' 65535.0), is invalid.
    s.valid = !(r < 0) && r < 32768.0 && !std::isnan(r);
    for (double v : s.xyz)
      if (!std::isfinite(v)) s.valid = false;
  } else {
    const double k = std::fabs(L.scale);
    for (int a = 0; a < 3; ++a) s.xyz[a] = c.I16(p + 2 * a) * k;
    s.valid = c.I16(p + 6) >= 0;
  }
  if (s.xyz[0] == 0.0 && s.xyz[1] == 0.0 && s.xyz[2] == 0.0) s.valid = false;
  return s;
}

std::string EncodeFilledSample(const Layout& L, const double xyz[3], std::uint8_t* p) {
  static const char* kAxis[] = {"X", "Y", "Z"};
  const Codec& c = L.codec;
  std::uint8_t out[16] = {};
  bool all_zero = true;
  if (L.float_storage) {
    for (int a = 0; a < 3; ++a) {
      if (!c.PutF32(out + 4 * a, xyz[a])) return std::string(kAxis[a]) + " = " + FormatNumber(xyz[a]) + " cannot be stored as a float";
      if (c.F32(out + 4 * a) != 0.0) all_zero = false;
    }
    c.PutF32(out + 12, 0.0);
  } else {
    const double k = std::fabs(L.scale);
    if (!(k > 0)) return "the file's int16 scale factor is 0";
    for (int a = 0; a < 3; ++a) {
      const double q = std::nearbyint(xyz[a] / k);
      if (!(std::fabs(q) <= 32767.0))
        return std::string(kAxis[a]) + " = " + FormatNumber(xyz[a]) + " does not fit the file's int16 storage (scale " + FormatNumber(k) +
               ": at most ±" + FormatNumber(32767.0 * k) + ")";
      c.PutU16(out + 2 * a, static_cast<std::uint16_t>(static_cast<std::int16_t>(q)));
      if (q != 0.0) all_zero = false;
    }
    c.PutU16(out + 6, 0);
  }
  if (all_zero) return "the value rounds to (0, 0, 0), which C3D readers take as missing";
  std::memcpy(p, out, L.sample_bytes);
  return {};
}

}  // namespace gapfill::c3d
