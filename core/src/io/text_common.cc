#include "io/text_common.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

namespace gapfill::text {

Lines SplitLines(ByteSpan bytes) {
  Lines out;
  const char* data = reinterpret_cast<const char*>(bytes.data);
  std::size_t n = bytes.size, pos = 0;
  if (n >= 3 && static_cast<unsigned char>(data[0]) == 0xEF && static_cast<unsigned char>(data[1]) == 0xBB &&
      static_cast<unsigned char>(data[2]) == 0xBF)
    pos = 3;
  // One entry per line, sized once: a growing table would briefly hold its old and new storage (a file of only
  // line breaks would cost ~48 bytes per input byte instead of 24).
  out.lines.reserve(static_cast<std::size_t>(std::count(data + pos, data + n, '\n')) + 1);
  std::size_t number = 1;
  while (pos < n) {
    const void* found = std::memchr(data + pos, '\n', n - pos);
    const std::size_t end = found ? static_cast<std::size_t>(static_cast<const char*>(found) - data) : n;
    std::size_t stop = end;
    if (stop > pos && data[stop - 1] == '\r') --stop;
    out.lines.push_back({std::string_view(data + pos, stop - pos), number++});
    if (!found) {
      out.ends_with_break = false;
      break;
    }
    pos = end + 1;
  }
  return out;
}

std::size_t Cells::used() const {
  std::size_t n = cells.size();
  while (n > 0 && Trim(cells[n - 1]).empty()) --n;
  return n;
}

Cells SplitCells(const Line& line, char separator) {
  Cells out;
  const std::string_view s = line.text;
  std::size_t pos = 0;
  while (true) {
    if (separator == ',' && pos < s.size() && s[pos] == '"') {
      // A quoted cell: runs to the closing quote; "" stands for one quote.
      std::string text;
      bool escaped = false;
      std::size_t i = pos + 1;
      bool closed = false;
      for (; i < s.size(); ++i) {
        if (s[i] == '"') {
          if (i + 1 < s.size() && s[i + 1] == '"') {
            text.push_back('"');
            escaped = true;
            ++i;
          } else {
            closed = true;
            break;
          }
        } else {
          text.push_back(s[i]);
        }
      }
      if (!closed) Fail(line, out.cells.size() + 1, "a quoted cell has no closing quote on this line");
      if (escaped) {
        out.owned.push_back(std::move(text));
        out.cells.push_back(out.owned.back());
      } else {
        out.cells.push_back(s.substr(pos + 1, i - pos - 1));
      }
      pos = i + 1;
      if (pos < s.size() && s[pos] != separator)
        Fail(line, out.cells.size(), "text follows the closing quote of a quoted cell");
    } else {
      const std::size_t end = s.find(separator, pos);
      out.cells.push_back(s.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
      pos = end == std::string_view::npos ? s.size() : end;
    }
    if (pos >= s.size()) break;
    ++pos;  // the separator
    if (pos == s.size()) {
      out.cells.push_back(std::string_view());  // a trailing separator ends with an empty cell
      break;
    }
  }
  return out;
}

std::string Where(std::size_t line, std::size_t column) {
  std::string w = "line " + std::to_string(line);
  if (column) w += ", column " + std::to_string(column);
  return w;
}

void Fail(std::size_t line, std::size_t column, const std::string& what) {
  throw Error(ErrorKind::kInvalidInput, Where(line, column) + ": " + what);
}

void Fail(const Line& line, std::size_t column, const std::string& what) { Fail(line.number, column, what); }

std::string_view Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool IsBlank(const Cells& cells) {
  for (auto c : cells.cells)
    if (!Trim(c).empty()) return false;
  return true;
}

std::string Quote(std::string_view s) {
  // The first 40 characters: a UTF-8 continuation byte (10xxxxxx) stays with the character it continues, so that
  // the cut never falls inside one.
  constexpr std::size_t kShown = 40;
  std::size_t end = 0, characters = 0;
  while (end < s.size() && (characters < kShown || (static_cast<unsigned char>(s[end]) & 0xC0) == 0x80)) {
    if ((static_cast<unsigned char>(s[end]) & 0xC0) != 0x80) ++characters;
    ++end;
  }
  std::string out;
  for (char c : s.substr(0, end)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", u);
      out += buf;
    } else {
      out.push_back(c);
    }
  }
  if (end < s.size()) out += "...";
  return "'" + out + "'";
}

std::string Count(std::uint64_t n, const std::string& noun) {
  if (n == 1) return "1 " + noun;
  if (noun.size() > 1 && noun.back() == 'y') return std::to_string(n) + " " + noun.substr(0, noun.size() - 1) + "ies";
  return std::to_string(n) + " " + noun + "s";
}

CellKind ParseNumber(std::string_view cell, double& value) {
  const std::string_view s = Trim(cell);
  if (s.empty()) return CellKind::kEmpty;
  std::string_view body = s;
  if (body[0] == '+' || body[0] == '-') body.remove_prefix(1);
  if (!body.empty() && (body[0] == 'n' || body[0] == 'N' || body[0] == 'i' || body[0] == 'I')) {
    const std::string word = Lower(body);
    if (word == "nan") return CellKind::kNaN;
    if (word == "inf" || word == "infinity") return CellKind::kInfinite;
    return CellKind::kBad;
  }
  // Only plain decimal syntax (digits, one point, an exponent); strtod then does the exact conversion.
  auto digit = [&](std::size_t i) { return i < body.size() && body[i] >= '0' && body[i] <= '9'; };
  bool digits = false;
  std::size_t i = 0;
  while (digit(i)) ++i, digits = true;
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (digit(i)) ++i, digits = true;
  }
  if (!digits) return CellKind::kBad;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) ++i;
    if (!digit(i)) return CellKind::kBad;
    while (digit(i)) ++i;
  }
  if (i != body.size()) return CellKind::kBad;
  // strtod, not std::from_chars: Emscripten 3.1.6's libc++ has no floating-point from_chars, and native and WASM
  // must parse alike. Both C libraries round correctly; the C locale is never changed in gapfill.
  const std::string text(s[0] == '+' ? s.substr(1) : s);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return CellKind::kBad;
  if (std::isinf(v)) return CellKind::kInfinite;  // overflow of a plain decimal; underflow gives 0 or a denormal
  value = v;
  return CellKind::kNumber;
}

