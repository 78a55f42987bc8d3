// The WASM boundary: free functions over typed arrays and plain objects (Embind). No C++ object handle leaves
// this file: the trial the worker works on lives in a function-local static session, one per module instance
// (one per worker). Every gapfill::Error comes back as data, {error: {kind, message}}, never as a thrown
// number or an abort; the message is exactly what the CLI prints after "gapfill: FILE: ".
//
// Arrays out are fresh JS typed arrays (one bulk copy from the heap), so they stay valid when the heap grows and
// can be transferred to the page. Layouts follow trial.h: points are frames × markers × 3 in the trial's units,
// index ((f * markers) + m) * 3 + axis, with NaN for missing samples; states are frames × markers (0 measured,
// 1 missing, 2 filled).
#include <emscripten/bind.h>
#include <emscripten/emscripten.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <new>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gapfill/error.h"
#include "gapfill/explain.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/gaps.h"
#include "gapfill/trial.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"
#include "gapfill/split_fill.h"

namespace {

using emscripten::val;
using gapfill::Trial;

// What one worker holds. `loaded` is the trial as read; `base` is what a fill starts from (the loaded trial, or
// after knockout() the loaded trial with samples removed); `current` is the latest result (what write() writes).
// The three share one immutable trial until one of them changes (a trial of 216,000 frames × 100 markers is
// 0.9 GB with its source file; three copies of it would not leave room in the module's 4 GB for a fill).
using SharedTrial = std::shared_ptr<const Trial>;
struct Session {
  SharedTrial loaded, base, current;
  std::string name;
  std::optional<gapfill::KnockoutMask> mask;  // set by knockout(), cleared by load() and undo()
  // The split fill last prepared (A_i, parts) and the trial it was prepared on (held, so that it stays valid):
  // a worker that runs several parts of one fill plans it once. Dropped when the trial it holds is replaced.
  SharedTrial split_trial;
  std::unique_ptr<gapfill::SplitFill> split;
};
Session& TheSession() {
  static Session session;
  return session;
}

val ErrorValue(std::string_view kind, const std::string& message) {
  val e = val::object();
  e.set("kind", std::string(kind));
  e.set("message", message);
  val r = val::object();
  r.set("error", e);
  return r;
}

// Runs `body`, turning every exception into data. gapfill::Error keeps its kind; anything else is a bug or
// resource exhaustion and is reported as kind "internal".
template <class Body>
val Guard(Body&& body) {
  try {
    return body();
  } catch (const gapfill::Error& e) {
    return ErrorValue(gapfill::ErrorKindName(e.kind()), e.what());
  } catch (const std::bad_alloc&) {
    return ErrorValue("internal", "out of memory");
  } catch (const std::exception& e) {
    return ErrorValue("internal", e.what());
  }
}

[[noreturn]] void NothingLoaded() {
  throw gapfill::Error(gapfill::ErrorKind::kInvalidInput, "no trial is loaded (send a file first)");
}

template <class T>
val CopyToJs(const char* constructor, const T* data, std::size_t n) {
  val array = val::global(constructor).new_(n);
  if (n) array.call<void>("set", val(emscripten::typed_memory_view(n, data)));
  return array;
}

val StringArray(const std::vector<std::string>& strings) {
  val a = val::array();
  for (std::size_t i = 0; i < strings.size(); ++i) a.set(i, strings[i]);
  return a;
}

val FiniteOrNull(double v) { return std::isfinite(v) ? val(v) : val::null(); }

val PointsF32(const Trial& t) {
  std::vector<float> p(t.xyz.size());
  for (std::size_t s = 0; s < t.state.size(); ++s)
    for (int a = 0; a < 3; ++a)
      p[s * 3 + a] = t.state[s] == gapfill::SampleState::kMissing ? std::numeric_limits<float>::quiet_NaN()
                                                                  : static_cast<float>(t.xyz[s * 3 + a]);
  return CopyToJs("Float32Array", p.data(), p.size());
}

val PointsF64(const Trial& t) {
  std::vector<double> p(t.xyz);
  for (std::size_t s = 0; s < t.state.size(); ++s)
    if (t.state[s] == gapfill::SampleState::kMissing)
      p[s * 3] = p[s * 3 + 1] = p[s * 3 + 2] = std::numeric_limits<double>::quiet_NaN();
  return CopyToJs("Float64Array", p.data(), p.size());
}

val States(const Trial& t) {
  static_assert(sizeof(gapfill::SampleState) == 1, "states cross as bytes");
  return CopyToJs("Uint8Array", reinterpret_cast<const std::uint8_t*>(t.state.data()), t.state.size());
}

val GapsValue(const Trial& t) {
  val a = val::array();
  const auto gaps = gapfill::FindGaps(t);
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    val g = val::object();
    g.set("marker", gaps[i].marker);
    g.set("label", t.labels[gaps[i].marker]);
    g.set("first", gaps[i].first);
    g.set("last", gaps[i].last);
    a.set(i, g);
  }
  return a;
}

