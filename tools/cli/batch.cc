// gapfill fill IN... -o OUTDIR: a batch. Every file named, and every trial file inside the folders named
// (recursively), is filled and written back in its own format under OUTDIR at the same relative path.
//
// Contracts:
// - Atomic outputs: each is written to a temporary file beside it (".NAME.gapfill-tmp-PID") and renamed, so an
//   interrupted run never leaves a half-written output; a later run removes such leftovers of its own outputs.
// - Resumable: an output newer than its input whose manifest row (in --manifest, or OUTDIR's own manifest) says
//   it was made with the same method and options is skipped (status "skipped", the earlier row's figures),
//   unless --force.
// - One bad file never stops the batch: it gets a "failed" row with the reason and the others go on.
// - The manifest (JSON lines, one row per file, sorted by file; default OUTDIR/gapfill-manifest.jsonl) is a
//   journal while the batch runs (a row appended as each file ends, so a killed run keeps what it finished) and
//   is rewritten at the end with one row per file of this run. A row is appended after its output is renamed into
//   place, so a run killed between the two leaves an output without a row; the next run fills that file again
//   (nothing records the options it was made with), which costs time but never a wrong skip.
// - --shard K/N takes every N-th file of the sorted list from the K-th: N runs with K = 0..N−1 (a Slurm array, GNU
//   parallel) fill each file exactly once, with the same outputs as one run.
// - Files are started largest first (the manifest stays sorted by file), so that one long trial does not run
//   alone at the end.
// - Exit status 0 when every file was filled completely (or was already), kIncomplete otherwise.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "batch.h"
#include "gapfill/error.h"
#include "gapfill/formats.h"
#include "parallel_fill.h"

namespace gapfill::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kTempMark = ".gapfill-tmp-";
constexpr const char* kManifestName = "gapfill-manifest.jsonl";

bool HasTrialExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".c3d" || ext == ".csv" || ext == ".tsv" || ext == ".trc";
}

struct Item {
  fs::path input;
  std::string relative;  // generic form, '/'-separated: the output's path under OUTDIR and the manifest's "file"
};

// The inputs, sorted by relative path. Folders are walked recursively for trial files (by extension), leaving out
// OUTDIR, hidden entries and our temporary files; a file named explicitly is taken whatever its extension (the
// format comes from its content). Usage() when an input does not exist or two inputs share a relative path.
std::vector<Item> CollectInputs(const std::vector<std::string>& named, const fs::path& outdir) {
  std::error_code ec;
  const fs::path out_canonical = fs::weakly_canonical(outdir, ec);
  std::vector<Item> items;
  for (const std::string& name : named) {
    const fs::path p(name);
    if (fs::is_directory(p, ec)) {
      if (fs::weakly_canonical(p, ec) == out_canonical)
        Usage("-o " + outdir.string() + " is an input folder: the outputs would replace the recordings");
      fs::recursive_directory_iterator it(p, fs::directory_options::skip_permission_denied, ec), end;
      if (ec) throw Failure(kBadInput, name, "cannot list the folder: " + ec.message());
      for (; it != end; it.increment(ec)) {
        if (ec) throw Failure(kBadInput, name, "cannot list the folder: " + ec.message());
        const fs::path& e = it->path();
        const bool hidden = e.filename().string().rfind('.', 0) == 0;
        if (it->is_directory(ec)) {
          if (hidden || fs::weakly_canonical(e, ec) == out_canonical) it.disable_recursion_pending();
          continue;
        }
        if (!hidden && it->is_regular_file(ec) && HasTrialExtension(e))
          items.push_back({e, fs::relative(e, p, ec).generic_string()});
      }
    } else if (fs::exists(p, ec)) {
      items.push_back({p, p.filename().generic_string()});
    } else {
      throw Failure(kBadInput, name, "no such file or folder");
    }
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.relative < b.relative; });
  for (std::size_t i = 1; i < items.size(); ++i)
    if (items[i].relative == items[i - 1].relative)
      Usage(items[i - 1].input.string() + " and " + items[i].input.string() + " would both be written to " +
            items[i].relative);
  return items;
}