double RequireNumber(const Line& line, std::size_t column, std::string_view cell, const std::string& what) {
  double v = 0.0;
  switch (ParseNumber(cell, v)) {
    case CellKind::kNumber: return v;
    case CellKind::kEmpty: Fail(line, column, what + " is empty");
    case CellKind::kNaN: Fail(line, column, what + " is NaN");
    case CellKind::kInfinite: Fail(line, column, what + " " + Quote(Trim(cell)) + " is not a finite number");
    case CellKind::kBad: break;
  }
  Fail(line, column, what + " " + Quote(Trim(cell)) + " is not a number");
}

std::optional<std::int64_t> ParseInteger(std::string_view cell) {
  std::string_view s = Trim(cell);
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

double RequireRate(const Line& line, std::size_t column, std::string_view cell) {
  const double rate = RequireNumber(line, column, cell, "the frame rate");
  if (!(rate > 0.0)) Fail(line, column, "the frame rate " + Quote(Trim(cell)) + " is not positive");
  return rate;
}

std::string FormatNumber(double value) {
  // What std::to_chars(double) writes — the fewest significant digits that read back to the same bits, in fixed or
  // scientific notation, whichever is shorter (ties: fixed) — built from printf, because Emscripten 3.1.6's libc++
  // has no floating-point to_chars and native and WASM must write the same text. Round-tripping is monotone in the
  // number of digits, so a binary search needs about four conversions.
  if (value == 0.0) return std::signbit(value) ? "-0" : "0";
  char sci[48], fixed[400];
  int lo = 1, hi = 17;  // 17 significant digits always round-trip
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    std::snprintf(sci, sizeof sci, "%.*e", mid - 1, value);
    if (std::strtod(sci, nullptr) == value) hi = mid;
    else lo = mid + 1;
  }
  std::snprintf(sci, sizeof sci, "%.*e", lo - 1, value);
  const int exponent = std::atoi(std::strchr(sci, 'e') + 1);
  const int decimals = std::max(0, lo - 1 - exponent);
  if (decimals > 330) return sci;  // far below 1: scientific is shorter anyway
  std::snprintf(fixed, sizeof fixed, "%.*f", decimals, value);
  return std::strlen(fixed) <= std::strlen(sci) ? fixed : sci;
}

std::string CheckLabel(const Line& line, std::size_t column, std::string_view cell) {
  const std::string_view t = Trim(cell);
  for (char c : t) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", u);
      Fail(line, column, "the label " + Quote(t) + " holds the control character " + buf);
    }
  }
  return std::string(t);
}

std::string DisplayLabel(const std::string& file_label, bool& changed) {
  changed = ValidUtf8(file_label) != file_label;
  if (!changed) return file_label;
  std::string out;  // the whole label as Latin-1: one stray byte means the file is not UTF-8
  for (char c : file_label) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x80) {
      out.push_back(c);
    } else {
      out.push_back(static_cast<char>(0xC0 | (u >> 6)));
      out.push_back(static_cast<char>(0x80 | (u & 0x3F)));
    }
  }
  return out;
}

