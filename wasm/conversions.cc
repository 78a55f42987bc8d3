// Conversions between core's values and JS values (Embind's val): the only code of the boundary that knows both
// sides. Layouts and the fields of each reply are documented in wasm/README.md and protocol.js.
#include "conversions.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gapfill/formats.h"
#include "gapfill/gaps.h"

namespace gapfill::wasm {

using gapfill::Trial;

val ErrorValue(std::string_view kind, const std::string& message) {
  val e = val::object();
  e.set("kind", std::string(kind));
  e.set("message", message);
  val r = val::object();
  r.set("error", e);
  return r;
}

val StringArray(const std::vector<std::string>& strings) {
  return ArrayOf(strings, [](const std::string& text) { return val(text); });
}

val FiniteOrNull(double v) { return std::isfinite(v) ? val(v) : val::null(); }

// {name: number, ...} in the order given.
val NumbersValue(std::initializer_list<std::pair<const char*, double>> fields) {
  val o = val::object();
  for (const auto& [name, value] : fields) o.set(name, value);
  return o;
}

val Float32Of(const std::vector<double>& values) {
  const std::vector<float> f(values.begin(), values.end());
  return CopyToJs("Float32Array", f.data(), f.size());
}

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

val SummaryValue(const Trial& t, const std::string& name) {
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
  s.set("writeBack", std::string(gapfill::WriteBackFormat(t.source.format)));  // the export that keeps its format
  return s;
}

val BodyValue(const gapfill::Body& body) {
  std::vector<std::uint32_t> pairs;
  std::vector<double> lengths, tolerances;
  for (const auto& b : body.bones) {
    pairs.push_back(static_cast<std::uint32_t>(b.a));
    pairs.push_back(static_cast<std::uint32_t>(b.b));
    lengths.push_back(b.length);
    tolerances.push_back(b.tolerance);
  }
  val r = val::object();
  r.set("bones", CopyToJs("Uint32Array", pairs.data(), pairs.size()));
  r.set("lengths", Float32Of(lengths));
  r.set("tolerances", Float32Of(tolerances));
  r.set("unlinked", ArrayOf(body.unlinked, [](std::size_t m) { return val(m); }));
  r.set("components", body.components);
  r.set("upAxis", std::string(1, "xyz"[body.up_axis]));
  r.set("low", ArrayOf(body.low, [](double v) { return val(v); }));
  r.set("high", ArrayOf(body.high, [](double v) { return val(v); }));
  return r;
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

// False for undefined or null (not given), true for an object; anything else is refused with `message`.
bool GivenObject(const val& js, const char* message) {
  if (js.isUndefined() || js.isNull()) return false;
  if (js.typeOf().as<std::string>() != "object") throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, message);
  return true;
}

// A JS object of FillOptions fields → FillOptions, each key through gapfill::SetOption so that names, parsing
// and messages are core's. Values cross as their JS String() text: 6 → "6", true → "true", 0.1 → "0.1" (the
// shortest text that reads back to the same double), ["a","b"] → "a,b"; undefined means "not given".
gapfill::FillOptions OptionsFrom(const val& js) {
  gapfill::FillOptions options;
  if (!GivenObject(js, "options must be an object of option fields")) return options;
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
    o.set("left", ArrayOf(g.left, [](const gapfill::LeftStretch& stretch) {  // what stayed missing, and why
      val l = val::object();
      l.set("first", stretch.first);
      l.set("last", stretch.last);
      l.set("reason", stretch.reason);
      return l;
    }));
    o.set("estimatedErrorMm", FiniteOrNull(g.estimated_error_mm));
    // One 1-σ figure in mm per frame of the gap (NaN: no estimate), or null when the method estimates nothing.
    o.set("sigmaMm", g.sigma_mm.empty() ? val::null() : Float32Of(g.sigma_mm));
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

val MethodsValue() {
  return ArrayOf(gapfill::Methods(), [](const gapfill::MethodInfo& info) {
    val m = val::object();
    m.set("name", info.name);
    m.set("description", info.description);
    m.set("fillsEdges", info.fills_edges);
    return m;
  });
}

// The option table; `default` is typed (number, boolean or string), `defaultText` is the table's own text.
val OptionsValue() {
  return ArrayOf(gapfill::OptionTable(), [](const auto& o) {
    val v = val::object();
    v.set("name", o.name);
    v.set("type", o.type);
    v.set("methods", o.methods);
    v.set("description", o.description);
    if (o.type == "bool") v.set("default", o.default_value == "true");
    else if (o.type == "string") v.set("default", o.default_value);
    else v.set("default", std::stod(o.default_value));
    v.set("defaultText", o.default_value);
    return v;
  });
}

// The export formats of formats.h: [{name, extension, label}], in the order a page shows them.
val ExportFormatsValue() {
  return ArrayOf(gapfill::ExportFormats(), [](const gapfill::ExportFormat& format) {
    val f = val::object();
    f.set("name", std::string(format.name));
    f.set("extension", std::string(format.extension));
    f.set("label", std::string(format.label));
    return f;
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

gapfill::ProtocolOptions ProtocolOptionsFrom(const val& spec) {
  gapfill::ProtocolOptions o;
  o.lengths = SizeList(spec, "lengths", 60);
  o.marker_counts = SizeList(spec, "markers", 1);
  o.combinations = SizeField(spec, "combos", 1);
  o.seed = SizeField(spec, "seed", 1);
  o.placement = PlacementFrom(spec);
  const val m = spec["methods"];
  if (m.isUndefined()) o.methods.push_back(gapfill::FillOptions().method);
  else
    for (std::size_t i = 0, n = m["length"].as<std::size_t>(); i < n; ++i)
      o.methods.push_back(val::global("String")(m[i]).as<std::string>());
  const auto errors = gapfill::ValidateProtocolOptions(o);
  if (!errors.empty()) throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, errors.front());
  return o;
}

val ProtocolValue(const gapfill::ProtocolResult& result, const gapfill::ProtocolOptions& options) {
  const val rows = ArrayOf(result.runs, [](const gapfill::ProtocolRun& run) {
    val o = val::object();
    o.set("method", run.method);
    o.set("length", run.length);
    o.set("markers", run.markers);
    o.set("combo", run.combination);
    o.set("rmseMarkerMm", run.metrics.rmse_marker_mm);
    o.set("rmsePoseMm", run.metrics.rmse_pose_mm);
    o.set("maxErrorMm", run.metrics.max_error_mm);
    o.set("unfilled", run.metrics.unfilled_samples);
    o.set("seconds", run.seconds);
    return o;
  });
  const val summary = ArrayOf(options.methods, [&](const std::string& method) {
    std::vector<double> rmse;
    for (const auto& run : result.runs)
      if (run.method == method) rmse.push_back(run.metrics.rmse_marker_mm);
    const gapfill::Summary s = gapfill::Summarise(rmse);
    val o = NumbersValue({{"n", static_cast<double>(s.n)}, {"mean", s.mean}, {"median", s.median}, {"sd", s.sd},
                          {"iqr", s.iqr}, {"min", s.min}, {"max", s.max}});
    o.set("method", method);
    return o;
  });
  val r = val::object();
  r.set("rows", rows);
  r.set("summary", summary);
  r.set("notes", StringArray(result.notes));
  return r;
}

val MetricsValue(const gapfill::Metrics& m) {
  return NumbersValue({{"rmsePoseMm", m.rmse_pose_mm}, {"rmseMarkerMm", m.rmse_marker_mm},
                       {"maxErrorMm", m.max_error_mm}, {"samples", static_cast<double>(m.samples)},
                       {"unfilledSamples", static_cast<double>(m.unfilled_samples)}});
}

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
  if (!GivenObject(js, "principles must be an object {p1, p2, p3}")) return p;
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

val ExplanationValue(const gapfill::Explanation& e, const Trial& t, int requested) {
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
  r.set("forward", e.forward ? ExplainedPassValue(*e.forward, t, requested) : val::null());
  r.set("backward", e.backward ? ExplainedPassValue(*e.backward, t, requested) : val::null());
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
}

gapfill::PassDirection DirectionFrom(const std::string& name, const std::string& where) {
  if (name == "forward") return gapfill::PassDirection::kForward;
  if (name == "backward") return gapfill::PassDirection::kBackward;
  throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                       where + "direction = " + name + ": must be 'forward' or 'backward'");
}

val SplitPlanValue(const gapfill::SplitFill& split) {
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

val PassValue(const gapfill::PassEstimates& p) {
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
  r.set("variance", CopyToJs("Float64Array", p.variance.data(), p.variance.size()));
  r.set("cancelled", p.cancelled);
  r.set("seconds", p.seconds);
  r.set("problems", p.problems);
  r.set("iterations", p.iterations);
  return r;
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
  // The solver's variance per sample (fill.h: each fill's uncertainty); a pass without it fuses without σ.
  const val variance = js["variance"];
  if (!variance.isUndefined() && !variance.isNull()) {
    if (!variance.instanceof(val::global("Float64Array"))) fail("variance must be a Float64Array");
    p.variance = emscripten::convertJSArrayToNumberVector<double>(variance);
  }
  p.cancelled = js["cancelled"].isTrue();
  return p;
}

}  // namespace gapfill::wasm