// The method and every option, as one string: the same text means the same fill.
std::string OptionsKey(const FillOptions& options, const std::optional<std::string>& calibration) {
  std::string key;
  for (const OptionInfo& o : OptionTable()) key += (key.empty() ? "" : " ") + o.name + "=" + GetOption(options, o.name);
  if (calibration) key += " calibration=" + *calibration;
  return key;
}

struct Row {
  std::string file, status, method, message, options;
  std::size_t samples_filled = 0, samples_left = 0, gaps = 0, gaps_filled = 0;
  double seconds = 0.0;
  bool complete() const { return (status == "filled" || status == "skipped") && samples_left == 0; }
};

std::string RowJson(const Row& r) {
  const Json row = {{"file", r.file},
                    {"status", r.status},
                    {"method", r.method},
                    {"samples_filled", r.samples_filled},
                    {"samples_left", r.samples_left},
                    {"gaps", r.gaps},
                    {"gaps_filled", r.gaps_filled},
                    {"seconds", std::round(r.seconds * 1000.0) / 1000.0},  // to the millisecond: people read it too
                    {"message", r.message},
                    {"options", r.options}};
  return WriteJsonLine(row) + "\n";
}

// The last row for each file in an earlier manifest (a journal may hold several), keyed by the file as written
// (ValidUtf8 of its relative path); lines that are not rows of ours (a run killed mid-line) are ignored.
std::map<std::string, Row> ReadManifest(const fs::path& path) {
  std::map<std::string, Row> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) continue;
    auto text = [&](const char* name) -> std::optional<std::string> {
      const auto it = j.find(name);
      if (it == j.end() || !it->is_string()) return std::nullopt;
      return it->get<std::string>();
    };
    auto count = [&](const char* name) -> std::size_t {
      const auto it = j.find(name);
      return it != j.end() && it->is_number_unsigned() ? it->get<std::size_t>() : 0;
    };
    const auto file = text("file"), status = text("status"), options = text("options");
    if (!file || !status || !options) continue;
    Row r;
    r.file = *file, r.status = *status, r.options = *options;
    r.method = text("method").value_or("");
    r.message = text("message").value_or("");
    r.samples_filled = count("samples_filled"), r.samples_left = count("samples_left");
    r.gaps = count("gaps"), r.gaps_filled = count("gaps_filled");
    rows[r.file] = r;
  }
  return rows;
}

// Writes bytes to `path` through a temporary file beside it and a rename. Throws Failure(kCannotWrite).
void WriteAtomically(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw Failure(kCannotWrite, path.string(), "cannot make its folder: " + ec.message());
  const fs::path temp = path.parent_path() / ("." + path.filename().string() + kTempMark + std::to_string(getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      throw Failure(kCannotWrite, path.string(), "cannot write the file");
    }
  }
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw Failure(kCannotWrite, path.string(), "cannot write the file: " + ec.message());
  }
}

// Removes what an interrupted run left of these outputs' temporary files (each folder listed once).
void RemoveLeftovers(const std::vector<fs::path>& outputs) {
  std::map<fs::path, std::vector<std::string>> by_folder;
  for (const fs::path& p : outputs) by_folder[p.parent_path()].push_back("." + p.filename().string() + kTempMark);
  std::error_code ec;
  for (const auto& [folder, prefixes] : by_folder) {
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      for (const std::string& prefix : prefixes)
        if (name.rfind(prefix, 0) == 0) fs::remove(it->path(), ec);
    }
  }
}

struct Shard {
  std::size_t index = 0, count = 1;
};

Shard ShardOption(const Args& args) {
  const auto v = args.get("shard");
  if (!v) return {};
  const auto slash = v->find('/');
  char* end = nullptr;
  Shard s;
  if (slash != std::string::npos) {
    s.index = std::strtoul(v->c_str(), &end, 10);
    const bool index_ok = end == v->c_str() + slash && slash > 0;
    s.count = std::strtoul(v->c_str() + slash + 1, &end, 10);
    if (index_ok && *end == '\0' && slash + 1 < v->size() && s.count > 0 && s.index < s.count) return s;
  }
  Usage("--shard: '" + *v + "' is not K/N with 0 <= K < N");
}