TrialBuilder::TrialBuilder(FileFormat format, std::string variant) : format_(format), variant_(std::move(variant)) {}

void TrialBuilder::AddPoint(std::string file_label, PointKind kind) {
  labels_.push_back(std::move(file_label));
  kinds_.push_back(kind);
  marker_slot_.push_back(kind == PointKind::kMarker ? marker_of_point_count_++ : 0);
}

void TrialBuilder::BeginFrame(const Line& line, std::size_t column, std::int64_t frame_number) {
  if (first_frame_ && frame_number != last_frame_ + 1)
    Fail(line, column,
         "frame " + std::to_string(frame_number) + " follows frame " + std::to_string(last_frame_) +
             "; frames must be consecutive");
  if (!first_frame_) first_frame_ = frame_number;
  last_frame_ = frame_number;
  ++frames_;
  xyz_.resize(xyz_.size() + marker_of_point_count_ * 3, 0.0);
  state_.resize(state_.size() + marker_of_point_count_, SampleState::kMissing);
}

void TrialBuilder::SetPoint(const Line& line, std::size_t point, std::size_t column, std::string_view x,
                            std::string_view y, std::string_view z, bool zero_is_missing) {
  static constexpr const char* kAxis[] = {"X", "Y", "Z"};
  const std::string_view cells[3] = {x, y, z};
  double v[3] = {0, 0, 0};
  CellKind kinds[3];
  for (int a = 0; a < 3; ++a) kinds[a] = ParseNumber(cells[a], v[a]);
  auto what = [&](int a) { return labels_[point] + " " + kAxis[a]; };
  for (int a = 0; a < 3; ++a) {
    if (kinds[a] == CellKind::kBad)
      Fail(line, column + a, what(a) + ": " + Quote(Trim(cells[a])) + " is not a number");
    if (kinds[a] == CellKind::kInfinite)
      Fail(line, column + a, what(a) + ": " + Quote(Trim(cells[a])) + " is not a finite number");
  }
  const bool all_empty = kinds[0] == CellKind::kEmpty && kinds[1] == CellKind::kEmpty && kinds[2] == CellKind::kEmpty;
  const bool all_nan = kinds[0] == CellKind::kNaN && kinds[1] == CellKind::kNaN && kinds[2] == CellKind::kNaN;
  if (!all_empty && !all_nan) {
    for (int a = 0; a < 3; ++a) {
      if (kinds[a] == CellKind::kNumber) continue;
      Fail(line, column + a,
           what(a) + (kinds[a] == CellKind::kEmpty ? " is empty" : " is NaN") +
               " while other coordinates of the sample hold numbers");
    }
  }
  if (kinds_[point] != PointKind::kMarker) return;
  if (all_nan) ++nan_samples_;
  if (all_empty || all_nan) return;
  if (zero_is_missing && v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0) {
    ++zero_samples_;
    return;
  }
  const std::size_t s = (frames_ - 1) * marker_of_point_count_ + marker_slot_[point];
  for (int a = 0; a < 3; ++a) xyz_[s * 3 + a] = v[a];
  state_[s] = SampleState::kMeasured;
}

Trial TrialBuilder::Finish(ByteSpan bytes, double rate, Units units, std::uint64_t declared_frames,
                           std::size_t last_line) {
  if (marker_of_point_count_ == 0) {
    if (labels_.empty()) throw Error(ErrorKind::kInvalidInput, "the file has no marker columns");
    throw Error(ErrorKind::kInvalidInput, "none of the " + std::to_string(labels_.size()) +
                                              " point columns is a marker (all are model outputs)");
  }
  if (frames_ == 0)
    throw Error(ErrorKind::kInvalidInput,
                "no complete frame: the file ends at line " + std::to_string(last_line) + " before any data row");
  Trial t;
  bool latin1 = false;
  std::vector<std::string> display;
  for (std::size_t p = 0; p < labels_.size(); ++p) {
    if (kinds_[p] != PointKind::kMarker) continue;
    bool changed = false;
    t.file_labels.push_back(labels_[p]);
    display.push_back(DisplayLabel(labels_[p], changed));
    latin1 = latin1 || changed;
    t.source.marker_points.push_back(p);
  }
  t.labels = UniqueLabels(display);
  t.rate = rate;
  t.units = units;
  t.first_frame = *first_frame_;
  t.frames = frames_;
  t.xyz = std::move(xyz_);
  t.state = std::move(state_);
  t.source.format = format_;
  t.source.variant = variant_;
  t.source.bytes.assign(bytes.data, bytes.data + bytes.size);
  for (std::size_t p = 0; p < labels_.size(); ++p) t.source.points.push_back({labels_[p], kinds_[p]});
  if (declared_frames == 0) declared_frames = frames_;
  t.source.declared_frames = declared_frames;
  if (declared_frames > frames_)
    notes_.push_back("the header claims " + Count(declared_frames, "frame") + ", the file holds " +
                     std::to_string(frames_) + "; read the " + Count(frames_, "complete frame"));
  else if (declared_frames < frames_)
    notes_.push_back("the header claims " + Count(declared_frames, "frame") + ", the file holds " +
                     std::to_string(frames_) + "; read all " + std::to_string(frames_));
  if (nan_samples_)
    notes_.push_back(Count(nan_samples_, "marker sample") + " written as NaN read as missing");
  if (zero_samples_)
    notes_.push_back(Count(zero_samples_, "marker sample") +
                     " at exactly (0, 0, 0) read as missing (Qualisys writes gaps as zeros)");
  if (latin1)
    notes_.push_back("some labels are not UTF-8; they were read as Latin-1 for display (file labels kept as bytes)");
  t.source.notes = std::move(notes_);
  CheckTrial(t);
  return t;
}

