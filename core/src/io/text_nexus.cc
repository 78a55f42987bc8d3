// Vicon Nexus CSV exports. A file is a series of blocks, each "<name>" / "<rate>[,Hz]" / column headers / rows,
// ended by a blank line: Devices, Model Outputs, Trajectories, ... Only the Trajectories block is read; the others
// are kept byte for byte when the trial is written back as Nexus CSV.
//   Nexus 1.x: [Title/Date:/Time:/Type:/Description:/Notes: lines] TRAJECTORIES / 100,Hz / ,LFHD,,,RFHD,,,... /
//              Field #,X,Y,Z,... / rows "<frame>,x,y,z,...". No units row: mm.
//   Nexus 2.x: Trajectories / 100 / ,,Subject:LFHD,,,... / Frame,Sub Frame,X,Y,Z,... / ,,mm,mm,mm,... / rows.
// Empty cells are missing samples. Labels are kept as in the file, subject prefix included ("Subject:LFHD"): a file
// may hold several subjects with the same marker names, and the C3D export keeps the same labels.
// A Nexus 1.x Trajectories block also holds Plug-in Gait model points (vicon_nexus18_trajectories_static.csv):
// they are told from markers by their labels (ClassifyNexusPoints) and kept, not filled.
#include <algorithm>
#include <cctype>
#include <set>

#include "gapfill/text_formats.h"
#include "io/point_labels.h"
#include "io/text_common.h"
#include "io/text_nexus.h"