val Summary(const Trial& t, const std::string& name) {
  val s = val::object();
  s.set("name", name);
  s.set("format", std::string(gapfill::FormatName(t.source.format)));
  s.set("variant", t.source.variant);
  s.set("markers", StringArray(t.labels));
  s.set("fileLabels", StringArray(t.file_labels));
  val others = val::array();
  std::size_t n = 0;
  for (const auto& p : t.source.points) {
    if (p.kind == gapfill::PointKind::kMarker) continue;
    val o = val::object();
    o.set("label", p.label);
    o.set("kind", std::string(gapfill::PointKindName(p.kind)));
    others.set(n++, o);
  }
  s.set("otherPoints", others);
  s.set("frames", t.frames);
  s.set("declaredFrames", static_cast<double>(t.source.declared_frames));  // a JS number: exact below 2^53
  s.set("firstFrame", static_cast<double>(t.first_frame));
  s.set("rate", t.rate);
  s.set("units", std::string(gapfill::UnitsName(t.units)));
  s.set("analogChannels", t.source.analog_channels);
  s.set("analogRate", t.source.analog_rate);
  s.set("missingFraction", gapfill::MissingFraction(t));
  s.set("notes", StringArray(t.source.notes));
  return s;
}

// The trial as arrays. `float64`: also the exact coordinates, for callers that compare with native results.
val TrialValue(const Trial& t, bool float64) {
  val r = val::object();
  r.set("points", PointsF32(t));
  if (float64) r.set("points64", PointsF64(t));
  r.set("states", States(t));
  r.set("gaps", GapsValue(t));
  return r;
}

val LoadedValue(const Session& s, bool float64) {
  val r = TrialValue(*s.current, float64);
  r.set("summary", Summary(*s.current, s.name));
  return r;
}

// A JS object of FillOptions fields → FillOptions, each key through gapfill::SetOption so that names, parsing
// and messages are core's. Values cross as their JS String() text: 6 → "6", true → "true", 0.1 → "0.1" (the
// shortest text that reads back to the same double), ["a","b"] → "a,b"; undefined means "not given".
gapfill::FillOptions OptionsFrom(const val& js) {
  gapfill::FillOptions options;
  if (js.isUndefined() || js.isNull()) return options;
  if (js.typeOf().as<std::string>() != "object")
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "options must be an object of option fields");
  const val keys = val::global("Object").call<val>("keys", js);
  const std::size_t n = keys["length"].as<std::size_t>();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string key = keys[i].as<std::string>();
    const val v = js[key];
    if (v.isUndefined()) continue;
    gapfill::SetOption(options, key, val::global("String")(v).as<std::string>());
  }
  return options;
}

val ReportValue(const gapfill::FillReport& report, const Trial& t) {
  val r = val::object();
  r.set("method", report.method);
  val gaps = val::array();
  for (std::size_t i = 0; i < report.gaps.size(); ++i) {
    const auto& g = report.gaps[i];
    val o = val::object();
    o.set("marker", g.gap.marker);
    o.set("label", t.labels[g.gap.marker]);
    o.set("first", g.gap.first);
    o.set("last", g.gap.last);
    o.set("method", g.method);
    o.set("status", std::string(gapfill::GapStatusName(g.status)));
    o.set("filledSamples", g.filled_samples);
    o.set("reason", g.reason);
    o.set("estimatedErrorMm", FiniteOrNull(g.estimated_error_mm));
    gaps.set(i, o);
  }
  r.set("gaps", gaps);
  r.set("samplesMissing", report.samples_missing);
  r.set("samplesFilled", report.samples_filled);
  r.set("cancelled", report.cancelled);
  r.set("seconds", report.seconds);
  r.set("notes", StringArray(report.notes));
  return r;
}

// A JS function (fraction, stage) → progress; returning exactly `false` asks the fill to stop. The callback must
// not throw: a JS exception unwinds through C++ frames without running their destructors.
gapfill::ProgressFn ProgressFrom(const val& fn) {
  if (fn.isUndefined() || fn.isNull()) return {};
  return [fn](double fraction, std::string_view stage) { return !fn(fraction, std::string(stage)).isFalse(); };
}

gapfill::FileFormat OutputFormat(const std::string& name, const Trial& t) {
  if (name == "c3d") return gapfill::FileFormat::kC3d;
  if (name == "csv") return *gapfill::OutputFormatFor("out.csv", t);  // keeps the Nexus layout for a Nexus CSV
  if (name == "tsv" || name == "qualisys-tsv") return gapfill::FileFormat::kQualisysTsv;
  if (name == "trc") return gapfill::FileFormat::kTrc;
  if (name == "nexus-csv") return gapfill::FileFormat::kNexusCsv;
  if (name == "plain-csv") return gapfill::FileFormat::kPlainCsv;
  throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                       "unknown output format '" + name + "' (use c3d, csv, tsv or trc)");
}

