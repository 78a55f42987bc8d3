// Format detection from content and dispatch to the readers and writers.
#include "gapfill/formats.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "gapfill/c3d.h"
#include "gapfill/error.h"
#include "gapfill/text_formats.h"
#include "io/text_common.h"

namespace gapfill {

std::optional<FileFormat> DetectFormat(ByteSpan bytes) {
  if (bytes.size >= 2 && bytes.data[1] == 0x50 && bytes.data[0] >= 1) return FileFormat::kC3d;
  // Text: judged from the first lines (after a UTF-8 byte order mark), as the readers read them.
  const text::Lines lines = text::SplitLines(ByteSpan(bytes.data, std::min<std::size_t>(bytes.size, 1 << 16)));
  std::size_t i = 0;
  if (lines.lines.empty()) return std::nullopt;
  const std::string_view first = lines.lines[i].text;
  const std::string low = text::Lower(first.substr(0, 64));
  auto starts = [&](std::string_view word) { return low.rfind(word, 0) == 0; };
  if (starts("pathfiletype")) return FileFormat::kTrc;
  // QTM TSV: header keywords, tab-separated ("FILE_VERSION" first since QTM 2.0.0 of the format).
  if (starts("no_of_frames\t") || starts("file_version\t") || starts("no_of_cameras\t") || starts("no_of_markers\t"))
    return FileFormat::kQualisysTsv;
  // Nexus: the 1.x header's Title line, or a block name line followed by its rate line.
  const std::string cell0 = text::Lower(text::Trim(first.substr(0, first.find(','))));
  static constexpr std::string_view kBlocks[] = {"title", "trajectories", "devices", "model outputs", "joints",
                                                 "segments", "events", "analog", "global angle"};
  for (auto b : kBlocks)
    if (cell0 == b) return FileFormat::kNexusCsv;
  // Plain CSV ("# ..." comment lines, then Frame,...) and Kinetics Toolkit's TimeSeries (Time,<name>[0],...).
  while (i < lines.lines.size() && text::Trim(lines.lines[i].text).rfind('#', 0) == 0) ++i;
  if (i < lines.lines.size()) {
    const std::string head = text::Lower(text::Trim(lines.lines[i].text).substr(0, 64));
    if (head.rfind("frame,", 0) == 0 || head.rfind("\"frame\",", 0) == 0) return FileFormat::kPlainCsv;
    if (head.rfind("time,", 0) == 0 && head.find("[0]") != std::string::npos) return FileFormat::kPlainCsv;
  }
  return std::nullopt;
}

std::optional<FileFormat> FormatFromExtension(std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const std::string ext = text::Lower(path.substr(dot + 1));
  if (ext == "c3d") return FileFormat::kC3d;
  if (ext == "tsv") return FileFormat::kQualisysTsv;
  if (ext == "trc") return FileFormat::kTrc;
  if (ext == "csv") return FileFormat::kPlainCsv;
  return std::nullopt;
}

std::optional<FileFormat> OutputFormatFor(std::string_view path, const Trial& trial) {
  auto format = FormatFromExtension(path);
  if (format == FileFormat::kPlainCsv && trial.source.format == FileFormat::kNexusCsv) return FileFormat::kNexusCsv;
  return format;
}

const std::vector<ExportFormat>& ExportFormats() {
  static const std::vector<ExportFormat> formats = {
      {"c3d", "c3d", "C3D"},
      {"csv", "csv", "CSV"},
      {"tsv", "tsv", "TSV (Qualisys)"},
      {"trc", "trc", "TRC (OpenSim)"},
  };
  return formats;
}

const ExportFormat& FindExportFormat(std::string_view name) {
  for (const ExportFormat& f : ExportFormats())
    if (f.name == name) return f;
  std::string choices;
  for (const ExportFormat& f : ExportFormats()) {
    if (!choices.empty()) choices += &f == &ExportFormats().back() ? " or " : ", ";
    choices += f.name;
  }
  throw Error(ErrorKind::kInvalidOptions, "unknown output format '" + std::string(name) + "' (use " + choices + ")");
}

FileFormat ExportFileFormat(std::string_view name, const Trial& trial) {
  return *OutputFormatFor("out." + std::string(FindExportFormat(name).extension), trial);
}

std::string_view WriteBackFormat(FileFormat read_format) {
  switch (read_format) {
    case FileFormat::kC3d: return "c3d";
    case FileFormat::kNexusCsv: return "csv";
    case FileFormat::kQualisysTsv: return "tsv";
    case FileFormat::kTrc: return "trc";
    case FileFormat::kPlainCsv: return "csv";
  }
  return "c3d";
}

std::string SuggestedFileName(std::string_view loaded_name, FileFormat written, std::size_t filled_samples) {
  std::string_view base = loaded_name.substr(loaded_name.find_last_of("/\\") + 1);  // npos + 1 == 0
  if (base.empty()) base = "trial";
  const auto dot = base.rfind('.');
  const std::string_view stem = dot != std::string_view::npos && dot > 0 ? base.substr(0, dot) : base;
  std::string_view ext;
  for (const ExportFormat& f : ExportFormats())
    if (f.name == WriteBackFormat(written)) ext = f.extension;
  return std::string(stem) + (filled_samples > 0 ? "-filled." : ".") + std::string(ext);
}

Trial ReadTrial(ByteSpan bytes) {
  if (bytes.size == 0) throw Error(ErrorKind::kInvalidInput, "the file is empty");
  const auto format = DetectFormat(bytes);
  if (!format)
    throw Error(ErrorKind::kInvalidInput,
                "not a C3D, Vicon Nexus CSV, Qualisys TSV, TRC or plain CSV file (judged from its first bytes)");
  switch (*format) {
    case FileFormat::kC3d: return ReadC3d(bytes);
    case FileFormat::kNexusCsv: return ReadNexusCsv(bytes);
    case FileFormat::kQualisysTsv: return ReadQualisysTsv(bytes);
    case FileFormat::kTrc: return ReadTrc(bytes);
    case FileFormat::kPlainCsv: return ReadPlainCsv(bytes);
  }
  throw Error(ErrorKind::kInvalidInput, "unknown format");
}

std::vector<std::uint8_t> WriteTrial(const Trial& trial, FileFormat format) {
  switch (format) {
    case FileFormat::kC3d: return WriteC3d(trial);
    case FileFormat::kNexusCsv: return WriteNexusCsv(trial);
    case FileFormat::kQualisysTsv: return WriteQualisysTsv(trial);
    case FileFormat::kTrc: return WriteTrc(trial);
    case FileFormat::kPlainCsv: return WritePlainCsv(trial);
  }
  throw Error(ErrorKind::kUnsupported, "unknown output format");
}

}  // namespace gapfill
