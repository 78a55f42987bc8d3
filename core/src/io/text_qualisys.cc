// Qualisys Track Manager TSV export of 3D data (tab-separated, QTM writes CRLF):
//   [FILE_VERSION  2.0.0]  NO_OF_FRAMES  n   NO_OF_CAMERAS  c   NO_OF_MARKERS  m   FREQUENCY  f   ...
//   MARKER_NAMES  <name>  <name> ...   (TRAJECTORY_TYPES, EVENT, ... are skipped)
//   then either a column row "Frame  Time  <name> X  <name> Y  <name> Z ..." (QTM's "export time data" option)
//   or the data directly, with or without the Frame and Time columns.
// QTM writes coordinates in mm and gaps as empty cells or as 0.000 in all three coordinates; both read as missing.
// The header has no first frame: it is the Frame column's first value, else 1.
#include "gapfill/text_formats.h"
#include "io/text_common.h"

namespace gapfill {

using text::Cells;
using text::Fail;
using text::Line;

namespace {

bool IsHeaderKey(std::string_view cell) {
  const std::string_view s = text::Trim(cell);
  if (s.empty() || !(s[0] >= 'A' && s[0] <= 'Z')) return false;
  for (char c : s)
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

Trial ReadQualisysTsv(ByteSpan bytes) {
  const text::Lines lines = text::SplitLines(bytes);
  const auto& L = lines.lines;
  text::TrialBuilder builder(FileFormat::kQualisysTsv, "QTM TSV");
  std::size_t i = 0;
  std::optional<std::uint64_t> declared_frames, declared_markers;
  std::optional<double> rate;
  std::vector<std::string> names;
  const Line* names_line = nullptr;
  for (; i < L.size(); ++i) {
    const Cells cells = text::SplitCells(L[i], '\t');
    if (!IsHeaderKey(cells[0])) break;
    const std::string key(text::Trim(cells[0]));
    auto count = [&]() -> std::uint64_t {
      const auto n = text::ParseInteger(cells[1]);
      if (!n || *n < 0) Fail(L[i], 2, key + " " + text::Quote(text::Trim(cells[1])) + " is not a whole number");
      return static_cast<std::uint64_t>(*n);
    };
    if (key == "NO_OF_FRAMES") {
      declared_frames = count();
    } else if (key == "NO_OF_MARKERS") {
      declared_markers = count();
    } else if (key == "FREQUENCY") {
      if (text::Lower(text::Trim(cells[1])) == "ext")
        throw Error(ErrorKind::kUnsupported, text::Where(L[i].number, 2) +
                                                 ": FREQUENCY is EXT (external timebase, edge triggered): the "
                                                 "frame rate is not in the file");
      rate = text::RequireRate(L[i], 2, cells[1]);
    } else if (key == "DATA_INCLUDED") {
      const std::string what(text::Trim(cells[1]));
      if (text::Lower(what) != "3d")
        throw Error(ErrorKind::kUnsupported,
                    text::Where(L[i].number, 2) + ": DATA_INCLUDED is " + text::Quote(what) +
                        "; gapfill reads 3D marker data only");
    } else if (key == "MARKER_NAMES") {
      names_line = &L[i];
      for (std::size_t c = 1; c < cells.used(); ++c) {
        names.push_back(text::CheckLabel(L[i], c + 1, cells[c]));
        if (names.back().empty()) Fail(L[i], c + 1, "an empty marker name");
      }
    }
  }
  if (i == 0) Fail(1, 1, "not a Qualisys TSV file: the first line is not a header keyword such as NO_OF_FRAMES");
  if (i == L.size()) Fail(L.back().number, 0, "the file ends inside the TSV header: no data follows");
  if (!rate) Fail(L[i].number, 0, "the TSV header has no FREQUENCY line");
  if (!names_line) Fail(L[i].number, 0, "the TSV header has no MARKER_NAMES line");
  if (names.empty()) Fail(*names_line, 2, "MARKER_NAMES lists no marker");
  const std::size_t markers = names.size();
  if (declared_markers && *declared_markers != markers)
    builder.Note("the header says NO_OF_MARKERS " + std::to_string(*declared_markers) + " but MARKER_NAMES lists " +
                 std::to_string(markers) + "; read the " + text::Count(markers, "named marker"));
  for (const auto& n : names) builder.AddPoint(n, PointKind::kMarker);

  // Leading columns: from the column row, else from the width of the first data row.
  bool has_frame = false, has_time = false;
  const Cells first = text::SplitCells(L[i], '\t');
  double probe = 0.0;
  if (text::ParseNumber(first[0], probe) == text::CellKind::kBad) {
    std::size_t c = 0;
    if (text::Lower(text::Trim(first[c])) == "frame") has_frame = true, ++c;
    if (text::Lower(text::Trim(first[c])) == "time") has_time = true, ++c;
    static constexpr const char* kAxes[] = {" X", " Y", " Z"};
    for (std::size_t m = 0; m < markers; ++m)
      for (int a = 0; a < 3; ++a, ++c) {
        const std::string expected = names[m] + kAxes[a];
        if (text::Trim(first[c]) != expected)
          Fail(L[i], c + 1, "expected the column " + text::Quote(expected) + " (from MARKER_NAMES), found " +
                                text::Quote(text::Trim(first[c])));
      }
    if (first.used() > c)
      throw Error(ErrorKind::kUnsupported, text::Where(L[i].number, c + 1) + ": the column " +
                                               text::Quote(text::Trim(first[c])) +
                                               " is not an X, Y or Z column of a marker");
    ++i;
  } else if (first.used() == 3 * markers + 2) {
    has_frame = has_time = true;
  } else if (first.used() != 3 * markers) {
    Fail(L[i], 0,
         "the first data row has " + std::to_string(first.used()) + " cells; " + std::to_string(markers) +
             " markers need " + std::to_string(3 * markers) + " (or " + std::to_string(3 * markers + 2) +
             " with Frame and Time)");
  }
  if (!has_frame || !has_time)
    builder.Note(std::string("the data has no ") + (has_frame ? "Time" : has_time ? "Frame" : "Frame and Time") +
                 " column" + (has_frame || has_time ? "" : "s") + (has_frame ? "" : "; the first frame is taken as 1"));
  const std::size_t lead = (has_frame ? 1 : 0) + (has_time ? 1 : 0);
  std::int64_t next_frame = 1;
  text::ForEachDataRow(lines, i, '\t', lead + 3 * markers,
                       std::string(has_frame ? "Frame, " : "") + (has_time ? "Time and " : "") + "3 per marker for " +
                           text::Count(markers, "marker"),
                       false, builder, [&](const Line& line, const Cells& cells) {
                         if (cells.used() > lead + 3 * markers)
                           Fail(line, cells.used(), "a value beyond the last marker column");
                         std::int64_t frame = next_frame++;
                         if (has_frame) {
                           const auto f = text::ParseInteger(cells[0]);
                           if (!f)
                             Fail(line, 1, "the frame number " + text::Quote(text::Trim(cells[0])) +
                                               " is not a whole number");
                           frame = *f;
                         }
                         if (has_time) text::RequireNumber(line, has_frame ? 2 : 1, cells[has_frame ? 1 : 0], "the time");
                         builder.BeginFrame(line, 1, frame);
                         for (std::size_t m = 0; m < markers; ++m) {
                           const std::size_t c = lead + 3 * m;
                           builder.SetPoint(line, m, c + 1, cells[c], cells[c + 1], cells[c + 2], true);
                         }
                       });
  return builder.Finish(bytes, *rate, Units::kMillimetres, declared_frames.value_or(0), L.back().number);
}

std::vector<std::uint8_t> WriteQualisysTsv(const Trial& input) {
  text::CheckWritable(input, input.file_labels, '\t', false, "Qualisys TSV");
  // QTM's TSV is in mm: a trial in other units is scaled on a copy.
  Trial scaled;
  const Trial* t = &input;
  if (input.units != Units::kMillimetres) {
    scaled = input;
    ConvertUnits(scaled, Units::kMillimetres);
    t = &scaled;
  }
  const char* eol = "\r\n";
  std::string out;
  out += "NO_OF_FRAMES\t" + std::to_string(t->frames) + eol;
  out += std::string("NO_OF_CAMERAS\t0") + eol;
  out += "NO_OF_MARKERS\t" + std::to_string(t->markers()) + eol;
  out += "FREQUENCY\t" + text::FormatNumber(t->rate) + eol;
  out += std::string("NO_OF_ANALOG\t0") + eol + "ANALOG_FREQUENCY\t0" + eol + "DESCRIPTION\t--" + eol +
         "DATA_INCLUDED\t3D" + eol + "MARKER_NAMES";
  for (const auto& l : t->file_labels) out += "\t" + l;
  out += eol;
  out += "Frame\tTime";
  for (const auto& l : t->file_labels) out += "\t" + l + " X\t" + l + " Y\t" + l + " Z";
  out += eol;
  text::AppendRows(out, *t, '\t', text::RowLead::kFrameAndTime, eol);
  return text::ToBytes(out);
}

}  // namespace gapfill
