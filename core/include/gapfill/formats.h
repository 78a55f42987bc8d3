// Reading and writing any supported format: the one entry point the CLI, the WASM boundary and the tests use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/trial.h"

namespace gapfill {

// The format, judged from content only (C3D's 0x50 key byte, the header lines of the text formats).
// nullopt when nothing matches.
std::optional<FileFormat> DetectFormat(ByteSpan bytes);

// From a file name's extension: .c3d → kC3d, .tsv → kQualisysTsv, .trc → kTrc, .csv → kPlainCsv.
std::optional<FileFormat> FormatFromExtension(std::string_view path);

// Detects the format and reads. Throws Error(kInvalidInput) when the content is no supported format or broken.
Trial ReadTrial(ByteSpan bytes);

// Writes `trial` as `format`. A C3D written from a trial read from C3D is the original file with only the point
// samples that a fill changed replaced. Throws Error when the trial cannot be represented (named in the message).
std::vector<std::uint8_t> WriteTrial(const Trial& trial, FileFormat format);

// The format that a path's extension asks for, given the trial being written: ".csv" keeps the Nexus layout for a
// trial that came from a Nexus CSV and is a plain CSV otherwise. nullopt for an unknown extension.
std::optional<FileFormat> OutputFormatFor(std::string_view path, const Trial& trial);

// What a user can ask a trial to be written as: one entry per download button of the page. The page builds its
// buttons from this list, so a format added here reaches it without a change to the page.
struct ExportFormat {
  std::string_view name;       // what a caller asks for: "c3d", "csv", "tsv", "trc"
  std::string_view extension;  // of a file written in it, without the dot
  std::string_view label;      // for a button or a menu: "C3D", "CSV", "TSV (Qualisys)", "TRC (OpenSim)"
};
const std::vector<ExportFormat>& ExportFormats();  // in the order a page shows them

// The entry named `name`. Throws Error(kInvalidOptions) naming the format and the choices when there is none.
const ExportFormat& FindExportFormat(std::string_view name);

// The format an export name writes for this trial: "csv" keeps the Nexus layout for a trial read from a Nexus
// CSV (as OutputFormatFor does for a path). Throws as FindExportFormat does.
FileFormat ExportFileFormat(std::string_view name, const Trial& trial);

// The export name that writes a trial back in the format it was read from: a batch keeps every file's format.
std::string_view WriteBackFormat(FileFormat read_format);

// The name of a written file: the loaded name's stem (after any folder) with "-filled" when the trial holds
// filled samples, and the written format's extension: ("walk.c3d", kPlainCsv, 12) → "walk-filled.csv",
// ("dir/run.trial.trc", kC3d, 0) → "run.trial.c3d", an empty name → "trial…".
std::string SuggestedFileName(std::string_view loaded_name, FileFormat written, std::size_t filled_samples);

}  // namespace gapfill
