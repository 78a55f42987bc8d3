// gapfill-make-malformed OUTDIR: writes the corpus of deliberately malformed files that tests/ replays:
// truncations, flipped bytes, absurd counts, wrong text columns, non-UTF-8 labels, zero markers, one frame, all
// samples missing, a label holding NUL. Every file starts from a small valid trial generated here and written by
// gapfill's own writers, then is broken in one specific way, so each file tests one message. Deterministic: the
// same files every run.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "gapfill/c3d.h"
#include "gapfill/text_formats.h"
#include "gapfill/trial.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

// Eight markers on two rigid triangles and a pair, 60 frames at 100 Hz, in mm.
gapfill::Trial SmallTrial(std::size_t frames = 60) {
  std::vector<std::string> labels = {"LASI", "RASI", "SACR", "LKNE", "LANK", "LTOE", "RKNE", "RANK"};
  gapfill::Trial t = gapfill::MakeEmptyTrial(labels, frames, 100.0, gapfill::Units::kMillimetres);
  for (std::size_t f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / 100.0;
    for (std::size_t m = 0; m < labels.size(); ++m) {
      double* p = t.at(f, m);
      p[0] = 1000.0 * s + 100.0 * std::cos(0.5 * m) + 20.0 * std::sin(6.0 * s + m);
      p[1] = 150.0 * std::sin(0.5 * m) + 10.0 * std::cos(4.0 * s);
      p[2] = 1000.0 - 120.0 * m + 15.0 * std::sin(6.0 * s);
      t.state[t.sample(f, m)] = gapfill::SampleState::kMeasured;
    }
  }
  return t;
}

// The byte offset of a parameter's data in a C3D parameter section (Intel), or 0 when it is not there.
// Records: [name length (negative = locked)][group id][name][next offset int16][type][ndims][dims][data]...
std::size_t FindParameterData(const Bytes& c3d, const std::string& group, const std::string& name) {
  const std::size_t start = (static_cast<std::size_t>(c3d[0]) - 1) * 512 + 4;
  int group_id = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::size_t p = start;
    while (p + 2 < c3d.size()) {
      const int len = std::abs(static_cast<std::int8_t>(c3d[p]));
      const int id = static_cast<std::int8_t>(c3d[p + 1]);
      if (len == 0) break;
      const std::string n(reinterpret_cast<const char*>(&c3d[p + 2]), len);
      const std::size_t next_at = p + 2 + len;
      const int next = static_cast<std::int16_t>(c3d[next_at] | (c3d[next_at + 1] << 8));
      if (pass == 0 && id < 0 && n == group) group_id = -id;
      if (pass == 1 && id == group_id && n == name) {
        const int ndims = c3d[next_at + 3];
        return next_at + 4 + ndims;
      }
      if (next == 0) break;
      p = next_at + next;
    }
  }
  return 0;
}

void PutInt16(Bytes& b, std::size_t at, std::int16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}

Bytes Text(const std::string& s) { return Bytes(s.begin(), s.end()); }
std::string AsText(const Bytes& b) { return std::string(b.begin(), b.end()); }