// ---- the bound functions ---------------------------------------------------------------------------------------

std::string Version() { return GAPFILL_VERSION; }

val MethodsValue() {
  val a = val::array();
  const auto& methods = gapfill::Methods();
  for (std::size_t i = 0; i < methods.size(); ++i) {
    val m = val::object();
    m.set("name", methods[i].name);
    m.set("description", methods[i].description);
    m.set("fillsEdges", methods[i].fills_edges);
    a.set(i, m);
  }
  return a;
}

// The option table; `default` is typed (number, boolean or string), `defaultText` is the table's own text.
val OptionsValue() {
  val a = val::array();
  const auto& table = gapfill::OptionTable();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& o = table[i];
    val v = val::object();
    v.set("name", o.name);
    v.set("type", o.type);
    v.set("methods", o.methods);
    v.set("description", o.description);
    if (o.type == "bool") v.set("default", o.default_value == "true");
    else if (o.type == "string") v.set("default", o.default_value);
    else v.set("default", std::stod(o.default_value));
    v.set("defaultText", o.default_value);
    a.set(i, v);
  }
  return a;
}

// bytes: a Uint8Array of the whole file. → {summary, points, states, gaps[, points64]} or {error}.
// On failure the previously loaded trial stays loaded.
val Load(const val& bytes, const std::string& name, bool float64) {
  return Guard([&] {
    const auto data = emscripten::convertJSArrayToNumberVector<std::uint8_t>(bytes);
    Trial t = gapfill::ReadTrial(data);
    Session& s = TheSession();
    s.loaded = std::make_shared<const Trial>(std::move(t));
    s.base = s.loaded;
    s.split.reset();
    s.split_trial.reset();
    s.current = s.loaded;
    s.name = name;
    s.mask.reset();
    return LoadedValue(s, float64);
  });
}

val FindGapsValue() {
  return Guard([&] {
    const Session& s = TheSession();
    if (!s.current) NothingLoaded();
    val r = val::object();
    r.set("gaps", GapsValue(*s.current));
    return r;
  });
}

// Fills `base` (or, with fromCurrent, the latest result) with `options`. → {points, states, gaps (still
// missing), report[, points64]} or {error}. A cancelled fill keeps the previous result.
val FillTrial(const val& options, bool from_current, const val& progress, bool float64) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);  // option errors first: they need no trial
    Session& s = TheSession();
    if (!s.current) NothingLoaded();
    gapfill::FillResult result = gapfill::Fill(from_current ? *s.current : *s.base, o, ProgressFrom(progress));
    if (!result.report.cancelled) s.current = std::make_shared<const Trial>(std::move(result.trial));
    val r = TrialValue(*s.current, float64);
    r.set("report", ReportValue(result.report, *s.current));
    return r;
  });
}

// Back to the trial as loaded (drops fills and knock-outs). → the same as load().
val Undo(bool float64) {
  return Guard([&] {
    Session& s = TheSession();
    if (!s.loaded) NothingLoaded();
    s.base = s.loaded;
    s.split.reset();
    s.split_trial.reset();
    s.current = s.loaded;
    s.mask.reset();
    return LoadedValue(s, float64);
  });
}

// The latest result as `format` ("c3d", "csv", "tsv", "trc"; also "nexus-csv", "plain-csv", "qualisys-tsv").
// → {format (FormatName), bytes: Uint8Array, name (as loaded), filledSamples} or {error}.
val Write(const std::string& format) {
  return Guard([&] {
    const Session& s = TheSession();
    if (!s.current) NothingLoaded();
    const gapfill::FileFormat f = OutputFormat(format, *s.current);
    const std::vector<std::uint8_t> bytes = gapfill::WriteTrial(*s.current, f);
    val r = val::object();
    r.set("format", std::string(gapfill::FormatName(f)));
    r.set("bytes", CopyToJs("Uint8Array", bytes.data(), bytes.size()));
    r.set("name", s.name);
    r.set("filledSamples", static_cast<std::size_t>(std::count(s.current->state.begin(), s.current->state.end(),
                                                               gapfill::SampleState::kFilled)));
    return r;
  });
}

std::size_t SizeField(const val& spec, const char* key, std::size_t fallback) {
  const val v = spec[key];
  if (v.isUndefined()) return fallback;
  const double d = val::global("Number")(v).as<double>();
  if (!(d >= 0 && d == std::floor(d) && d < 1e15))
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                         std::string(key) + " = " + val::global("String")(v).as<std::string>() +
                             ": must be a non-negative integer");
  return static_cast<std::size_t>(d);
}

