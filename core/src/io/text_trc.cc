// TRC (Motion Analysis; OpenSim's marker format), tab-separated:
//   PathFileType  4  (X/Y/Z)  <name>
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//   <values of those keys>
//   Frame#  Time  <label>  ""  ""  <label>  ""  "" ...
//   ""  ""  X1  Y1  Z1  X2 ...
//   (an optional blank line)
//   <frame>  <time>  x  y  z ...      empty fields = a missing sample
// The markers are the labels of the names row; the header's NumMarkers is only compared (mac_gait_gaps.trc claims
// 66 for 33 names). The first frame is the first row's Frame#, not OrigDataStartFrame.
#include <map>

#include "gapfill/text_formats.h"
#include "io/text_common.h"

namespace gapfill {

using text::Cells;
using text::Fail;
using text::Line;

Trial ReadTrc(ByteSpan bytes) {
  const text::Lines lines = text::SplitLines(bytes);
  const auto& L = lines.lines;
  if (L.empty() || text::Trim(L[0].text).rfind("PathFileType", 0) != 0)
    Fail(1, 1, "not a TRC file: the first line does not start with PathFileType");
  if (L.size() < 5)
    Fail(L.back().number, 0,
         "the file ends inside the TRC header (it needs the PathFileType line, the keyword and value lines, the "
         "marker names and the X1/Y1/Z1 line)");

  // Keywords (line 2) and their values (line 3), matched by position.
  const Cells keys = text::SplitCells(L[1], '\t');
  const Cells values = text::SplitCells(L[2], '\t');
  std::map<std::string, std::pair<std::string_view, std::size_t>> header;  // key -> value, column
  for (std::size_t c = 0; c < keys.size(); ++c) {
    const std::string key = std::string(text::Trim(keys[c]));
    if (!key.empty()) header[key] = {text::Trim(values[c]), c + 1};
  }
  text::TrialBuilder builder(FileFormat::kTrc, "TRC");
  auto value = [&](const char* key) -> const std::pair<std::string_view, std::size_t>* {
    auto it = header.find(key);
    return it == header.end() || it->second.first.empty() ? nullptr : &it->second;
  };
  const auto* rate_cell = value("DataRate");
  if (!rate_cell) rate_cell = value("CameraRate");
  if (!rate_cell) Fail(L[2], 0, "the TRC header has no DataRate (nor CameraRate) value");
  const double rate = text::RequireRate(L[2], rate_cell->second, rate_cell->first);
  Units units = Units::kMillimetres;
  if (const auto* u = value("Units")) {
    const auto parsed = ParseUnits(u->first);
    if (!parsed) Fail(L[2], u->second, "the units " + text::Quote(u->first) + " are not mm, cm or m");
    units = *parsed;
  } else {
    builder.Note("the TRC header gives no Units; read as mm");
  }
  std::uint64_t declared_frames = 0;
  if (const auto* nf = value("NumFrames")) {
    const auto n = text::ParseInteger(nf->first);
    if (!n || *n < 0) Fail(L[2], nf->second, "NumFrames " + text::Quote(nf->first) + " is not a whole number");
    declared_frames = static_cast<std::uint64_t>(*n);
  }

  // Marker names: one every third column from column 3; trailing unnamed columns are not markers.
  const Cells names = text::SplitCells(L[3], '\t');
  std::vector<std::string> labels;
  std::vector<std::size_t> label_columns;
  for (std::size_t c = 2; c < names.size(); c += 3) {
    labels.push_back(text::CheckLabel(L[3], c + 1, names[c]));
    label_columns.push_back(c + 1);
  }
  while (!labels.empty() && labels.back().empty()) labels.pop_back();
  if (labels.empty()) Fail(L[3], 3, "the names row (Frame#, Time, then one name per marker) names no marker");
  for (std::size_t m = 0; m < labels.size(); ++m)
    if (labels[m].empty())
      Fail(L[3], label_columns[m],
           "the marker of columns " + std::to_string(label_columns[m]) + "-" + std::to_string(label_columns[m] + 2) +
               " has no name");
  const std::size_t markers = labels.size();
  if (const auto* nm = value("NumMarkers")) {
    const auto n = text::ParseInteger(nm->first);
    if (!n) Fail(L[2], nm->second, "NumMarkers " + text::Quote(nm->first) + " is not a whole number");
    if (*n != static_cast<std::int64_t>(markers))
      builder.Note("the header says NumMarkers " + std::to_string(*n) + " but the names row holds " +
                   std::to_string(markers) + " markers; read the " + text::Count(markers, "named marker"));
  }
  for (auto& l : labels) builder.AddPoint(std::move(l), PointKind::kMarker);

  // The coordinate row: X<k> Y<k> Z<k> under each name.
  const Cells coords = text::SplitCells(L[4], '\t');
  static constexpr char kAxes[] = {'x', 'y', 'z'};
  for (std::size_t m = 0; m < markers; ++m)
    for (std::size_t a = 0; a < 3; ++a) {
      const std::size_t c = 2 + 3 * m + a;
      const std::string cell = text::Lower(text::Trim(coords[c]));
      if (cell.empty() || cell[0] != kAxes[a])
        Fail(L[4], c + 1,
             "expected the coordinate name " + std::string(1, static_cast<char>(kAxes[a] - 32)) +
                 std::to_string(m + 1) + ", found " + text::Quote(text::Trim(coords[c])));
    }

  std::size_t begin = 5;
  while (begin < L.size() && text::Trim(L[begin].text).empty()) ++begin;  // the optional blank line
  const std::size_t need = 2 + 3 * markers;
  std::size_t rows_with_extras = 0, first_extra_line = 0, first_extra_column = 0;
  text::ForEachDataRow(
      lines, begin, '\t', need, "Frame#, Time and 3 per marker for " + text::Count(markers, "marker"), false,
      builder, [&](const Line& line, const Cells& cells) {
        const auto frame = text::ParseInteger(cells[0]);
        if (!frame) Fail(line, 1, "the frame number " + text::Quote(text::Trim(cells[0])) + " is not a whole number");
        text::RequireNumber(line, 2, cells[1], "the time");
        builder.BeginFrame(line, 1, *frame);
        for (std::size_t m = 0; m < markers; ++m) {
          const std::size_t c = 2 + 3 * m;
          builder.SetPoint(line, m, c + 1, cells[c], cells[c + 1], cells[c + 2]);
        }
        // Values beyond the named markers' columns (mac_gait_gaps.trc) have no name: counted, not read.
        for (std::size_t c = need; c < cells.size(); ++c)
          if (!text::Trim(cells[c]).empty()) {
            if (!rows_with_extras++) first_extra_line = line.number, first_extra_column = c + 1;
            break;
          }
      });
  if (rows_with_extras)
    builder.Note(text::Count(rows_with_extras, "row") + " hold values beyond the columns of the " +
                 text::Count(markers, "named marker") + " (first at " +
                 text::Where(first_extra_line, first_extra_column) + "); they have no marker name and were not read");
  return builder.Finish(bytes, rate, units, declared_frames, L.back().number);
}

std::vector<std::uint8_t> WriteTrc(const Trial& trial) {
  // A point without a label (C3D allows it) gets the name the C3D reader shows for it, so the file keeps every
  // marker and reads back with the same names.
  const std::vector<std::string> labels = text::LabelsNamingUnlabelled(trial);
  text::CheckWritable(trial, labels, '\t', false, "TRC");
  const std::string rate = text::FormatNumber(trial.rate);
  const std::string frames = std::to_string(trial.frames);
  std::string out = "PathFileType\t4\t(X/Y/Z)\tgapfill.trc\n"
                    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
                    "OrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + frames + "\t" + std::to_string(trial.markers()) + "\t" +
         std::string(UnitsName(trial.units)) + "\t" + rate + "\t" + std::to_string(trial.first_frame) + "\t" + frames +
         "\n";
  out += "Frame#\tTime";
  for (const auto& l : labels) out += "\t" + l + "\t\t";
  out += "\n\t";
  for (std::size_t m = 1; m <= trial.markers(); ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  text::AppendRows(out, trial, '\t', text::RowLead::kFrameAndTime, "\n");
  return text::ToBytes(out);
}

}  // namespace gapfill