struct Case {
  std::string name;
  std::function<Bytes()> make;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gapfill-make-malformed OUTDIR\n");
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  std::filesystem::create_directories(out);
  const Bytes c3d = gapfill::WriteC3d(SmallTrial());
  const std::size_t data_start = (static_cast<std::size_t>(c3d[16] | (c3d[17] << 8)) - 1) * 512;
  const std::string csv = AsText(gapfill::WritePlainCsv(SmallTrial()));
  const std::string trc = AsText(gapfill::WriteTrc(SmallTrial()));
  const std::string tsv = AsText(gapfill::WriteQualisysTsv(SmallTrial()));
  auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::size_t a = 0;
    for (std::size_t b; (b = s.find('\n', a)) != std::string::npos; a = b + 1) v.push_back(s.substr(a, b - a + 1));
    return v;
  };
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& l : v) s += l;
    return s;
  };
  auto patched = [&](std::function<void(Bytes&)> f) {
    Bytes b = c3d;
    f(b);
    return b;
  };
  const std::vector<Case> cases = {
      {"empty.c3d", [] { return Bytes{}; }},
      {"garbage.bin", [] { Bytes b(700); for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>((i * 7919u + 13u) % 251u); return b; }},
      {"c3d_truncated_header.c3d", [&] { return Bytes(c3d.begin(), c3d.begin() + 300); }},
      {"c3d_truncated_parameters.c3d", [&] { return Bytes(c3d.begin(), c3d.begin() + 512 + 200); }},
      {"c3d_truncated_data.c3d", [&] { return Bytes(c3d.begin(), c3d.begin() + data_start + (c3d.size() - data_start) / 2 + 5); }},
      {"c3d_parameter_block_past_end.c3d", [&] { return patched([](Bytes& b) { b[0] = 200; }); }},
      {"c3d_bad_processor.c3d", [&] { return patched([](Bytes& b) { b[512 + 3] = 99; }); }},
      {"c3d_absurd_point_count.c3d", [&] { return patched([&](Bytes& b) {
         PutInt16(b, 2, 30000);
         if (auto at = FindParameterData(b, "POINT", "USED")) PutInt16(b, at, 30000); }); }},
      {"c3d_absurd_frame_count.c3d", [&] { return patched([&](Bytes& b) {
         PutInt16(b, 8, 32000);
         if (auto at = FindParameterData(b, "POINT", "FRAMES")) PutInt16(b, at, 32000); }); }},
      {"c3d_data_start_past_end.c3d", [&] { return patched([&](Bytes& b) {
         PutInt16(b, 16, 4000);
         if (auto at = FindParameterData(b, "POINT", "DATA_START")) PutInt16(b, at, 4000); }); }},
      {"c3d_parameter_loop.c3d", [&] { return patched([&](Bytes& b) {
         // The first record's "next" offset points back at itself.
         const std::size_t p = 512 + 4, len = std::abs(static_cast<std::int8_t>(b[p]));
         PutInt16(b, p + 2 + len, static_cast<std::int16_t>(-static_cast<int>(2 + len))); }); }},
      {"c3d_parameter_overlap.c3d", [&] { return patched([&](Bytes& b) {
         // POINT:LABELS (char, dims [length, 8]) claims 9 labels: its values run into the next record.
         if (auto at = FindParameterData(b, "POINT", "LABELS")) b[at - 1] = 9; }); }},
      {"c3d_parameter_absurd_dims.c3d", [&] { return patched([&](Bytes& b) {
         // POINT:LABELS claims 255 x 255 characters, far more than the whole file.
         if (auto at = FindParameterData(b, "POINT", "LABELS")) b[at - 2] = b[at - 1] = 255; }); }},
      {"c3d_label_with_nul.c3d", [&] { return patched([&](Bytes& b) {
         // A C3D label may hold a NUL byte (it reads); the text writers must refuse it, since their readers
         // would (fuzz_roundtrip found them writing it).
         if (auto at = FindParameterData(b, "POINT", "LABELS")) b[at + 2] = 0; }); }},
      {"c3d_zero_markers.c3d", [&] { return patched([&](Bytes& b) {
         PutInt16(b, 2, 0);
         if (auto at = FindParameterData(b, "POINT", "USED")) PutInt16(b, at, 0); }); }},
      {"c3d_one_frame.c3d", [] { return gapfill::WriteC3d(SmallTrial(1)); }},
      {"c3d_all_missing.c3d", [] {
         gapfill::Trial t = SmallTrial();
         return gapfill::WriteC3d(gapfill::MakeEmptyTrial(t.labels, t.frames, t.rate, t.units)); }},
      {"c3d_flipped_header_bytes.c3d", [&] { return patched([](Bytes& b) { for (int i = 2; i < 24; ++i) b[i] ^= 0xFF; }); }},
      {"csv_wrong_column_count.csv", [&] { auto v = lines(csv); v[5] = "5,1.0,2.0\n"; return Text(join(v)); }},
      {"csv_non_numeric_cell.csv", [&] { auto v = lines(csv); v[3].replace(v[3].find(',') + 1, 0, "abc"); return Text(join(v)); }},
      {"csv_nan_cell.csv", [&] { auto v = lines(csv); const auto c = v[4].find(','); v[4] = v[4].substr(0, c + 1) + "nan" + v[4].substr(v[4].find(',', c + 1)); return Text(join(v)); }},
      {"csv_non_utf8_label.csv", [&] { std::string s = csv; const auto at = s.find("LASI"); s.replace(at, 4, "\xff\xfe\x80Z"); return Text(s); }},
      {"csv_zero_markers.csv", [] { return Text("Frame\n1\n2\n3\n"); }},
      {"csv_header_only.csv", [&] { return Text(lines(csv)[0]); }},
      {"csv_one_frame.csv", [] { return gapfill::WritePlainCsv(SmallTrial(1)); }},
      {"csv_all_missing.csv", [] {
         gapfill::Trial t = SmallTrial();
         return gapfill::WritePlainCsv(gapfill::MakeEmptyTrial(t.labels, t.frames, t.rate, t.units)); }},
      {"trc_truncated_header.trc", [&] { auto v = lines(trc); v.resize(3); return Text(join(v)); }},
      {"trc_wrong_column_count.trc", [&] { auto v = lines(trc); v[v.size() / 2] = "31\t0.3\t1.0\n"; return Text(join(v)); }},
      {"tsv_absurd_frame_count.tsv", [&] { std::string s = tsv; const auto at = s.find("NO_OF_FRAMES"); s.replace(at, s.find('\n', at) - at, "NO_OF_FRAMES\t999999999"); return Text(s); }},
      {"tsv_wrong_column_count.tsv", [&] { auto v = lines(tsv); v[v.size() - 3] = "1.0\t2.0\n"; return Text(join(v)); }},
  };
  for (const auto& c : cases) {
    const Bytes b = c.make();
    std::ofstream f(out / c.name, std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    if (!f) {
      std::fprintf(stderr, "gapfill-make-malformed: cannot write %s\n", (out / c.name).c_str());
      return 4;
    }
  }
  std::printf("wrote %zu malformed files to %s\n", cases.size(), out.c_str());
  return 0;
}