gapfill::GapPlacement PlacementFrom(const val& spec) {
  const val v = spec["where"];
  if (v.isUndefined()) return gapfill::GapPlacement::kMiddle;
  const std::string w = val::global("String")(v).as<std::string>();
  if (w == "middle") return gapfill::GapPlacement::kMiddle;
  if (w == "edge") return gapfill::GapPlacement::kEdge;
  throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "where = " + w + ": must be 'middle' or 'edge'");
}

gapfill::KnockoutSpec KnockoutSpecFrom(const val& spec, std::size_t length, std::size_t markers, std::uint64_t seed) {
  gapfill::KnockoutSpec k;
  k.length = length;
  k.markers = markers;
  k.placement = PlacementFrom(spec);
  k.seed = seed;
  return k;
}

std::vector<std::size_t> SizeList(const val& spec, const char* key, std::size_t fallback) {
  const val v = spec[key];
  if (v.isUndefined()) return {fallback};
  if (!val::global("Array").call<bool>("isArray", v)) return {SizeField(spec, key, fallback)};
  std::vector<std::size_t> out;
  const std::size_t n = v["length"].as<std::size_t>();
  val one = val::object();
  for (std::size_t i = 0; i < n; ++i) {
    one.set(key, v[i]);
    out.push_back(SizeField(one, key, fallback));
  }
  if (out.empty())
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, std::string(key) + ": the list is empty");
  return out;
}

val MetricsValue(const gapfill::Metrics& m) {
  val r = val::object();
  r.set("rmsePoseMm", m.rmse_pose_mm);
  r.set("rmseMarkerMm", m.rmse_marker_mm);
  r.set("maxErrorMm", m.max_error_mm);
  r.set("samples", m.samples);
  r.set("unfilledSamples", m.unfilled_samples);
  return r;
}

// Removes samples from the loaded trial as spec says ({length, markers, where, seed}); fills then start from the
// result and metrics() compares with the loaded trial. → {points, states, gaps, mask: Uint8Array, markers}.
val KnockoutTrial(const val& spec, bool float64) {
  return Guard([&] {
    Session& s = TheSession();
    if (!s.loaded) NothingLoaded();
    Trial t = *s.loaded;
    const gapfill::KnockoutSpec k = KnockoutSpecFrom(spec, SizeField(spec, "length", 60), SizeField(spec, "markers", 1),
                                                     SizeField(spec, "seed", 1));
    gapfill::KnockoutMask mask = gapfill::Knockout(t, k);
    s.base = std::make_shared<const Trial>(std::move(t));
    s.split.reset();
    s.split_trial.reset();
    s.current = s.base;
    val r = TrialValue(*s.current, float64);
    r.set("mask", CopyToJs("Uint8Array", mask.removed.data(), mask.removed.size()));
    val chosen = val::array();
    for (std::size_t i = 0; i < mask.marker_indices.size(); ++i) chosen.set(i, mask.marker_indices[i]);
    r.set("markers", chosen);
    s.mask = std::move(mask);
    return r;
  });
}

// The latest result against the loaded trial over the knocked-out samples. → Metrics fields or {error}.
val MetricsOfCurrent() {
  return Guard([&] {
    const Session& s = TheSession();
    if (!s.loaded) NothingLoaded();
    if (!s.mask)
      throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "no knock-out to evaluate (call knockout first)");
    return MetricsValue(gapfill::Evaluate(*s.loaded, *s.current, *s.mask));
  });
}