void CheckWritable(const Trial& trial, const std::vector<std::string>& labels, char separator, bool quote_ok,
                   std::string_view format_name) {
  CheckTrial(trial);
  if (trial.markers() == 0)
    throw Error(ErrorKind::kUnsupported, "the trial has no markers to write as " + std::string(format_name));
  for (const auto& l : labels) {
    const bool breaks = l.find('\n') != std::string::npos || l.find('\r') != std::string::npos;
    const bool sep = l.find(separator) != std::string::npos;
    if (breaks || (sep && !quote_ok) || l.empty())
      throw Error(ErrorKind::kUnsupported, "the label " + Quote(l) + " cannot be written in " +
                                               std::string(format_name) +
                                               (l.empty() ? " (it is empty)" : " (it holds a line break or separator)"));
    // The text readers refuse control characters in labels (CheckLabel), so a file holding one would not read
    // back; a C3D label may carry them (fixed-width bytes).
    for (char c : l) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02X", u);
        throw Error(ErrorKind::kUnsupported, "the label " + Quote(l) + " cannot be written in " +
                                                 std::string(format_name) + " (it holds the control character " +
                                                 code + ")");
      }
    }
  }
}

std::vector<std::string> LabelsNamingUnlabelled(const Trial& trial) {
  std::vector<std::string> labels = trial.file_labels;
  std::set<std::string> taken(labels.begin(), labels.end());
  for (std::size_t m = 0; m < labels.size(); ++m) {
    if (!labels[m].empty()) continue;
    const std::string base = trial.labels[m].empty() ? "Point " + std::to_string(m + 1) : trial.labels[m];
    std::string name = base;
    for (int k = 2; taken.count(name); ++k) name = base + " (" + std::to_string(k) + ")";
    taken.insert(name);
    labels[m] = name;
  }
  return labels;
}

void AppendCsvCell(std::string& out, std::string_view cell) {
  const bool quote = cell.find_first_of(",\"") != std::string_view::npos ||
                     (!cell.empty() && (cell.front() == ' ' || cell.back() == ' ' || cell.front() == '\t' ||
                                        cell.back() == '\t'));
  if (!quote) {
    out += cell;
    return;
  }
  out.push_back('"');
  for (char c : cell) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

void AppendSample(std::string& out, const Trial& trial, std::size_t frame, std::size_t marker, char separator) {
  if (!trial.present(frame, marker)) {
    out.push_back(separator);
    out.push_back(separator);
    out.push_back(separator);
    return;
  }
  const double* p = trial.at(frame, marker);
  for (int a = 0; a < 3; ++a) {
    out.push_back(separator);
    out += FormatNumber(p[a]);
  }
}

void AppendRows(std::string& out, const Trial& trial, char separator, RowLead lead, const char* eol) {
  for (std::size_t f = 0; f < trial.frames; ++f) {
    out += std::to_string(trial.first_frame + static_cast<std::int64_t>(f));
    if (lead == RowLead::kFrameAndTime) out += separator + FormatNumber(static_cast<double>(f) / trial.rate);
    if (lead == RowLead::kFrameAndSubFrame) out += std::string(1, separator) + "0";
    for (std::size_t m = 0; m < trial.markers(); ++m) AppendSample(out, trial, f, m, separator);
    out += eol;
  }
}

std::vector<std::uint8_t> ToBytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace gapfill::text
