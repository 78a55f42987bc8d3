// The gap generator of §4.2 and its mask file. Randomness comes from SplitMix64 with integer-only draws, so a seed
// gives the same mask natively, in WASM and with any standard library.
#include "gapfill/knockout.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>

#include "gapfill/error.h"
#include "gapfill/json.h"

namespace gapfill {
namespace {

std::uint64_t Mix(std::uint64_t x) { return SplitMix64(x).Next(); }

constexpr int kPlacementAttempts = 64;
constexpr std::size_t kMaxMaskSamples = std::size_t{1} << 27;

std::vector<KnockoutWindow> DrawWindows(SplitMix64& rng, const KnockoutSpec& spec, std::size_t frames) {
  const std::size_t len = spec.length;
  if (spec.placement == GapPlacement::kEdge) {
    if (rng.Below(2) == 0) return {{0, len - 1}};
    return {{frames - len, frames - 1}};
  }
  // Starts s1 < s2 with 1 <= s1, s2 + len - 1 <= frames - 2 and s2 >= s1 + len + 1 (one measured frame between).
  // With t = s2 - len the pairs are exactly the 2-subsets {s1 < t} of {1, ..., frames - 1 - 2 len}: draw one.
  const std::uint64_t k = frames - 1 - 2 * len;
  std::uint64_t a = rng.Below(k), b = rng.Below(k - 1);
  if (b >= a) ++b;
  if (a > b) std::swap(a, b);
  const std::size_t s1 = 1 + a, s2 = 1 + b + len;
  return {{s1, s1 + len - 1}, {s2, s2 + len - 1}};
}

}  // namespace

std::uint64_t SplitMix64::Next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t SplitMix64::Below(std::uint64_t n) {
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);  // reject the incomplete top range
  std::uint64_t x;
  do x = Next();
  while (x >= limit);
  return x % n;
}

double SplitMix64::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

std::string_view GapPlacementName(GapPlacement placement) {
  return placement == GapPlacement::kEdge ? "edge" : "middle";
}

std::size_t KnockoutMask::removed_samples() const {
  return static_cast<std::size_t>(std::count(removed.begin(), removed.end(), std::uint8_t{1}));
}

KnockoutMask Knockout(Trial& trial, const KnockoutSpec& spec) {
  const std::size_t frames = trial.frames, n = trial.markers();
  const std::string where = "knockout (" + std::string(GapPlacementName(spec.placement)) + ", " +
                            std::to_string(spec.length) + " frames, " + std::to_string(spec.markers) +
                            " markers): ";
  if (spec.length == 0) throw Error(ErrorKind::kInvalidOptions, where + "the gap length must be at least 1 frame");
  if (spec.markers == 0) throw Error(ErrorKind::kInvalidOptions, where + "at least 1 marker must lose samples");
  if (spec.markers > n)
    throw Error(ErrorKind::kInvalidOptions,
                where + "the trial has only " + std::to_string(n) + " markers");
  const std::size_t need = KnockoutMinimumFrames(spec.length, spec.placement);
  if (frames < need)
    throw Error(ErrorKind::kInvalidOptions,
                where + "the trial has " + std::to_string(frames) + " frames; this needs at least " +
                    std::to_string(need) +
                    (spec.placement == GapPlacement::kMiddle
                         ? " (two gaps, one frame between them and one at each end)"
                         : " (one gap and one frame left)"));

  SplitMix64 rng(spec.seed);
  std::vector<KnockoutWindow> windows;
  std::vector<std::size_t> eligible;
  for (int attempt = 0; attempt < kPlacementAttempts; ++attempt) {
    windows = DrawWindows(rng, spec, frames);
    eligible.clear();
    for (std::size_t m = 0; m < n; ++m) {
      // Measured throughout each window and in the frames just outside it, so that each removed run is a gap
      // of exactly spec.length frames bounded by measured samples (it does not merge with a gap of the trial).
      bool measured = true;
      for (const auto& w : windows) {
        const std::size_t first = w.first == 0 ? 0 : w.first - 1, last = std::min(w.last + 1, frames - 1);
        for (std::size_t f = first; f <= last && measured; ++f)
          measured = trial.state_at(f, m) == SampleState::kMeasured;
      }
      if (measured) eligible.push_back(m);
    }
    if (eligible.size() >= spec.markers) break;
  }
  if (eligible.size() < spec.markers)
    throw Error(ErrorKind::kInvalidOptions,
                where + "no placement found where " + std::to_string(spec.markers) +
                    " markers are measured throughout the gap window(s) (tried " +
                    std::to_string(kPlacementAttempts) + " placements; the trial has too many missing samples)");

  // A uniform subset of spec.markers eligible markers: partial Fisher-Yates.
  for (std::size_t i = 0; i < spec.markers; ++i)
    std::swap(eligible[i], eligible[i + rng.Below(eligible.size() - i)]);
  eligible.resize(spec.markers);
  std::sort(eligible.begin(), eligible.end());

  KnockoutMask mask;
  mask.frames = frames;
  mask.markers = n;
  mask.removed.assign(frames * n, 0);
  mask.marker_indices = eligible;
  mask.windows = windows;
  mask.spec = spec;
  for (std::size_t m : eligible) {
    mask.labels.push_back(trial.labels[m]);
    for (const auto& w : windows)
      for (std::size_t f = w.first; f <= w.last; ++f) {
        mask.removed[f * n + m] = 1;
        double* p = trial.at(f, m);
        p[0] = p[1] = p[2] = 0.0;
        trial.state[trial.sample(f, m)] = SampleState::kMissing;
      }
  }
  return mask;
}