double Quantile(std::vector<double> v, double q) {  // linear interpolation between order statistics (R type 7)
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

// The paper's protocol (§4.2, §4.5) on the loaded trial: for every gap length × marker count × combination
// (seed + combination index) knock out, fill with each method (options applied to every method), evaluate.
// spec: {lengths:[frames], markers:[count], where:'middle'|'edge', combos, seed, methods:[names], options:{}}.
// → {rows:[{method, length, markers, combo, rmseMarkerMm, rmsePoseMm, maxErrorMm, unfilled, seconds}],
//    summary:[{method, n, mean, median, sd, iqr, min, max}] of rmseMarkerMm} or {error}.
val EvaluateMethods(const val& spec, const val& progress) {
  return Guard([&] {
    const Session& s = TheSession();
    if (!s.loaded) NothingLoaded();
    const auto lengths = SizeList(spec, "lengths", 60);
    const auto marker_counts = SizeList(spec, "markers", 1);
    const std::size_t combos = SizeField(spec, "combos", 1);
    const std::uint64_t seed = SizeField(spec, "seed", 1);
    std::vector<std::string> methods;
    const val m = spec["methods"];
    if (m.isUndefined()) methods.push_back(gapfill::FillOptions().method);
    else
      for (std::size_t i = 0, n = m["length"].as<std::size_t>(); i < n; ++i)
        methods.push_back(val::global("String")(m[i]).as<std::string>());
    if (combos == 0 || methods.empty())
      throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "evaluate: needs at least one combo and one method");
    std::vector<gapfill::FillOptions> options;
    for (const auto& name : methods) {
      gapfill::FillOptions o = OptionsFrom(spec["options"]);
      gapfill::SetOption(o, "method", name);
      const auto errors = gapfill::ValidateOptions(o);
      if (!errors.empty()) throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, errors.front());
      options.push_back(std::move(o));
    }

    const gapfill::ProgressFn report = ProgressFrom(progress);
    const double runs = static_cast<double>(lengths.size() * marker_counts.size() * combos * methods.size());
    double done = 0, last_post_ms = -1e300;
    std::vector<std::vector<double>> per_method(methods.size());
    val rows = val::array();
    std::size_t row = 0;
    for (std::size_t length : lengths)
      for (std::size_t markers : marker_counts)
        for (std::size_t c = 0; c < combos; ++c) {
          Trial knocked = *s.loaded;
          const gapfill::KnockoutMask mask = gapfill::Knockout(knocked, KnockoutSpecFrom(spec, length, markers, seed + c));
          for (std::size_t i = 0; i < methods.size(); ++i) {
            const std::string stage = methods[i] + ", " + std::to_string(length) + " frames";
            gapfill::ProgressFn sub;  // each Fill() posts its first and last update; pass on one per 50 ms
            if (report)
              sub = [&, stage](double f, std::string_view) {
                const double now = emscripten_get_now();
                if (now - last_post_ms < 50.0) return true;
                last_post_ms = now;
                return report((done + f) / runs, stage);
              };
            gapfill::FillResult result = gapfill::Fill(knocked, options[i], sub);
            if (result.report.cancelled) {
              val r = val::object();
              r.set("cancelled", true);
              return r;
            }
            const gapfill::Metrics metrics = gapfill::Evaluate(*s.loaded, result.trial, mask);
            val o = val::object();
            o.set("method", methods[i]);
            o.set("length", length);
            o.set("markers", markers);
            o.set("combo", c);
            o.set("rmseMarkerMm", metrics.rmse_marker_mm);
            o.set("rmsePoseMm", metrics.rmse_pose_mm);
            o.set("maxErrorMm", metrics.max_error_mm);
            o.set("unfilled", metrics.unfilled_samples);
            o.set("seconds", result.report.seconds);
            rows.set(row++, o);
            per_method[i].push_back(metrics.rmse_marker_mm);
            done += 1;
          }
        }
    val summary = val::array();
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const auto& v = per_method[i];
      double mean = 0, sd = 0;
      for (double x : v) mean += x;
      mean /= v.size();
      for (double x : v) sd += (x - mean) * (x - mean);
      sd = v.size() > 1 ? std::sqrt(sd / (v.size() - 1)) : 0.0;  // sample SD
      val o = val::object();
      o.set("method", methods[i]);
      o.set("n", v.size());
      o.set("mean", mean);
      o.set("median", Quantile(v, 0.5));
      o.set("sd", sd);
      o.set("iqr", Quantile(v, 0.75) - Quantile(v, 0.25));
      o.set("min", *std::min_element(v.begin(), v.end()));
      o.set("max", *std::max_element(v.begin(), v.end()));
      summary.set(i, o);
    }
    val r = val::object();
    r.set("rows", rows);
    r.set("summary", summary);
    return r;
  });
}

// ---- explain (issue 7; /work/explain-protocol.md, wasm/README.md) ----------------------------------------------

val PointValue(const gapfill::Point3& p) {
  val a = val::array();
  for (std::size_t k = 0; k < 3; ++k) a.set(k, p[k]);
  return a;
}

val PointOrNull(const std::optional<gapfill::Point3>& p) { return p ? PointValue(*p) : val::null(); }

val MarkerRef(const Trial& t, std::size_t m) {
  val o = val::object();
  o.set("marker", m);
  o.set("label", t.labels[m]);
  return o;
}

// The key of a principle subset in the reply: '123', '12', ..., '3'.
std::string SubsetKey(int mask) {
  std::string key;
  for (int p = 0; p < 3; ++p)
    if (mask & (1 << p)) key += static_cast<char>('1' + p);
  return key;
}

