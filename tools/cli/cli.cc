#include "cli.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>

#include "gapfill/error.h"
#include "gapfill/formats.h"

namespace gapfill::cli {

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::string Args::require(const std::string& name) const {
  auto v = get(name);
  if (!v) Usage("missing --" + name);
  return *v;
}

double Args::number(const std::string& name, double fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(d)) Usage("--" + name + ": '" + *v + "' is not a number");
  return d;
}

long Args::integer(const std::string& name, long fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  char* end = nullptr;
  const long d = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0') Usage("--" + name + ": '" + *v + "' is not an integer");
  return d;
}

Args ParseArgs(const std::vector<std::string>& argv, const std::vector<std::string>& value_options,
               const std::vector<std::string>& flags) {
  auto in = [](const std::vector<std::string>& list, const std::string& s) {
    for (const auto& x : list)
      if (x == s) return true;
    return false;
  };
  Args args;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      std::string name = a.substr(a[1] == '-' ? 2 : 1);
      std::optional<std::string> value;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (name == "o") name = "output";
      if (in(flags, name)) {
        if (value) Usage("--" + name + " takes no value");
        args.options[name].push_back("true");
      } else if (in(value_options, name)) {
        if (!value) {
          if (i + 1 >= argv.size()) Usage("--" + name + " needs a value");
          value = argv[++i];
        }
        args.options[name].push_back(*value);
      } else {
        Usage("unknown option " + a);
      }
    } else {
      args.positional.push_back(a);
    }
  }
  return args;
}

std::vector<std::uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Failure(kBadInput, path, "cannot open the file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Failure(kBadInput, path, "cannot read the file");
  return bytes;
}

Trial ReadTrialFile(const std::string& path) {
  const auto bytes = ReadBytes(path);
  try {
    return ReadTrial(bytes);
  } catch (const Error& e) {
    throw Failure(kBadInput, path, e.what());
  }
}

void WriteTrialFile(const Trial& trial, const std::string& path) {
  const auto format = OutputFormatFor(path, trial);
  if (!format) Usage(path + ": unknown output extension (use .c3d, .csv, .tsv or .trc)");
  std::vector<std::uint8_t> bytes;
  try {
    bytes = WriteTrial(trial, *format);
  } catch (const Error& e) {
    throw Failure(kCannotWrite, path, e.what());
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Failure(kCannotWrite, path, "cannot write the file");
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Failure(kCannotWrite, path, "cannot write the file");
}

}  // namespace gapfill::cli
