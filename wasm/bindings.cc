// The WASM boundary: registration, and for each request one call into the worker's session (session.h) between
// conversions (conversions.h). No C++ object handle leaves this file: the session is function-local static, one
// per module instance (one per worker). Every gapfill::Error comes back as data, {error: {kind, message}}, never
// as a thrown number or an abort.
#include <emscripten/bind.h>
#include <emscripten/emscripten.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "conversions.h"
#include "gapfill/fill.h"
#include "gapfill/session.h"

namespace {

using emscripten::val;
using namespace gapfill::wasm;

gapfill::Session& TheSession() {
  static gapfill::Session session;
  return session;
}

val LoadedValue(const gapfill::Session& s, bool float64) {
  val r = TrialValue(s.current(), float64);
  r.set("summary", SummaryValue(s.current(), s.name()));
  r.set("body", BodyValue(s.body()));
  return r;
}

// What a fill or a fusion answers: the trial held now, and the report.
val FilledValue(const gapfill::Session& s, const gapfill::FillReport& report, bool float64) {
  val r = TrialValue(s.current(), float64);
  r.set("report", ReportValue(report, s.current()));
  return r;
}

std::string Version() { return GAPFILL_VERSION; }

// bytes: a Uint8Array of the whole file. On failure the previously loaded trial stays loaded.
val Load(const val& bytes, const std::string& name, bool float64) {
  return Guard([&] {
    const auto data = emscripten::convertJSArrayToNumberVector<std::uint8_t>(bytes);
    TheSession().Load(data, name);
    return LoadedValue(TheSession(), float64);
  });
}

val FindGapsValue() {
  return Guard([&] {
    val r = val::object();
    r.set("gaps", TrialValue(TheSession().current(), false)["gaps"]);
    return r;
  });
}

val FillTrial(const val& options, bool from_current, const val& progress, bool float64) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);  // option errors first: they need no trial
    const gapfill::FillReport report = TheSession().Fill(o, from_current, ProgressFrom(progress));
    return FilledValue(TheSession(), report, float64);
  });
}

val Undo(bool float64) {
  return Guard([&] {
    TheSession().Undo();
    return LoadedValue(TheSession(), float64);
  });
}

// → {format (core's FormatName of what was written), bytes, suggestedName, filledSamples}.
val Write(const std::string& format) {
  return Guard([&] {
    const gapfill::Session::Written w = TheSession().Write(format);
    val r = val::object();
    r.set("format", std::string(gapfill::FormatName(w.format)));
    r.set("bytes", CopyToJs("Uint8Array", w.bytes.data(), w.bytes.size()));
    r.set("suggestedName", w.suggested_name);
    r.set("filledSamples", w.filled_samples);
    return r;
  });
}

val KnockoutTrial(const val& spec, bool float64) {
  return Guard([&] {
    TheSession().loaded();  // "no trial is loaded" before the spec's own errors
    const gapfill::KnockoutSpec k = KnockoutSpecFrom(spec, SizeField(spec, "length", 60),
                                                     SizeField(spec, "markers", 1), SizeField(spec, "seed", 1));
    const gapfill::KnockoutMask& mask = TheSession().Knockout(k);
    val r = TrialValue(TheSession().current(), float64);
    r.set("mask", CopyToJs("Uint8Array", mask.removed.data(), mask.removed.size()));
    val chosen = val::array();
    for (std::size_t i = 0; i < mask.marker_indices.size(); ++i) chosen.set(i, mask.marker_indices[i]);
    r.set("markers", chosen);
    return r;
  });
}

val MetricsOfCurrent() {
  return Guard([&] { return MetricsValue(TheSession().Measure()); });
}

// The paper's protocol (§4.2, §4.5) on the trial as loaded, as `gapfill bench` runs it (core's RunProtocol; the
// knockouts are seeded by the trial's name, so the same file gives the same table).
// spec: {lengths:[frames], markers:[count], where:'middle'|'edge', combos, seed, methods:[names]}.
// → {rows:[{method, length, markers, combo, rmseMarkerMm, rmsePoseMm, maxErrorMm, unfilled, seconds}],
//    summary:[{method, n, mean, median, sd, iqr, min, max}] of rmseMarkerMm, notes} or {cancelled} or {error}.
val EvaluateMethods(const val& spec, const val& progress) {
  return Guard([&] {
    TheSession().loaded();  // "no trial is loaded" before the spec's own errors
    const gapfill::ProtocolOptions options = ProtocolOptionsFrom(spec);
    gapfill::Progress reporter(ProgressFrom(progress));
    const gapfill::ProtocolResult result = TheSession().Evaluate(options, reporter);
    if (result.cancelled) {
      val r = val::object();
      r.set("cancelled", true);
      return r;
    }
    return ProtocolValue(result, options);
  });
}