namespace gapfill {

using text::Cells;
using text::Fail;
using text::Line;

namespace text {

namespace {

bool EndsWith(const std::string& s, std::string_view suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The kind that a Vicon model output's name says (the C3D lists these in POINT:ANGLES, ... instead), or kMarker.
PointKind KindFromModelOutputName(const std::string& name) {
  const std::string low = Lower(name);
  if (EndsWith(low, "angles") || EndsWith(low, "angle")) return PointKind::kAngle;
  if (low.find("groundreaction") != std::string::npos) return PointKind::kReaction;
  if (EndsWith(low, "force") || EndsWith(low, "forces")) return PointKind::kForce;
  if (EndsWith(low, "moment") || EndsWith(low, "moments")) return PointKind::kMoment;
  if (EndsWith(low, "power") || EndsWith(low, "powers")) return PointKind::kPower;
  return PointKind::kMarker;
}

}  // namespace

std::vector<PointKind> ClassifyNexusPoints(const std::vector<std::string>& labels) {
  std::vector<PointKind> kinds(labels.size(), PointKind::kMarker);
  bool model_outputs = false;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    kinds[i] = KindFromModelOutputName(io::WithoutSubject(labels[i]));
    model_outputs = model_outputs || kinds[i] != PointKind::kMarker;
  }
  io::ClassifyByLabel(labels, model_outputs, kinds);
  return kinds;
}

namespace {

// A line that opens a block: a name alone, then a line whose first cell is the rate ("100" or "100,Hz").
bool OpensBlock(const Lines& lines, std::size_t i) {
  if (i + 1 >= lines.lines.size()) return false;
  // Cheap test first (this runs on every line): after the first cell, nothing but separators and blanks.
  const std::string_view text = lines.lines[i].text;
  const std::size_t comma = text.find(',');
  if (comma != std::string_view::npos && text.find_first_not_of(", \t", comma) != std::string_view::npos)
    return false;
  const Cells a = SplitCells(lines.lines[i], ',');
  const Cells b = SplitCells(lines.lines[i + 1], ',');
  if (a.used() != 1 || b.used() < 1 || b.used() > 2) return false;
  double v = 0.0;
  if (ParseNumber(a[0], v) != CellKind::kBad) return false;
  if (ParseNumber(b[0], v) != CellKind::kNumber) return false;
  return b.used() == 1 || Lower(Trim(b[1])) == "hz";
}

}  // namespace

NexusLayout ParseNexusLayout(const Lines& lines) {
  NexusLayout out;
  const auto& L = lines.lines;
  for (std::size_t i = 0; i < L.size(); ++i)
    if (OpensBlock(lines, i)) out.blocks.push_back({std::string(Trim(SplitCells(L[i], ',')[0])), L[i].number, i});
  const NexusBlockStart* traj = nullptr;
  for (const auto& b : out.blocks)
    if (Lower(b.name) == "trajectories") {
      traj = &b;
      break;
    }
  if (!traj) {
    if (out.blocks.empty())
      throw Error(ErrorKind::kInvalidInput,
                  "no Trajectories block: no Vicon Nexus block (a name line followed by a rate line) was found");
    std::string list;
    for (const auto& b : out.blocks)
      list += (list.empty() ? "" : ", ") + Quote(b.name) + " (line " + std::to_string(b.line) + ")";
    throw Error(ErrorKind::kUnsupported,
                "no Trajectories block: the file holds only the block" + std::string(out.blocks.size() > 1 ? "s " : " ") +
                    list + "; gapfill reads marker trajectories from the Trajectories block of a Nexus CSV export");
  }
  const std::size_t b = traj->index;
  out.block_begin = b;
  const Line& rate_line = L[b + 1];
  out.rate = RequireRate(rate_line, 1, SplitCells(rate_line, ',')[0]);
  if (b + 3 >= L.size()) Fail(L.back(), 0, "the file ends inside the Trajectories block header");
  const Line& names_line = L[b + 2];
  const Line& fields_line = L[b + 3];
  const Cells names = SplitCells(names_line, ',');
  const Cells fields = SplitCells(fields_line, ',');
  const std::string f0 = Lower(Trim(fields[0]));
  if (f0 == "field #") {
    out.lead = 1;
    out.variant = "Nexus 1.x";
  } else if (f0 == "frame" && Lower(Trim(fields[1])) == "sub frame") {
    out.lead = 2;
    out.variant = "Nexus 2.x";
  } else {
    Fail(fields_line, 1,
         "expected 'Frame,Sub Frame,X,Y,Z,...' (Nexus 2) or 'Field #,X,Y,Z,...' (Nexus 1) under the trajectory names, "
         "found " + Quote(Trim(fields[0])));
  }
  const std::size_t used = fields.used();
  if (used <= out.lead) Fail(fields_line, out.lead + 1, "the Trajectories block has no X,Y,Z columns");
  if ((used - out.lead) % 3 != 0)
    Fail(fields_line, used, "the coordinate columns do not come in X,Y,Z triples (" +
                                std::to_string(used - out.lead) + " columns)");
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (std::size_t c = out.lead; c < used; ++c)
    if (Lower(Trim(fields[c])) != kAxes[(c - out.lead) % 3])
      Fail(fields_line, c + 1,
           "expected the column " + Quote(std::string(1, static_cast<char>(kAxes[(c - out.lead) % 3][0] - 32))) +
               ", found " + Quote(Trim(fields[c])));
  for (std::size_t c = out.lead; c < used; c += 3) {
    std::string label = CheckLabel(names_line, c + 1, names[c]);
    if (label.empty())
      Fail(names_line, c + 1,
           "the trajectory of columns " + std::to_string(c + 1) + "-" + std::to_string(c + 3) + " has no name");
    out.labels.push_back(std::move(label));
  }
  // The units row (Nexus 2): a blank lead, then one unit per coordinate column; all must be the same length unit.
  std::size_t next = b + 4;
  out.units = Units::kMillimetres;
  if (next < L.size()) {
    const Cells units = SplitCells(L[next], ',');
    double v = 0.0;
    if (Trim(units[0]).empty() && ParseNumber(units[out.lead], v) == CellKind::kBad) {
      std::optional<Units> common;
      for (std::size_t c = out.lead; c < used; ++c) {
        const auto u = ParseUnits(units[c]);
        if (!u)
          throw Error(ErrorKind::kUnsupported, Where(L[next].number, c + 1) + ": the unit " +
                                                   Quote(Trim(units[c])) +
                                                   " of a trajectory column is not a length (mm, cm or m)");
        if (common && *u != *common)
          throw Error(ErrorKind::kUnsupported,
                      Where(L[next].number, c + 1) + ": trajectory columns in different units (" +
                          std::string(UnitsName(*common)) + " and " + std::string(UnitsName(*u)) + ")");
        common = u;
      }
      out.units = *common;
      out.has_units_row = true;
      ++next;
    }
  }
  out.data_begin = next;
  return out;
}

}  // namespace text

Trial ReadNexusCsv(ByteSpan bytes) {
  const text::Lines lines = text::SplitLines(bytes);
  if (lines.lines.empty()) throw Error(ErrorKind::kInvalidInput, "the file is empty");
  const text::NexusLayout layout = text::ParseNexusLayout(lines);
  text::TrialBuilder builder(FileFormat::kNexusCsv, layout.variant);
  const std::vector<PointKind> kinds = text::ClassifyNexusPoints(layout.labels);
  for (std::size_t p = 0; p < kinds.size(); ++p) builder.AddPoint(layout.labels[p], kinds[p]);
  const std::size_t points = layout.labels.size();
  const std::size_t lead = layout.lead;
  const std::size_t need = lead + 3 * points;
  const std::size_t end = text::ForEachDataRow(
      lines, layout.data_begin, ',', need,
      std::string(lead == 2 ? "Frame, Sub Frame" : "Field #") + " and 3 per trajectory for " +
          text::Count(points, "trajectory"),
      true, builder, [&](const Line& line, const Cells& cells) {
        if (cells.used() > need) Fail(line, cells.used(), "a value beyond the last trajectory column");
        const auto frame = text::ParseInteger(cells[0]);
        if (!frame) Fail(line, 1, "the frame number " + text::Quote(text::Trim(cells[0])) + " is not a whole number");
        if (lead == 2 && !text::ParseInteger(cells[1]))
          Fail(line, 2, "the sub frame " + text::Quote(text::Trim(cells[1])) + " is not a whole number");
        builder.BeginFrame(line, 1, *frame);
        for (std::size_t p = 0; p < points; ++p) {
          const std::size_t c = lead + 3 * p;
          builder.SetPoint(line, p, c + 1, cells[c], cells[c + 1], cells[c + 2]);
        }
      });
  // A blank line ends the block; what follows must be another block (or nothing), not more rows.
  for (std::size_t k = end; k < lines.lines.size(); ++k) {
    if (text::Trim(lines.lines[k].text).find_first_not_of(",") == std::string_view::npos) continue;
    const bool block = std::any_of(layout.blocks.begin(), layout.blocks.end(),
                                   [&](const text::NexusBlockStart& b) { return b.index == k; });
    if (!block)
      Fail(lines.lines[end], 0,
           "an empty line inside the Trajectories data (more rows follow at line " +
               std::to_string(lines.lines[k].number) + ")");
    break;
  }
  std::string others;
  std::size_t count = 0;
  for (const auto& b : layout.blocks)
    if (b.index != layout.block_begin)
      others += (count++ ? ", " : "") + text::Quote(b.name) + " (line " + std::to_string(b.line) + ")";
  if (count)
    builder.Note("the file also holds the block" + std::string(count > 1 ? "s " : " ") + others +
                 "; not read, kept when the trial is written back as Nexus CSV");
  const std::size_t last = end < lines.lines.size() ? lines.lines[end].number : lines.lines.back().number;
  return builder.Finish(bytes, layout.rate, layout.units, 0, last);
}

namespace {

// The Trajectories block header of a new file.
void AppendBlockHeader(std::string& out, const Trial& t, bool nexus1, const char* eol) {
  out += nexus1 ? "TRAJECTORIES" : "Trajectories";
  out += eol;
  out += text::FormatNumber(t.rate) + (nexus1 ? ",Hz" : "") + eol;
  out += nexus1 ? "" : ",";
  for (const auto& l : t.file_labels) {
    out += ",";
    text::AppendCsvCell(out, l);
    out += ",,";
  }
  out += eol;
  out += nexus1 ? "Field #" : "Frame,Sub Frame";
  for (std::size_t m = 0; m < t.markers(); ++m) out += ",X,Y,Z";
  out += eol;
  if (!nexus1) {
    out += ",";
    const std::string u(UnitsName(t.units));
    for (std::size_t m = 0; m < t.markers(); ++m) out += "," + u + "," + u + "," + u;
    out += eol;
  }
}

// The trial's rows into the source file's Trajectories block, when the trial still matches that block (same points,
// frames, rate, units): model points and other blocks come from the source bytes. nullopt when it does not match.
std::optional<std::string> RewriteSource(const Trial& t) {
  const auto& src = t.source;
  if (src.format != FileFormat::kNexusCsv || src.bytes.empty()) return std::nullopt;
  text::Lines lines;
  text::NexusLayout layout;
  try {
    lines = text::SplitLines(src.bytes);
    layout = text::ParseNexusLayout(lines);
  } catch (const Error&) {
    return std::nullopt;
  }
  if (layout.labels.size() != src.points.size() || layout.rate != t.rate || layout.units != t.units ||
      src.marker_points.size() != t.markers())
    return std::nullopt;
  std::vector<std::ptrdiff_t> marker_of_point(layout.labels.size(), -1);
  for (std::size_t m = 0; m < t.markers(); ++m) {
    const std::size_t p = src.marker_points[m];
    if (p >= layout.labels.size() || layout.labels[p] != t.file_labels[m]) return std::nullopt;
    marker_of_point[p] = static_cast<std::ptrdiff_t>(m);
  }
  const auto& L = lines.lines;
  std::size_t end = layout.data_begin;
  while (end < L.size() && !text::IsBlank(text::SplitCells(L[end], ','))) ++end;
  if (end - layout.data_begin != t.frames) return std::nullopt;
  const char* base = reinterpret_cast<const char*>(src.bytes.data());
  const bool crlf = L[0].text.data() + L[0].text.size() < base + src.bytes.size() &&
                    L[0].text.data()[L[0].text.size()] == '\r';
  const char* eol = crlf ? "\r\n" : "\n";
  const std::size_t lead = layout.lead;
  std::string out(base, static_cast<std::size_t>(L[layout.data_begin].text.data() - base));
  for (std::size_t f = 0; f < t.frames; ++f) {
    const Line& line = L[layout.data_begin + f];
    const Cells cells = text::SplitCells(line, ',');
    for (std::size_t c = 0; c < lead; ++c) out += std::string(c ? "," : "") + std::string(cells[c]);
    for (std::size_t p = 0; p < layout.labels.size(); ++p) {
      if (marker_of_point[p] >= 0) {
        text::AppendSample(out, t, f, static_cast<std::size_t>(marker_of_point[p]), ',');
      } else {
        for (std::size_t a = 0; a < 3; ++a) out += "," + std::string(cells[lead + 3 * p + a]);
      }
    }
    out += eol;
  }
  if (end < L.size()) {
    const std::size_t from = static_cast<std::size_t>(L[end].text.data() - base);
    out.append(base + from, src.bytes.size() - from);
  }
  return out;
}

}  // namespace

std::vector<std::uint8_t> WriteNexusCsv(const Trial& trial) {
  text::CheckWritable(trial, trial.file_labels, ',', true, "Nexus CSV");
  if (auto rewritten = RewriteSource(trial)) return text::ToBytes(*rewritten);
  // A new file: the Nexus 1 layout for a trial read from one (it has no units row, so in mm only), else Nexus 2.
  const bool nexus1 = trial.source.format == FileFormat::kNexusCsv && trial.source.variant == "Nexus 1.x" &&
                      trial.units == Units::kMillimetres;
  std::string out;
  AppendBlockHeader(out, trial, nexus1, "\n");
  text::AppendRows(out, trial, ',', nexus1 ? text::RowLead::kFrame : text::RowLead::kFrameAndSubFrame, "\n");
  return text::ToBytes(out);
}

}  // namespace gapfill