val ExplainedPassValue(const gapfill::ExplainedPass& p, const Trial& t, int requested) {
  val d = val::object();
  val rec = val::array();
  for (std::size_t k = 0; k < p.reconstruction.size(); ++k) {
    const auto& r = p.reconstruction[k];
    val o = MarkerRef(t, r.marker);
    o.set("position", PointValue(r.position));
    o.set("joint", r.joint);
    o.set("mean", r.mean);
    o.set("sd", r.sd);
    o.set("distance", r.distance);
    o.set("projection", PointValue(r.projection));
    o.set("residualP1", r.residual_p1);
    o.set("residualP3", r.residual_p3);
    rec.set(k, o);
  }
  d.set("reconstruction", rec);
  val set = val::array();
  for (std::size_t k = 0; k < p.reconstruction_set.size(); ++k) set.set(k, MarkerRef(t, p.reconstruction_set[k]));
  d.set("reconstructionSet", set);
  d.set("condition2", p.condition2);
  if (p.donor) {
    val h = MarkerRef(t, p.donor->marker);
    h.set("velocity", PointValue(p.donor->velocity));
    h.set("ratioMean", p.donor->ratio_mean);
    h.set("ratioSd", p.donor->ratio_sd);
    h.set("predicted", PointValue(p.donor->predicted));
    h.set("scale", p.donor->scale);
    h.set("residualP2", PointValue(p.donor->residual_p2));
    d.set("donor", h);
  } else {
    d.set("donor", val::null());
  }
  d.set("ukf", PointValue(p.ukf));
  val iterates = val::array();
  for (std::size_t k = 0; k < p.iterates.size(); ++k) iterates.set(k, PointValue(p.iterates[k]));
  d.set("iterates", iterates);
  d.set("estimate", PointValue(p.estimate));
  val joint = val::array();
  for (std::size_t k = 0; k < p.joint.size(); ++k) joint.set(k, MarkerRef(t, p.joint[k]));
  d.set("joint", joint);
  val cost = val::object();
  cost.set("initial", p.initial_cost);
  cost.set("final", p.final_cost);
  d.set("cost", cost);
  d.set("kalmanOnly", p.kalman_only);
  d.set("secondStart", p.second_start_tried ? val(p.second_start_won ? "won" : "tried") : val::null());
  val subsets = val::object();
  for (int mask = 7; mask >= 1; --mask) subsets.set(SubsetKey(mask), PointOrNull(p.subsets[mask]));
  d.set("subsets", subsets);
  d.set("resolved", PointOrNull(p.subsets[requested]));
  return d;
}

gapfill::Principles PrinciplesFrom(const val& js) {
  gapfill::Principles p;
  if (js.isUndefined() || js.isNull()) return p;
  if (js.typeOf().as<std::string>() != "object")
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "principles must be an object {p1, p2, p3}");
  for (const char* key : {"p1", "p2", "p3"}) {
    const val v = js[key];
    if (v.isUndefined()) continue;
    if (v.typeOf().as<std::string>() != "boolean")
      throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                           std::string("principles.") + key + " = " + val::global("String")(v).as<std::string>() +
                               ": must be true or false");
    (key[1] == '1' ? p.p1 : key[1] == '2' ? p.p2 : p.p3) = v.as<bool>();
  }
  if (p.Mask() == 0)
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "principles: at least one of p1, p2, p3 must be on");
  return p;
}

// Explains the fill of the trial as loaded (or as knocked out: then with the removed sample as truth) at one
// missing sample. → the `explained` reply's fields (/work/explain-protocol.md) or {error}.
val ExplainSample(const val& marker, const val& frame, const val& options, const val& principles) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    const gapfill::Principles wanted = PrinciplesFrom(principles);
    const Session& s = TheSession();
    if (!s.base) NothingLoaded();
    const Trial& t = *s.base;
    val spec = val::object();
    spec.set("marker", marker);
    spec.set("frame", frame);
    for (const char* key : {"marker", "frame"})
      if (spec[key].isUndefined() || spec[key].isNull())
        throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, std::string("explain: ") + key + " is required");
    const std::size_t m = SizeField(spec, "marker", t.markers()), f = SizeField(spec, "frame", t.frames);
    std::optional<gapfill::Point3> truth;
    if (s.mask && m < t.markers() && f < t.frames && s.mask->removed[t.sample(f, m)]) {
      const double* p = s.loaded->at(f, m);
      truth = gapfill::Point3{p[0], p[1], p[2]};
    }
    const gapfill::Explanation e = gapfill::Explain(t, m, f, o, nullptr, truth);
    val r = val::object();
    r.set("marker", e.marker);
    r.set("label", t.labels[e.marker]);
    r.set("frame", e.frame);
    val gap = val::object();
    gap.set("first", e.gap.first);
    gap.set("last", e.gap.last);
    r.set("gap", gap);
    r.set("truth", PointOrNull(e.truth));
    val aux = val::array();
    for (std::size_t k = 0; k < e.auxiliary.size(); ++k) {
      val a = MarkerRef(t, e.auxiliary[k].marker);
      a.set("mean", e.auxiliary[k].mean);
      a.set("sd", e.auxiliary[k].sd);
      aux.set(k, a);
    }
    r.set("auxiliary", aux);
    r.set("forward", e.forward ? ExplainedPassValue(*e.forward, t, wanted.Mask()) : val::null());
    r.set("backward", e.backward ? ExplainedPassValue(*e.backward, t, wanted.Mask()) : val::null());
    val fusion = val::object(), frames = val::array(), weights = val::array(), fwd = val::array(),
        bwd = val::array(), fused = val::array();
    for (std::size_t k = 0; k < e.fusion.frames.size(); ++k) {
      frames.set(k, e.fusion.frames[k]);
      weights.set(k, e.fusion.weight_backward[k]);
      fwd.set(k, PointOrNull(e.fusion.forward[k]));
      bwd.set(k, PointOrNull(e.fusion.backward[k]));
      fused.set(k, PointOrNull(e.fusion.fused[k]));
    }
    fusion.set("frames", frames);
    fusion.set("weightBackward", weights);
    fusion.set("forward", fwd);
    fusion.set("backward", bwd);
    fusion.set("fused", fused);
    r.set("fusion", fusion);
    r.set("estimate", PointValue(e.estimate));
    r.set("errorMm", e.error_mm ? val(*e.error_mm) : val::null());
    return r;
  });
}

