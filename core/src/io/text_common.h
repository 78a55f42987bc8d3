// Pieces shared by the text readers and writers (text_formats.cc, text_nexus.cc, text_trc.cc, text_qualisys.cc):
// lines and cells with their 1-based line and column numbers for error messages, strict number parsing,
// shortest round-trip number printing, label checks, and the Trial builder every reader fills.
//
// Memory contract: everything here is proportional to the bytes present (a line table, cell views into the input,
// samples for the rows actually read); no header value ever sizes an allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/trial.h"

namespace gapfill::text {

struct Line {
  std::string_view text;   // without the line break (LF or CRLF)
  std::size_t number = 0;  // 1-based
};

// The input's lines. A UTF-8 byte order mark is skipped. `ends_with_break` is false when the last line has no
// line break (it may have been cut off).
struct Lines {
  std::vector<Line> lines;
  bool ends_with_break = true;
};
Lines SplitLines(ByteSpan bytes);

// The cells of one line. With ',' a cell may be double-quoted (RFC 4180, within one line; "" is a quote).
// Cells are views into the line, or into `owned` for quoted cells that held "".
struct Cells {
  std::vector<std::string_view> cells;
  std::deque<std::string> owned;
  std::size_t size() const { return cells.size(); }
  std::string_view operator[](std::size_t i) const { return i < cells.size() ? cells[i] : std::string_view(); }
  // Number of cells once empty (blank) trailing cells are dropped.
  std::size_t used() const;
};
Cells SplitCells(const Line& line, char separator);

// Error(kInvalidInput, "line L, column C: what") (column omitted when 0).
[[noreturn]] void Fail(const Line& line, std::size_t column, const std::string& what);
[[noreturn]] void Fail(std::size_t line, std::size_t column, const std::string& what);
std::string Where(std::size_t line, std::size_t column);

std::string_view Trim(std::string_view s);  // spaces and tabs at both ends
std::string Lower(std::string_view s);
bool IsBlank(const Cells& cells);           // no cell holds anything but blanks
std::string Quote(std::string_view s);      // for messages: 'text', cut to 40 characters
std::string Count(std::uint64_t n, const std::string& noun);  // "1 marker", "2 markers", "2 trajectories"

enum class CellKind { kNumber, kEmpty, kNaN, kInfinite, kBad };
// A decimal number (optional sign, digits, optional fraction and exponent), blanks around it allowed; "nan" in any
// case gives kNaN; "inf"/"infinity" kInfinite.
CellKind ParseNumber(std::string_view cell, double& value);
// A number or Fail() naming the cell ("'abc' is not a number").
double RequireNumber(const Line& line, std::size_t column, std::string_view cell, const std::string& what);
// A whole number (blanks around it allowed) or nullopt.
std::optional<std::int64_t> ParseInteger(std::string_view cell);
// A frame rate: a positive finite number, or Fail().
double RequireRate(const Line& line, std::size_t column, std::string_view cell);

// What std::to_chars(value) writes: the shortest text that reads back to exactly `value`; "-0" for negative zero.
std::string FormatNumber(double value);

// Checks a label cell and returns it trimmed. Fails on control characters (bytes below 0x20, 0x7F).
std::string CheckLabel(const Line& line, std::size_t column, std::string_view cell);
// Bytes that are not valid UTF-8 are read as Latin-1 (Windows exports) and re-encoded; `changed` says so.
std::string DisplayLabel(const std::string& file_label, bool& changed);

// Collects a trial row by row. Each point channel of the file is declared once; only markers get samples.
class TrialBuilder {
 public:
  explicit TrialBuilder(FileFormat format, std::string variant);
  // Declares the next point channel, in file order; all of them before the first row.
  void AddPoint(std::string file_label, PointKind kind);

  // Starts a frame whose file frame number is `frame_number`; frames must be consecutive.
  void BeginFrame(const Line& line, std::size_t column, std::int64_t frame_number);
  // The three cells of point `point` in the current frame, at columns column..column+2 (1-based). Empty cells and
  // NaN cells (all three) are a missing sample; `zero_is_missing` also reads (0, 0, 0) as missing (Qualisys).
  void SetPoint(const Line& line, std::size_t point, std::size_t column, std::string_view x, std::string_view y,
                std::string_view z, bool zero_is_missing = false);