std::string Duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace

unsigned JobsOption(const Args& args) {
  const long j = args.integer("j", 0);
  if (j < 0 || j > 1024) Usage("-j: " + std::to_string(j) + " must be in [0, 1024] (0: one per core)");
  return ThreadCount(static_cast<unsigned>(j));
}

bool IsBatch(const Args& args) {
  JobsOption(args);  // checked before any file is read, in either case
  std::error_code ec;
  const auto out = args.get("output");
  bool batch = args.positional.size() > 1 || (out && !out->empty() && (fs::is_directory(*out, ec) || out->back() == '/'));
  for (const std::string& p : args.positional) batch = batch || fs::is_directory(p, ec);
  if (!batch && (args.has("force") || args.has("manifest") || args.has("shard")))
    Usage("--force, --manifest and --shard are for a batch (several inputs or a folder, -o OUTDIR)");
  if (batch && args.has("report")) Usage("--report is for one file; a batch writes a manifest (--manifest)");
  return batch;
}

int FillBatch(const Args& args, const FillOptions& options) {
  const fs::path outdir = args.require("output");
  const unsigned jobs = JobsOption(args);
  const Shard shard = ShardOption(args);
  const bool force = args.has("force");
  const fs::path manifest_path = args.get("manifest").value_or((outdir / kManifestName).string());
  std::optional<Trial> calibration;
  const auto calibration_path = args.get("calibration");
  if (calibration_path) calibration = ReadTrialFile(*calibration_path);
  const std::string key = OptionsKey(options, calibration_path);

  std::error_code ec;
  if (fs::exists(outdir, ec) && !fs::is_directory(outdir, ec))
    Usage("-o " + outdir.string() + " is a file; a batch writes into a folder");
  std::vector<Item> items;
  {
    const std::vector<Item> all = CollectInputs(args.positional, outdir);
    for (std::size_t i = shard.index; i < all.size(); i += shard.count) items.push_back(all[i]);
  }
  std::vector<fs::path> outputs;
  for (const Item& item : items) outputs.push_back(outdir / item.relative);
  RemoveLeftovers(outputs);
  // What earlier runs did: this run's manifest, and OUTDIR's own when this one is elsewhere (a shard's: the shards
  // of a merged run may have fallen differently over the list).
  std::map<std::string, Row> earlier = ReadManifest(manifest_path);
  if (const fs::path merged = outdir / kManifestName; merged != manifest_path)
    earlier.merge(ReadManifest(merged));  // keeps this run's manifest's row where both have one

  if (manifest_path.has_parent_path()) fs::create_directories(manifest_path.parent_path(), ec);
  std::ofstream journal(manifest_path, std::ios::app);
  if (!journal) throw Failure(kCannotWrite, manifest_path.string(), "cannot write the manifest");

  std::vector<Row> rows(items.size());
  std::mutex lock;  // guards the journal, the progress line and `done`
  std::size_t done = 0;
  const bool terminal = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto finish = [&](std::size_t i, Row row) {
    std::lock_guard<std::mutex> guard(lock);
    journal << RowJson(row) << std::flush;
    if (row.status == "failed") std::fprintf(stderr, "%sgapfill: %s: %s\n", terminal ? "\r\033[K" : "",
                                             ValidUtf8(items[i].input.string()).c_str(), row.message.c_str());
    rows[i] = std::move(row);
    ++done;
    if (terminal) {
      const double elapsed = seconds_since(start), rate = done / std::max(elapsed, 1e-9);
      const int width = 30, filled = static_cast<int>(width * done / items.size());
      std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu files, %.1f files/min, %s left", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), done, items.size(), 60.0 * rate,
                   Duration((items.size() - done) / rate).c_str());
    }
  };

  // Files at once: `jobs`; a fill's own threads share out what is left over when there are fewer files.
  const unsigned per_fill = items.empty() ? 1 : std::max<unsigned>(1, jobs / std::min<std::size_t>(jobs, items.size()));
  // Largest files first: a long trial started last would leave the other threads idle while it runs alone.
  std::vector<std::size_t> order(items.size());
  std::vector<std::uintmax_t> size(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    order[i] = i;
    std::error_code unknown;  // a file that cannot be sized goes last and fails when read
    size[i] = fs::file_size(items[i].input, unknown);
    if (unknown) size[i] = 0;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return size[a] > size[b]; });
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t n; (n = next++) < items.size();) {
      const std::size_t i = order[n];
      const Item& item = items[i];
      const fs::path& out = outputs[i];
      Row row;
      row.file = item.relative;
      row.options = key;
      row.method = options.method;
      const auto t0 = std::chrono::steady_clock::now();
      if (!force) {
        const auto e = earlier.find(ValidUtf8(item.relative));
        std::error_code e1, e2;
        if (e != earlier.end() && e->second.options == key && e->second.status != "failed" &&
            fs::last_write_time(out, e1) > fs::last_write_time(item.input, e2) && !e1 && !e2) {
          row = e->second;
          row.status = "skipped";
          row.seconds = 0.0;
          row.message = "up to date: filled earlier with the same method and options";
          finish(i, std::move(row));
          continue;
        }
      }
      try {
        std::error_code same;
        if (fs::equivalent(item.input, out, same))
          throw Failure(kCannotWrite, out.string(), "the output would replace its input; choose another -o");
        const Trial input = ReadTrialFile(item.input.string());
        const FillResult result = ParallelFill(input, options, per_fill, {}, calibration ? &*calibration : nullptr);
        const FillReport& r = result.report;
        std::vector<std::uint8_t> bytes;
        try {
          bytes = WriteTrial(result.trial, result.trial.source.format);
        } catch (const Error& e) {
          throw Failure(kCannotWrite, out.string(), e.what());
        }
        WriteAtomically(out, bytes);
        row.method = r.method;
        row.samples_filled = r.samples_filled;
        row.samples_left = r.samples_missing - r.samples_filled;
        row.gaps = r.gaps.size();
        for (const GapReport& g : r.gaps) row.gaps_filled += g.status == GapStatus::kFilled;
        row.status = row.samples_left == 0 ? "filled" : "partly filled";
        if (row.samples_left > 0)
          row.message = std::to_string(row.gaps - row.gaps_filled) + " of " + std::to_string(row.gaps) +
                        " gaps not completely filled";
      } catch (const Failure& f) {
        row.status = "failed";
        row.message = f.what();
      } catch (const Error& e) {
        row.status = "failed";
        row.message = e.what();
      } catch (const std::exception& e) {
        row.status = "failed";
        row.message = std::string("internal error: ") + e.what();
      }
      row.seconds = seconds_since(t0);
      finish(i, std::move(row));
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(jobs, items.size()); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (terminal && !items.empty()) std::fprintf(stderr, "\r\033[K");
  journal.close();

  std::string text;
  std::map<std::string, std::size_t> counts;
  bool complete = true;
  for (const Row& r : rows) {
    text += RowJson(r);
    ++counts[r.status];
    complete = complete && r.complete();
  }
  WriteAtomically(manifest_path, std::vector<std::uint8_t>(text.begin(), text.end()));
  std::string summary;
  for (const char* s : {"filled", "partly filled", "skipped", "failed"})
    if (counts[s]) summary += (summary.empty() ? "" : ", ") + std::to_string(counts[s]) + " " + s;
  std::printf("%zu file%s: %s in %.1f s (manifest: %s)\n", items.size(), items.size() == 1 ? "" : "s",
              summary.empty() ? "nothing to do" : summary.c_str(), seconds_since(start), manifest_path.c_str());
  return complete ? kOk : kIncomplete;
}

}  // namespace gapfill::cli