val ExplainSample(const val& marker, const val& frame, const val& options, const val& principles) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    const gapfill::Principles wanted = PrinciplesFrom(principles);
    const gapfill::Trial& t = TheSession().base();
    val spec = val::object();
    spec.set("marker", marker);
    spec.set("frame", frame);
    for (const char* key : {"marker", "frame"})
      if (spec[key].isUndefined() || spec[key].isNull())
        throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions, std::string("explain: ") + key + " is required");
    const std::size_t m = SizeField(spec, "marker", t.markers()), f = SizeField(spec, "frame", t.frames);
    return ExplanationValue(TheSession().Explain(m, f, o), t, wanted.Mask());
  });
}

// Split fills (two workers): see wasm/README.md. Passes and fusion run on the session's base, as fill() does.
val PassesNeeded(const val& options) {
  return Guard([&] { return SplitPlanValue(TheSession().PreparedSplit(OptionsFrom(options))); });
}

val FillPass(const val& options, const std::string& direction, const val& parts, const val& progress) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    const gapfill::PassDirection d = DirectionFrom(direction, "");
    const gapfill::SplitFill& split = TheSession().PreparedSplit(o);
    return PassValue(split.Run(d, PartsFrom(parts, split.parts().size()), ProgressFrom(progress)));
  });
}

// `passes`: an array of passes (fillPass replies, any number per direction, nulls skipped), or {forward,
// backward} (one whole pass each, either null when not needed).
val FusePasses(const val& options, const val& passes, const val& progress, bool float64) {
  return Guard([&] {
    const gapfill::FillOptions o = OptionsFrom(options);
    gapfill::Session& s = TheSession();
    s.base();  // "no trial is loaded" before the passes' own errors
    const auto given = [](const val& v) { return !v.isNull() && !v.isUndefined(); };
    gapfill::FillReport report;
    if (val::global("Array").call<bool>("isArray", passes)) {
      std::vector<gapfill::PassEstimates> list;
      const std::size_t n = passes["length"].as<std::size_t>();
      for (std::size_t i = 0; i < n; ++i)
        if (given(passes[i])) list.push_back(PassFrom(passes[i], "passes[" + std::to_string(i) + "]"));
      std::vector<const gapfill::PassEstimates*> pointers;
      for (const auto& p : list) pointers.push_back(&p);
      report = s.Fuse(o, pointers, ProgressFrom(progress));
    } else {
      if (passes.typeOf().as<std::string>() != "object")
        throw gapfill::Error(gapfill::ErrorKind::kInvalidOptions,
                             "fuse: passes must be an array of passes or {forward, backward}");
      std::optional<gapfill::PassEstimates> f, b;
      if (given(passes["forward"])) f = PassFrom(passes["forward"], "forward");
      if (given(passes["backward"])) b = PassFrom(passes["backward"], "backward");
      report = s.Fuse(o, f ? &*f : nullptr, b ? &*b : nullptr, ProgressFrom(progress));
    }
    return FilledValue(s, report, float64);
  });
}

}  // namespace

EMSCRIPTEN_BINDINGS(gapfill_core) {
  using emscripten::function;
  function("version", &Version);
  function("methods", &MethodsValue);
  function("options", &OptionsValue);
  function("exportFormats", &ExportFormatsValue);
  function("load", &Load);
  function("findGaps", &FindGapsValue);
  function("fill", &FillTrial);
  function("undo", &Undo);
  function("write", &Write);
  function("knockout", &KnockoutTrial);
  function("metrics", &MetricsOfCurrent);
  function("evaluate", &EvaluateMethods);
  function("explain", &ExplainSample);
  function("passesNeeded", &PassesNeeded);
  function("fillPass", &FillPass);
  function("fuse", &FusePasses);
  emscripten::constant("hasEvaluation", true);  // knockout, metrics and evaluate are always built
}
