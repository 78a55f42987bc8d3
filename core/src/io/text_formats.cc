// The plain CSV of gapfill, and the Kinetics Toolkit TimeSeries CSV it also reads.
//
// Plain CSV (comma-separated, cells may be double-quoted):
//   # rate=100, units=mm                 optional comment lines ('#'); keys rate (Hz) and units (mm, cm, m)
//   Frame,Time,LFHD_X,LFHD_Y,LFHD_Z,...  the Time column is optional; then <label>_X,_Y,_Z per marker
//   1,0,174.57,324.51,1728.94,...        empty cells = a missing sample
// The rate comes from the comment, else from the Time column (uniform steps); units default to mm. The first frame
// is the first row's Frame.
//
// Kinetics Toolkit TimeSeries.to_csv (ktk_timeseries_tennis_serve.csv), read as a plain CSV variant:
//   Time,C7[0],C7[1],C7[2],C7[3],...     homogeneous coordinates in metres; the 4th must be 1 (a point)
// Rate from the Time column; first frame 1 + Time[0] x rate.
#include <algorithm>
#include <cmath>

#include "gapfill/text_formats.h"
#include "io/text_common.h"

namespace gapfill {

using text::Cells;
using text::Fail;
using text::Line;

namespace {

// The rate from a Time column of uniform steps: every step within 1 % of the median step (so the first odd row is
// the one named), the rate then from the whole span.
double RateFromTimes(const std::vector<std::pair<double, std::size_t>>& times, std::size_t column) {
  if (times.size() < 2)
    throw Error(ErrorKind::kInvalidInput,
                "no frame rate: the Time column needs two or more rows (or add a '# rate=<Hz>' line)");
  std::vector<double> steps;
  for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i].first - times[i - 1].first);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median = steps[steps.size() / 2];
  if (!(median > 0.0) || !std::isfinite(median))
    Fail(times[1].second, column, "the Time column does not increase, so it gives no frame rate");
  for (std::size_t i = 1; i < times.size(); ++i) {
    const double step = times[i].first - times[i - 1].first;
    if (std::fabs(step - median) > 0.01 * median)
      Fail(times[i].second, column,
           "the time " + text::FormatNumber(times[i].first) + " breaks the uniform step of " +
               text::FormatNumber(median) + " s of the Time column");
  }
  double rate = static_cast<double>(times.size() - 1) / (times.back().first - times.front().first);
  const double rounded = std::round(rate);
  if (std::fabs(rate - rounded) < 1e-6 * rate) rate = rounded;
  return rate;
}

Trial ReadKineticsToolkitCsv(ByteSpan bytes, const text::Lines& lines, std::size_t header) {
  const auto& L = lines.lines;
  const Cells head = text::SplitCells(L[header], ',');
  const std::size_t used = head.used();
  if ((used - 1) % 4 != 0)
    Fail(L[header], used, "the columns after Time do not come in groups of four (<name>[0] .. <name>[3])");
  text::TrialBuilder builder(FileFormat::kPlainCsv, "Kinetics Toolkit TimeSeries");
  const std::size_t points = (used - 1) / 4;
  for (std::size_t p = 0; p < points; ++p) {
    const std::size_t c = 1 + 4 * p;
    const std::string first(text::Trim(head[c]));
    const std::string name = first.size() > 3 ? first.substr(0, first.size() - 3) : "";
    for (std::size_t k = 0; k < 4; ++k) {
      const std::string expected = name + "[" + std::to_string(k) + "]";
      if (name.empty() || text::Trim(head[c + k]) != expected)
        Fail(L[header], c + k + 1,
             "expected the column " + text::Quote(name.empty() ? "<name>[0]" : expected) + ", found " +
                 text::Quote(text::Trim(head[c + k])));
    }
    builder.AddPoint(text::CheckLabel(L[header], c + 1, name), PointKind::kMarker);
  }
  std::vector<std::pair<double, std::size_t>> times;
  text::ForEachDataRow(lines, header + 1, ',', used, "Time and 4 per point for " + text::Count(points, "point"),
                       false, builder, [&](const Line& line, const Cells& cells) {
                         if (cells.used() > used) Fail(line, cells.used(), "a value beyond the last column");
                         times.push_back({text::RequireNumber(line, 1, cells[0], "the time"), line.number});
                         builder.BeginFrame(line, 1, static_cast<std::int64_t>(times.size()));
                         for (std::size_t p = 0; p < points; ++p) {
                           const std::size_t c = 1 + 4 * p;
                           double w = 0.0;
                           const auto kind = text::ParseNumber(cells[c + 3], w);
                           builder.SetPoint(line, p, c + 1, cells[c], cells[c + 1], cells[c + 2]);
                           double x = 0.0;
                           const bool present = text::ParseNumber(cells[c], x) == text::CellKind::kNumber;
                           if (present && !(kind == text::CellKind::kNumber && w == 1.0))
                             throw Error(ErrorKind::kUnsupported,
                                         text::Where(line.number, c + 4) + ": " + std::string(text::Trim(head[c + 3])) +
                                             " is " + text::Quote(text::Trim(cells[c + 3])) +
                                             ", not 1: only points (4th coordinate 1) are read from a Kinetics "
                                             "Toolkit TimeSeries");
                         }
                       });
  const double rate = RateFromTimes(times, 1);
  Trial t = builder.Finish(bytes, rate, Units::kMetres, 0, L.back().number);
  t.first_frame = 1 + static_cast<std::int64_t>(std::llround(times.front().first * rate));
  return t;
}

}  // namespace