std::size_t KnockoutMinimumFrames(std::size_t length, GapPlacement placement) {
  return placement == GapPlacement::kMiddle ? 2 * length + 3 : length + 1;
}

std::uint64_t KnockoutSeed(std::uint64_t base, std::string_view trial_name, std::size_t length,
                           std::size_t markers, std::size_t combination) {
  std::uint64_t name_hash = 0xcbf29ce484222325ULL;  // FNV-1a
  for (unsigned char c : trial_name) name_hash = (name_hash ^ c) * 0x100000001b3ULL;
  std::uint64_t h = Mix(base);
  for (std::uint64_t v : {name_hash, std::uint64_t{length}, std::uint64_t{markers}, std::uint64_t{combination}})
    h = Mix(h ^ v);
  return h;
}

void ApplyMask(Trial& trial, const KnockoutMask& mask) {
  if (mask.frames != trial.frames || mask.markers != trial.markers())
    throw Error(ErrorKind::kInvalidInput,
                "the mask is for " + std::to_string(mask.frames) + " frames x " + std::to_string(mask.markers) +
                    " markers, the trial has " + std::to_string(trial.frames) + " x " +
                    std::to_string(trial.markers()));
  for (std::size_t s = 0; s < mask.removed.size(); ++s) {
    if (!mask.removed[s]) continue;
    if (trial.state[s] != SampleState::kMeasured)
      throw Error(ErrorKind::kInvalidInput, "the mask removes marker " + trial.labels[s % mask.markers] +
                                                " at frame index " + std::to_string(s / mask.markers) +
                                                ", which the trial does not have as a measured sample");
  }
  for (std::size_t s = 0; s < mask.removed.size(); ++s) {
    if (!mask.removed[s]) continue;
    trial.state[s] = SampleState::kMissing;
    trial.xyz[s * 3] = trial.xyz[s * 3 + 1] = trial.xyz[s * 3 + 2] = 0.0;
  }
}

// ---- JSON --------------------------------------------------------------------------------------------------

namespace {

constexpr int kMaxMaskDepth = 16;  // the mask nests three deep; deeper is not a mask

// `where` names the value (removed[3], windows[0]), or is empty when `what` names it already.
[[noreturn]] void Bad(const std::string& where, const std::string& what) {
  throw Error(ErrorKind::kInvalidInput, "mask JSON: " + (where.empty() ? "" : where + ": ") + what);
}

std::string Indexed(const char* array, std::size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

// A non-negative integer that a double holds exactly (JSON numbers are doubles to most readers).
std::size_t Integer(const Json& v, const std::string& name, const std::string& where = "") {
  if (!v.is_number()) Bad(where, name + " must be a number");
  if (!v.is_number_unsigned()) Bad(where, name + " must be a non-negative integer, not " + v.dump());
  const auto u = v.get<std::uint64_t>();
  if (u > 999'999'999'999'999ULL) Bad(where, name + " = " + std::to_string(u) + " is too large");
  return static_cast<std::size_t>(u);
}

const Json* Member(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const Json& Required(const Json& object, const char* key, const std::string& where = "") {
  const Json* v = Member(object, key);
  if (!v) Bad(where, std::string("missing member \"") + key + "\"");
  return *v;
}

const Json& Array(const Json& v, const std::string& name) {
  if (!v.is_array()) Bad("", name + " must be an array");
  return v;
}

// The library's parser, with the two rules it does not have: no member twice in an object (the library would keep
// the last silently) and a bounded depth. Syntax errors name the byte offset.
Json ParseMaskDocument(const std::string& text) {
  std::vector<std::vector<std::string>> open_objects;  // the member names seen so far in each open object
  const Json::parser_callback_t check = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > kMaxMaskDepth) Bad("", "nested too deeply");
    switch (event) {
      case Json::parse_event_t::object_start: open_objects.emplace_back(); break;
      case Json::parse_event_t::object_end: open_objects.pop_back(); break;
      case Json::parse_event_t::key: {
        const std::string& key = parsed.get_ref<const std::string&>();
        auto& seen = open_objects.back();
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) Bad("", "member \"" + key + "\" appears twice");
        seen.push_back(key);
        break;
      }
      default: break;
    }
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: <what>"; keep <what>.
    // e.byte counts the bytes read, the offending one included: its 0-based offset is one less.
    std::string what = e.what();
    if (const auto colon = what.find(": ", what.find("parse error")); colon != std::string::npos)
      what = what.substr(colon + 2);
    throw Error(ErrorKind::kInvalidInput,
                "mask JSON: " + what + " (at byte " + std::to_string(e.byte > 0 ? e.byte - 1 : 0) + ")");
  }
}

