// gapfill: the native command-line tool. Each command lives in its own file; this one dispatches and prints
// failures as "gapfill: FILE: what went wrong (where)".
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "gapfill/error.h"
#include "gapfill/fill.h"

namespace {

struct Command {
  const char* name;
  const char* synopsis;
  const char* help;  // what `gapfill NAME --help` adds to the synopsis
  int (*run)(const std::vector<std::string>&);
};

const Command kCommands[] = {
    {"info", "info FILE [--json]                 format, markers, frames, rate, units, gaps",
     "Prints what FILE holds (any format gapfill reads, judged by content); --json for a machine-readable form.",
     gapfill::cli::Info},
    {"convert", "convert IN -o OUT                  write IN in the format of OUT's extension",
     "Reads IN and writes it as .c3d, .csv, .tsv or .trc, by OUT's extension.", gapfill::cli::Convert},
    {"fill", "fill IN -o OUT [--method NAME] [--set name=value ...] [--calibration FILE] [--report FILE.json] [-j N]\n"
             "  gapfill fill IN... -o OUTDIR [-j N] [--force] [--manifest FILE] [--shard K/N] [--method ...] [--set ...]",
     "One file: fills IN's gaps and writes OUT (format by its extension); -j N threads (default: one per core).\n"
     "A batch (several inputs, a folder, or -o naming a folder): every file named and every .c3d/.csv/.tsv/.trc\n"
     "inside the folders (recursively) is filled and written in its own format under OUTDIR at the same relative\n"
     "path, N files at once (-j, default: one per core). Outputs are written atomically; an output newer than its\n"
     "input and made with the same method and options is skipped unless --force; a file that fails does not stop\n"
     "the others. The manifest (JSON lines: file, status, method, samples filled/left, gaps, seconds, message;\n"
     "default OUTDIR/gapfill-manifest.jsonl) has one row per file. --shard K/N fills every N-th file from the K-th\n"
     "(tools/cluster). Exit status 0 when every file was filled completely, 5 otherwise.",
     gapfill::cli::FillCommand},
    {"knockout", "knockout IN -o OUT --length L --markers N [--where middle|edge] [--seed S] --mask M.json",
     "Knocks out artificial gaps (paper §4.2) and writes the mask of the knocked-out samples.", gapfill::cli::Knockout},
    {"eval", "eval --truth T --filled F --mask M.json [--json]   RMSE (mm) of a fill over knocked-out samples",
     "RMSE (paper §4.5) of F against T over the samples M.json lists.", gapfill::cli::Eval},
    {"bench", "bench FILES... [--methods a,b] [--lengths 60,120,240,600] [--markers 1,2,4,...] [--combos 4] [--where middle|edge] [--seed S] [--json OUT]\n"
              "  gapfill bench --masks-from RECORDING [--masks-from ...] COMPLETE... [--methods a,b] [--combos 1] [--seed S] [--json OUT]",
     "The paper's experiment (§4) over FILES: Tables 4-7; with --masks-from, the missingness of real recordings\n"
     "moved onto complete trials, scored by RMSE, coverage and implausible samples (docs/measuring.md).",
     gapfill::cli::Bench},
};

void PrintUsage(std::FILE* to) {
  std::fprintf(to, "usage: gapfill COMMAND ...   (gapfill COMMAND --help, gapfill --version)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(to, "  gapfill %s\n", c.synopsis);
}

bool AsksForHelp(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    PrintUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? gapfill::cli::kUsage : 0;
  }
  const std::string name = argv[1];
  if (name == "--version") {
    std::printf("gapfill %s\n", GAPFILL_VERSION);
    return 0;
  }
  std::vector<std::string> rest(argv + 2, argv + argc);
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    if (AsksForHelp(rest)) {
      std::printf("usage: gapfill %s\n\n%s\n", c.synopsis, c.help);
      if (name == "fill") {
        std::printf("\nmethods (--method):\n");
        for (const auto& m : gapfill::Methods()) std::printf("  %-16s %s\n", m.name.c_str(), m.description.c_str());
        std::printf("\noptions (--set name=value):\n");
        for (const auto& o : gapfill::OptionTable())
          std::printf("  %s=%s  (%s; %s) %s\n", o.name.c_str(), o.default_value.c_str(), o.type.c_str(),
                      o.methods.c_str(), o.description.c_str());
      }
      return 0;
    }
    try {
      return c.run(rest);
    } catch (const gapfill::cli::Failure& f) {
      if (f.file.empty()) std::fprintf(stderr, "gapfill: %s\n", f.what());
      else std::fprintf(stderr, "gapfill: %s: %s\n", f.file.c_str(), f.what());
      if (f.status == gapfill::cli::kUsage) std::fprintf(stderr, "usage: gapfill %s\n", c.synopsis);
      return f.status;
    } catch (const gapfill::Error& e) {
      std::fprintf(stderr, "gapfill: %s\n", e.what());
      return e.kind() == gapfill::ErrorKind::kInvalidOptions ? gapfill::cli::kUsage : gapfill::cli::kBadInput;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gapfill: internal error: %s\n", e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "gapfill: unknown command '%s'\n", gapfill::ValidUtf8(name).c_str());
  PrintUsage(stderr);
  return gapfill::cli::kUsage;
}