Trial ReadPlainCsv(ByteSpan bytes) {
  const text::Lines lines = text::SplitLines(bytes);
  const auto& L = lines.lines;
  text::TrialBuilder builder(FileFormat::kPlainCsv, "plain CSV");
  std::optional<double> rate;
  std::optional<Units> units;
  std::size_t i = 0;
  for (; i < L.size() && text::Trim(L[i].text).rfind('#', 0) == 0; ++i) {
    // "# rate=100, units=mm": key=value words separated by blanks or commas; other words are ignored.
    std::string_view s = text::Trim(L[i].text).substr(1);
    std::size_t pos = 0;
    while (pos < s.size()) {
      const std::size_t end = std::min(s.find_first_of(" ,\t", pos), s.size());
      const std::string_view word = s.substr(pos, end - pos);
      const std::size_t eq = word.find('=');
      if (eq != std::string_view::npos) {
        const std::string key = text::Lower(word.substr(0, eq));
        const std::string_view value = word.substr(eq + 1);
        const std::size_t column = static_cast<std::size_t>(word.data() - L[i].text.data()) + eq + 2;
        if (key == "rate") rate = text::RequireRate(L[i], column, value);
        if (key == "units") {
          units = ParseUnits(value);
          if (!units) Fail(L[i], column, "the units " + text::Quote(value) + " are not mm, cm or m");
        }
      }
      pos = end + 1;
    }
  }
  if (i == L.size()) throw Error(ErrorKind::kInvalidInput, "the file has no header row (Frame,<label>_X,...)");
  const Cells head = text::SplitCells(L[i], ',');
  const std::string c0 = text::Lower(text::Trim(head[0]));
  const std::string c1 = text::Lower(text::Trim(head[1]));
  if (c0 == "time" && c1.size() > 3 && c1.compare(c1.size() - 3, 3, "[0]") == 0)
    return ReadKineticsToolkitCsv(bytes, lines, i);
  if (c0 != "frame")
    Fail(L[i], 1, "expected the header row Frame,[Time,]<label>_X,<label>_Y,<label>_Z,..., found " +
                      text::Quote(text::Trim(head[0])));
  const bool has_time = c1 == "time";
  const std::size_t lead = has_time ? 2 : 1;
  const std::size_t used = head.used();
  if (used <= lead) Fail(L[i], lead + 1, "the header row has no marker columns");
  if ((used - lead) % 3 != 0)
    Fail(L[i], used, "the marker columns do not come in <label>_X,<label>_Y,<label>_Z triples");
  static constexpr const char* kSuffix[] = {"_x", "_y", "_z"};
  const std::size_t markers = (used - lead) / 3;
  for (std::size_t m = 0; m < markers; ++m) {
    const std::size_t c = lead + 3 * m;
    const std::string x = text::CheckLabel(L[i], c + 1, head[c]);
    const std::string label = x.size() > 2 ? x.substr(0, x.size() - 2) : "";
    for (std::size_t a = 0; a < 3; ++a) {
      const std::string cell = text::CheckLabel(L[i], c + a + 1, head[c + a]);
      if (label.empty() || cell.size() != label.size() + 2 || cell.compare(0, label.size(), label) != 0 ||
          text::Lower(cell.substr(label.size())) != kSuffix[a])
        Fail(L[i], c + a + 1,
             "expected the column " + text::Quote((label.empty() ? std::string("<label>") : label) + "_" +
                                                  static_cast<char>('X' + a)) +
                 ", found " + text::Quote(cell));
    }
    builder.AddPoint(label, PointKind::kMarker);
  }
  std::vector<std::pair<double, std::size_t>> times;
  text::ForEachDataRow(lines, i + 1, ',', used,
                       std::string("Frame, ") + (has_time ? "Time, " : "") + "3 per marker for " +
                           text::Count(markers, "marker"),
                       false, builder, [&](const Line& line, const Cells& cells) {
                         if (cells.used() > used) Fail(line, cells.used(), "a value beyond the last marker column");
                         const auto frame = text::ParseInteger(cells[0]);
                         if (!frame)
                           Fail(line, 1, "the frame number " + text::Quote(text::Trim(cells[0])) +
                                             " is not a whole number");
                         if (has_time) times.push_back({text::RequireNumber(line, 2, cells[1], "the time"), line.number});
                         builder.BeginFrame(line, 1, *frame);
                         for (std::size_t m = 0; m < markers; ++m) {
                           const std::size_t c = lead + 3 * m;
                           builder.SetPoint(line, m, c + 1, cells[c], cells[c + 1], cells[c + 2]);
                         }
                       });
  if (!rate) {
    if (!has_time)
      throw Error(ErrorKind::kInvalidInput,
                  "no frame rate: the file has neither a '# rate=<Hz>' line nor a Time column");
    rate = RateFromTimes(times, 2);
  }
  return builder.Finish(bytes, *rate, units.value_or(Units::kMillimetres), 0, L.back().number);
}

std::vector<std::uint8_t> WritePlainCsv(const Trial& trial) {
  text::CheckWritable(trial, trial.file_labels, ',', true, "CSV");
  std::string out = "# rate=" + text::FormatNumber(trial.rate) + ", units=" + std::string(UnitsName(trial.units)) + "\n";
  out += "Frame,Time";
  static constexpr const char* kSuffix[] = {"_X", "_Y", "_Z"};
  for (const auto& l : trial.file_labels)
    for (const char* s : kSuffix) {
      out += ",";
      text::AppendCsvCell(out, l + s);
    }
  out += "\n";
  text::AppendRows(out, trial, ',', text::RowLead::kFrameAndTime, "\n");
  return text::ToBytes(out);
}

}  // namespace gapfill
