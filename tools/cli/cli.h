// Shared pieces of the gapfill command-line tool: argument parsing, reading and writing files. JSON output is
// built with gapfill/json.h.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/json.h"
#include "gapfill/knockout.h"
#include "gapfill/trial.h"

namespace gapfill::cli {

// Exit statuses.
constexpr int kOk = 0;
constexpr int kUsage = 2;        // bad arguments or options
constexpr int kBadInput = 3;     // an input file that cannot be read
constexpr int kCannotWrite = 4;  // an output that cannot be written
constexpr int kIncomplete = 5;   // a batch ran, but not every file was filled completely (its manifest says which)

// Thrown by commands; main() prints "gapfill: <file>: <message>" (or "gapfill: <message>") and exits with status.
// The file and the message are kept as valid UTF-8 (ValidUtf8), whatever bytes a path or an argument holds.
struct Failure : std::runtime_error {
  Failure(int status_, const std::string& file_, const std::string& message)
      : std::runtime_error(ValidUtf8(message)), status(status_), file(ValidUtf8(file_)) {}
  int status;
  std::string file;
};
[[noreturn]] inline void Usage(const std::string& message) { throw Failure(kUsage, "", message); }

// Arguments: positionals, and options "--name value" / "--name=value" / flags. `flags` lists options that take no
// value; `repeatable` those that may be given several times.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;
  bool has(const std::string& name) const { return options.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string require(const std::string& name) const;  // Usage() when absent
  double number(const std::string& name, double fallback) const;
  long integer(const std::string& name, long fallback) const;
};
Args ParseArgs(const std::vector<std::string>& argv, const std::vector<std::string>& value_options,
               const std::vector<std::string>& flags);

std::vector<std::uint8_t> ReadBytes(const std::string& path);              // Failure(kBadInput)
Trial ReadTrialFile(const std::string& path);                              // Failure(kBadInput) with the reason
void WriteTrialFile(const Trial& trial, const std::string& path);          // format from the extension
void WriteTextFile(const std::string& path, const std::string& text);      // Failure(kCannotWrite)

// The commands. Each returns the exit status.
int Info(const std::vector<std::string>& argv);
int Convert(const std::vector<std::string>& argv);
int Knockout(const std::vector<std::string>& argv);  // knockout.cc
int Eval(const std::vector<std::string>& argv);      // knockout.cc
int Bench(const std::vector<std::string>& argv);     // bench.cc
// Options shared by knockout and bench (knockout.cc): --seed (0 to 2^64 − 1) and --where middle|edge.
std::uint64_t SeedOption(const Args& args, std::uint64_t fallback);
GapPlacement PlacementOption(const Args& args);
int FillCommand(const std::vector<std::string>& argv);  // fill.cc

}  // namespace gapfill::cli