// ---- split fills: gomes2021's passes, and their parts, in two workers (split_fill.h) -------------------------
// Passes and fusion run on `base` (the trial as loaded, or as knocked out), as fill() does by default. A pass
// crosses as {direction, frames, markers, fingerprint (16 hex digits: a JS number cannot hold 64 bits),
// covers: Uint32Array (the markers whose estimates these are), samples: Uint32Array (f · markers + m, ascending),
// xyz: Float64Array (3 per sample), cancelled, seconds, problems, iterations (the frame problems it solved and
// their solver iterations)}.

gapfill::PassDirection DirectionFrom(const std::string& name, const std::string& where) {
  if (name == "forward") return gapfill::PassDirection::kForward;
  if (name == "backward") return gapfill::PassDirection::kBackward;
  throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                       where + "direction = " + name + ": must be 'forward' or 'backward'");
}

// The split fill of `base` with these options: the one prepared last when it was prepared for them, else a new
// one (which replaces it).
const gapfill::SplitFill& PreparedSplit(Session& s, const gapfill::FillOptions& o) {
  if (!s.base) NothingLoaded();
  if (!s.split || s.split_trial != s.base || !s.split->PreparedFor(*s.base, o, nullptr)) {
    s.split.reset();
    s.split_trial.reset();
    auto split = std::make_unique<gapfill::SplitFill>(*s.base, o);
    s.split_trial = s.base;
    s.split = std::move(split);
  }
  return *s.split;
}

// → {forward, backward, parts: [{markers: [marker index, …], samples}]}: which passes fill(options) would run
// on `base`, and the parts each pass can be run in (samples: their gap samples, a measure of their work). Plans
// the split fill (A_i), which this worker then reuses for fillPass with the same options.
val PassesNeeded(const val& options) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    const gapfill::SplitFill& split = PreparedSplit(TheSession(), o);
    val r = val::object();
    r.set("forward", split.passes().forward);
    r.set("backward", split.passes().backward);
    val parts = val::array();
    for (std::size_t k = 0; k < split.parts().size(); ++k) {
      const gapfill::SplitPart& p = split.parts()[k];
      val part = val::object();
      val markers = val::array();
      for (std::size_t i = 0; i < p.markers.size(); ++i) markers.set(i, p.markers[i]);
      part.set("markers", markers);
      part.set("samples", p.gap_samples);
      parts.set(k, part);
    }
    r.set("parts", parts);
    return r;
  });
}

// The part indices of a fillPass request: null or undefined for all of them, else an array of indices.
std::vector<std::size_t> PartsFrom(const val& parts, std::size_t count) {
  std::vector<std::size_t> out;
  if (parts.isNull() || parts.isUndefined()) {
    for (std::size_t k = 0; k < count; ++k) out.push_back(k);
    return out;
  }
  if (!val::global("Array").call<bool>("isArray", parts))
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, "parts must be an array of part indices or null");
  const std::size_t n = parts["length"].as<std::size_t>();
  for (std::size_t i = 0; i < n; ++i) {
    const val v = parts[i];
    const double d = v.typeOf().as<std::string>() == "number" ? v.as<double>() : -1.0;
    if (!(d >= 0.0) || d != std::floor(d) || d > 1e9)
      throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                           "parts[" + std::to_string(i) + "] = " + val::global("String")(v).as<std::string>() +
                               ": must be a part index (0, 1, …)");
    out.push_back(static_cast<std::size_t>(d));
  }
  return out;
}

// Runs one pass on `base` over the parts listed (null: every part, the whole pass). → the pass as above, or
// {error}. The held trials are unchanged.
val FillPass(const val& options, const std::string& direction, const val& parts, const val& progress) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    const gapfill::PassDirection d = DirectionFrom(direction, "");
    const gapfill::SplitFill& split = PreparedSplit(TheSession(), o);
    const gapfill::PassEstimates p = split.Run(d, PartsFrom(parts, split.parts().size()), ProgressFrom(progress));
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(p.fingerprint));
    val r = val::object();
    r.set("direction", std::string(gapfill::PassDirectionName(p.direction)));
    r.set("frames", p.frames);
    r.set("markers", p.markers);
    r.set("fingerprint", std::string(hex));
    r.set("covers", CopyToJs("Uint32Array", p.covers.data(), p.covers.size()));
    r.set("samples", CopyToJs("Uint32Array", p.samples.data(), p.samples.size()));
    r.set("xyz", CopyToJs("Float64Array", p.xyz.data(), p.xyz.size()));
    r.set("cancelled", p.cancelled);
    r.set("seconds", p.seconds);
    r.set("problems", p.problems);
    r.set("iterations", p.iterations);
    return r;
  });
}