  void Note(std::string note) { notes_.push_back(std::move(note)); }

  // The finished trial (CheckTrial() passed). Fails when there is no marker or no frame.
  Trial Finish(ByteSpan bytes, double rate, Units units, std::uint64_t declared_frames, std::size_t last_line);

 private:
  FileFormat format_;
  std::string variant_;
  std::vector<std::string> labels_;     // file labels of all points
  std::vector<PointKind> kinds_;
  std::vector<std::size_t> marker_slot_;  // per point: its marker index (markers only)
  std::size_t marker_of_point_count_ = 0;
  std::vector<double> xyz_;
  std::vector<SampleState> state_;
  std::size_t frames_ = 0;
  std::optional<std::int64_t> first_frame_;
  std::int64_t last_frame_ = 0;
  std::size_t nan_samples_ = 0, zero_samples_ = 0;
  std::vector<std::string> notes_;
};

// Walks the data lines from `begin`: row(line, cells) for each row. A row needs at least `min_cells` cells
// (`need` says what they are, for the message). The last line, when the file ends inside it without a line break
// and it is short, is dropped with a note (a truncated file). A blank line ends the data: with `blank_ends_block`
// (Nexus blocks) what follows is not data; otherwise only blank lines may follow. Returns the index of the first
// line after the data.
template <class RowFn>
std::size_t ForEachDataRow(const Lines& lines, std::size_t begin, char separator, std::size_t min_cells,
                           const std::string& need, bool blank_ends_block, TrialBuilder& builder, RowFn row) {
  std::size_t i = begin;
  for (; i < lines.lines.size(); ++i) {
    const Line& line = lines.lines[i];
    Cells cells = SplitCells(line, separator);
    if (IsBlank(cells)) {
      if (blank_ends_block) return i;
      for (std::size_t k = i + 1; k < lines.lines.size(); ++k)
        if (!Trim(lines.lines[k].text).empty())
          Fail(line, 0, "an empty line inside the data (more data follows at line " +
                            std::to_string(lines.lines[k].number) + ")");
      return lines.lines.size();
    }
    if (cells.size() < min_cells) {
      if (i + 1 == lines.lines.size() && !lines.ends_with_break) {
        builder.Note("line " + std::to_string(line.number) + " is incomplete (" + std::to_string(cells.size()) +
                     " of " + std::to_string(min_cells) + " cells; the file ends inside it): it was dropped");
        return lines.lines.size();
      }
      Fail(line, 0,
           "the row has " + std::to_string(cells.size()) + " cells; " + need + " need " + std::to_string(min_cells));
    }
    row(line, cells);
  }
  return i;
}

// Checks the trial before writing text: CheckTrial(), and `labels` (the names the writer will write, one per
// marker) free of line breaks, control characters and of `separator` (unless `quote_ok`), and not empty;
// Error(kUnsupported) naming the label otherwise.
void CheckWritable(const Trial& trial, const std::vector<std::string>& labels, char separator, bool quote_ok,
                   std::string_view format_name);

// The trial's file labels, each empty one replaced by the name the user sees for that marker (Trial::labels: the
// C3D reader calls a point without a label "Point N"), or "Point N" (N the marker's 1-based index) when that is
// empty too; " (2)", " (3)", ... are added when another marker already has the name.
std::vector<std::string> LabelsNamingUnlabelled(const Trial& trial);

// Appends `cell` to `out`, double-quoted when it holds the separator, a quote or leading/trailing blanks (CSV only).
void AppendCsvCell(std::string& out, std::string_view cell);

// Appends the three coordinates of a sample, or three empty cells when missing, each preceded by `separator`.
void AppendSample(std::string& out, const Trial& trial, std::size_t frame, std::size_t marker, char separator);

// Appends one row per frame: the frame number, then the time (f / rate from 0) or Nexus's sub frame 0 or nothing,
// then the samples; each row ends with `eol`.
enum class RowLead { kFrameAndTime, kFrameAndSubFrame, kFrame };
void AppendRows(std::string& out, const Trial& trial, char separator, RowLead lead, const char* eol);

// The bytes of a string.
std::vector<std::uint8_t> ToBytes(const std::string& s);

}  // namespace gapfill::text