KnockoutMask Parse(const std::string& json, const std::size_t* expected_frames, const std::size_t* expected_markers) {
  const Json doc = ParseMaskDocument(json);
  if (!doc.is_object()) Bad("", "the mask must be a JSON object");
  static const char* const kKnown[] = {"format", "version", "frames", "markers", "placement", "length", "count",
                                       "seed", "marker_indices", "labels", "windows", "removed"};
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& key = it.key();
    if (std::find_if(std::begin(kKnown), std::end(kKnown), [&](const char* k) { return key == k; }) ==
        std::end(kKnown))
      Bad("", "unknown member \"" + key + "\"");
  }
  const Json& format = Required(doc, "format");
  if (format != "gapfill-knockout-mask") Bad("", "\"format\" must be \"gapfill-knockout-mask\"");
  const Json& version = Required(doc, "version");
  if (Integer(version, "version") != 1) Bad("", "unsupported version " + version.dump() + " (this reads 1)");

  KnockoutMask mask;
  mask.frames = Integer(Required(doc, "frames"), "frames");
  mask.markers = Integer(Required(doc, "markers"), "markers");
  if (expected_frames && mask.frames != *expected_frames)
    Bad("", "the mask is for " + std::to_string(mask.frames) + " frames, the trial has " +
                std::to_string(*expected_frames));
  if (expected_markers && mask.markers != *expected_markers)
    Bad("", "the mask is for " + std::to_string(mask.markers) + " markers, the trial has " +
                std::to_string(*expected_markers));
  if (mask.frames == 0 || mask.markers == 0) Bad("", "frames and markers must be at least 1");
  if (mask.markers > kMaxMaskSamples / mask.frames)
    Bad("", std::to_string(mask.frames) + " frames x " + std::to_string(mask.markers) +
                " markers is more than the 2^27 samples a mask may have");

  if (const Json* p = Member(doc, "placement")) {
    if (*p != "middle" && *p != "edge") Bad("", "\"placement\" must be \"middle\" or \"edge\"");
    mask.spec.placement = *p == "edge" ? GapPlacement::kEdge : GapPlacement::kMiddle;
  }
  if (const Json* p = Member(doc, "length")) mask.spec.length = Integer(*p, "length");
  if (const Json* p = Member(doc, "count")) mask.spec.markers = Integer(*p, "count");
  if (const Json* p = Member(doc, "seed")) {
    const std::string t = p->is_string() ? p->get<std::string>() : "";
    if (t.empty() || t.size() > 20 || t.find_first_not_of("0123456789") != std::string::npos)
      Bad("", "\"seed\" must be a string of decimal digits");
    errno = 0;
    mask.spec.seed = std::strtoull(t.c_str(), nullptr, 10);
    if (errno == ERANGE) Bad("", "\"seed\" does not fit in 64 bits");
  }
  if (const Json* p = Member(doc, "windows")) {
    const Json& windows = Array(*p, "windows");
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const Json& w = windows[i];
      const std::string at = Indexed("windows", i);
      if (!w.is_array() || w.size() != 2) Bad(at, "each window must be [first, last]");
      const KnockoutWindow win{Integer(w[0], "window first", at), Integer(w[1], "window last", at)};
      if (win.first > win.last || win.last >= mask.frames)
        Bad(at, "window [" + std::to_string(win.first) + ", " + std::to_string(win.last) + "] is not within " +
                    std::to_string(mask.frames) + " frames");
      mask.windows.push_back(win);
    }
  }

  // Runs are collected, sorted and merged before marking, so overlapping runs cost no more than the mask's size.
  struct Run { std::size_t marker, first, last; };
  std::vector<Run> runs;
  const Json& removed = Array(Required(doc, "removed"), "removed");
  for (std::size_t i = 0; i < removed.size(); ++i) {
    const Json& r = removed[i];
    const std::string at = Indexed("removed", i);
    if (!r.is_object()) Bad(at, "each removed run must be an object {marker, first, last}");
    const std::size_t m = Integer(Required(r, "marker", at), "marker", at);
    const std::size_t first = Integer(Required(r, "first", at), "first", at);
    const std::size_t last = Integer(Required(r, "last", at), "last", at);
    if (r.size() != 3) Bad(at, "a removed run has exactly the members marker, first and last");
    if (m >= mask.markers) Bad(at, "marker " + std::to_string(m) + " is not below markers = " + std::to_string(mask.markers));
    if (first > last || last >= mask.frames)
      Bad(at, "run " + std::to_string(first) + "-" + std::to_string(last) + " is not within " +
                  std::to_string(mask.frames) + " frames");
    runs.push_back({m, first, last});
  }
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return a.marker != b.marker ? a.marker < b.marker : a.first < b.first;
  });
  mask.removed.assign(mask.frames * mask.markers, 0);
  for (std::size_t i = 0; i < runs.size();) {
    Run merged = runs[i++];
    while (i < runs.size() && runs[i].marker == merged.marker && runs[i].first <= merged.last + 1)
      merged.last = std::max(merged.last, runs[i++].last);
    for (std::size_t f = merged.first; f <= merged.last; ++f) mask.removed[f * mask.markers + merged.marker] = 1;
    if (mask.marker_indices.empty() || mask.marker_indices.back() != merged.marker)
      mask.marker_indices.push_back(merged.marker);
  }

  if (const Json* p = Member(doc, "marker_indices")) {
    const Json& listed_json = Array(*p, "marker_indices");
    std::vector<std::size_t> listed;
    for (std::size_t i = 0; i < listed_json.size(); ++i)
      listed.push_back(Integer(listed_json[i], "marker index", Indexed("marker_indices", i)));
    if (listed != mask.marker_indices) Bad("", "marker_indices disagree with the markers of \"removed\"");
  }
  if (const Json* p = Member(doc, "labels")) {
    for (const Json& l : Array(*p, "labels")) {
      if (!l.is_string()) Bad("", "labels must be strings");
      mask.labels.push_back(l.get<std::string>());
    }
    if (mask.labels.size() != mask.marker_indices.size())
      Bad("", std::to_string(mask.labels.size()) + " labels for " + std::to_string(mask.marker_indices.size()) +
                  " masked markers");
  }
  return mask;
}

}  // namespace

