// gapfill: the native command-line tool. Each command lives in its own file; this one dispatches and prints
// failures as "gapfill: FILE: what went wrong (where)".
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "gapfill/error.h"

namespace {

struct Command {
  const char* name;
  const char* synopsis;
  int (*run)(const std::vector<std::string>&);
};

const Command kCommands[] = {
    {"info", "info FILE [--json]                 format, markers, frames, rate, units, gaps", gapfill::cli::Info},
    {"convert", "convert IN -o OUT                  write IN in the format of OUT's extension",
     gapfill::cli::Convert},
    {"fill", "fill IN -o OUT [--method NAME] [--set name=value ...] [--calibration FILE] [--report FILE.json]", gapfill::cli::FillCommand},
    {"knockout", "knockout IN -o OUT --length L --markers N [--where middle|edge] [--seed S] --mask M.json", gapfill::cli::Knockout},
    {"eval", "eval --truth T --filled F --mask M.json [--json]   RMSE (mm) of a fill over knocked-out samples", gapfill::cli::Eval},
    {"bench", "bench FILES... [--methods a,b] [--lengths 60,120,240,600] [--markers 1,2,4,...] [--combos 4] [--where middle|edge] [--seed S] [--json OUT]\n"
              "  gapfill bench --masks-from RECORDING [--masks-from ...] COMPLETE... [--methods a,b] [--combos 1] [--seed S] [--json OUT]", gapfill::cli::Bench},
};

void PrintUsage(std::FILE* to) {
  std::fprintf(to, "usage: gapfill COMMAND ...\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(to, "  gapfill %s\n", c.synopsis);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    PrintUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? gapfill::cli::kUsage : 0;
  }
  const std::string name = argv[1];
  std::vector<std::string> rest(argv + 2, argv + argc);
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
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
  std::fprintf(stderr, "gapfill: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return gapfill::cli::kUsage;
}