// A pass from JS (as FillPass returns it) back into core's form; `which` names it in messages ("forward",
// "passes[2]").
gapfill::PassEstimates PassFrom(const val& js, const std::string& which) {
  const std::string where = "fuse: " + which + ".";
  auto fail = [&](const std::string& what) {
    throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, where + what);
  };
  if (js.typeOf().as<std::string>() != "object") fail(" must be a pass (the reply of fillPass) or null");
  gapfill::PassEstimates p;
  p.direction = DirectionFrom(val::global("String")(js["direction"]).as<std::string>(), where);
  p.frames = SizeField(js, "frames", 0);
  p.markers = SizeField(js, "markers", 0);
  const std::string hex = val::global("String")(js["fingerprint"]).as<std::string>();
  if (hex.size() != 16 || hex.find_first_not_of("0123456789abcdef") != std::string::npos)
    fail("fingerprint = " + hex + ": must be 16 hexadecimal digits");
  p.fingerprint = std::strtoull(hex.c_str(), nullptr, 16);
  for (const char* key : {"covers", "samples"})
    if (!js[key].instanceof(val::global("Uint32Array"))) fail(std::string(key) + " must be a Uint32Array");
  if (!js["xyz"].instanceof(val::global("Float64Array"))) fail("xyz must be a Float64Array");
  p.covers = emscripten::convertJSArrayToNumberVector<std::uint32_t>(js["covers"]);
  p.samples = emscripten::convertJSArrayToNumberVector<std::uint32_t>(js["samples"]);
  p.xyz = emscripten::convertJSArrayToNumberVector<double>(js["xyz"]);
  p.cancelled = js["cancelled"].isTrue();
  return p;
}

// Fuses passes into the fill of `base`. `passes`: an array of passes (the replies of fillPass, any number per
// direction, nulls skipped), or {forward, backward} (one whole pass each, either null when not needed). → what
// fill() returns, and the worker then holds the result, as after fill().
val FusePasses(const val& options, const val& passes, const val& progress, bool float64) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    Session& s = TheSession();
    if (!s.base) NothingLoaded();
    const auto given = [](const val& v) { return !v.isNull() && !v.isUndefined(); };
    std::vector<gapfill::PassEstimates> list;
    gapfill::FillResult result;
    if (val::global("Array").call<bool>("isArray", passes)) {
      const std::size_t n = passes["length"].as<std::size_t>();
      for (std::size_t i = 0; i < n; ++i)
        if (given(passes[i])) list.push_back(PassFrom(passes[i], "passes[" + std::to_string(i) + "]"));
      std::vector<const gapfill::PassEstimates*> pointers;
      for (const auto& p : list) pointers.push_back(&p);
      result = gapfill::FuseFillPasses(*s.base, o, pointers, ProgressFrom(progress));
    } else {
      if (passes.typeOf().as<std::string>() != "object")
        throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                             "fuse: passes must be an array of passes or {forward, backward}");
      std::optional<gapfill::PassEstimates> f, b;
      if (given(passes["forward"])) f = PassFrom(passes["forward"], "forward");
      if (given(passes["backward"])) b = PassFrom(passes["backward"], "backward");
      result = gapfill::FuseFillPasses(*s.base, o, f ? &*f : nullptr, b ? &*b : nullptr, ProgressFrom(progress));
    }
    if (!result.report.cancelled) s.current = std::make_shared<const Trial>(std::move(result.trial));
    val r = TrialValue(*s.current, float64);
    r.set("report", ReportValue(result.report, *s.current));
    return r;
  });
}

}  // namespace

EMSCRIPTEN_BINDINGS(gapfill_core) {
  using emscripten::function;
  function("version", &Version);
  function("methods", &MethodsValue);
  function("options", &OptionsValue);
  function("load", &Load);
  function("findGaps", &FindGapsValue);
  function("fill", &FillTrial);
  function("undo", &Undo);
  function("write", &Write);
  function("knockout", &KnockoutTrial);
  function("metrics", &MetricsOfCurrent);
  function("evaluate", &EvaluateMethods);
  function("explain", &ExplainSample);
  function("passesNeeded", &PassesNeeded);  // split fills (two workers): see wasm/README.md
  function("fillPass", &FillPass);
  function("fuse", &FusePasses);
  emscripten::constant("hasEvaluation", true);  // knockout, metrics and evaluate are always built
}