std::string MaskToJson(const KnockoutMask& mask) {
  Json windows = Json::array(), removed = Json::array();
  for (const KnockoutWindow& w : mask.windows) windows.push_back({w.first, w.last});
  for (std::size_t m = 0; m < mask.markers; ++m) {
    std::size_t f = 0;
    while (f < mask.frames) {
      if (!mask.removed[f * mask.markers + m]) { ++f; continue; }
      std::size_t last = f;
      while (last + 1 < mask.frames && mask.removed[(last + 1) * mask.markers + m]) ++last;
      removed.push_back({{"marker", m}, {"first", f}, {"last", last}});
      f = last + 1;
    }
  }
  const Json doc = {{"format", "gapfill-knockout-mask"},
                    {"version", 1},
                    {"frames", mask.frames},
                    {"markers", mask.markers},
                    {"placement", std::string(GapPlacementName(mask.spec.placement))},
                    {"length", mask.spec.length},
                    {"count", mask.spec.markers},
                    {"seed", std::to_string(mask.spec.seed)},
                    {"marker_indices", mask.marker_indices},
                    {"labels", mask.labels},
                    {"windows", windows},
                    {"removed", removed}};
  return WriteJson(doc, {"removed"});
}

KnockoutMask MaskFromJson(const std::string& json) { return Parse(json, nullptr, nullptr); }

KnockoutMask MaskFromJson(const std::string& json, std::size_t expected_frames, std::size_t expected_markers) {
  return Parse(json, &expected_frames, &expected_markers);
}

}  // namespace gapfill
