// Core values ↔ JS values for the Embind boundary (bindings.cc). Arrays out are fresh JS typed arrays (one bulk
// copy from the heap), so they stay valid when the heap grows and can be transferred to the page. Layouts follow
// trial.h: points are frames × markers × 3 in the trial's units, index ((f * markers) + m) * 3 + axis, NaN for
// missing samples; states are frames × markers (0 measured, 1 missing, 2 filled). Conversions from JS throw
// gapfill::Error(kInvalidOptions) naming the field and the rule; Guard turns every exception into data.
#pragma once

#include <emscripten/val.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "gapfill/bones.h"
#include "gapfill/error.h"
#include "gapfill/evaluation.h"
#include "gapfill/explain.h"
#include "gapfill/fill.h"
#include "gapfill/knockout.h"
#include "gapfill/metrics.h"
#include "gapfill/split_fill.h"
#include "gapfill/trial.h"

namespace gapfill::wasm {

using emscripten::val;

// {error: {kind, message}}: the message is exactly what the CLI prints after "gapfill: FILE: ".
val ErrorValue(std::string_view kind, const std::string& message);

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

template <class T>
val CopyToJs(const char* constructor, const T* data, std::size_t n) {
  val array = val::global(constructor).new_(n);
  if (n) array.call<void>("set", val(emscripten::typed_memory_view(n, data)));
  return array;
}

// [object_of(x) for x in list]: a JS array of one value per element.
template <class List, class Fn>
val ArrayOf(const List& list, Fn&& object_of) {
  val a = val::array();
  for (std::size_t i = 0; i < list.size(); ++i) a.set(i, object_of(list[i]));
  return a;
}

// ---- out ------------------------------------------------------------------------------------------------------
val TrialValue(const Trial& t, bool float64);  // {points, states, gaps[, points64]}
val SummaryValue(const Trial& t, const std::string& name);
// {bones: Uint32Array (a, b per link), lengths, tolerances: Float32Array (trial units), unlinked: [marker],
//  components, upAxis: 'x'|'y'|'z', low: [x, y, z], high: [x, y, z] (the capture volume, trial units)}
val BodyValue(const Body& body);
val ReportValue(const FillReport& report, const Trial& t);
val MethodsValue();        // [{name, description, fillsEdges}]
val OptionsValue();        // [{name, type, methods, description, default (typed), defaultText}]
val ExportFormatsValue();  // [{name, extension, label}]
val MetricsValue(const Metrics& m);
val ExplanationValue(const Explanation& e, const Trial& t, int requested_principles);
val SplitPlanValue(const SplitFill& split);  // {forward, backward, parts: [{markers, samples}]}
val PassValue(const PassEstimates& p);
// {rows, summary (Summarise of rmseMarkerMm per method), notes}
val ProtocolValue(const ProtocolResult& result, const ProtocolOptions& options);       // fingerprint as 16 hex digits: a JS number cannot hold 64 bits

// ---- in -------------------------------------------------------------------------------------------------------
FillOptions OptionsFrom(const val& js);   // each field through SetOption, as its JS String() text
ProgressFn ProgressFrom(const val& fn);   // returning exactly false cancels; the callback must not throw
std::size_t SizeField(const val& spec, const char* key, std::size_t fallback);
std::vector<std::size_t> SizeList(const val& spec, const char* key, std::size_t fallback);
KnockoutSpec KnockoutSpecFrom(const val& spec, std::size_t length, std::size_t markers, std::uint64_t seed);
Principles PrinciplesFrom(const val& js);
PassDirection DirectionFrom(const std::string& name, const std::string& where);
std::vector<std::size_t> PartsFrom(const val& parts, std::size_t count);
PassEstimates PassFrom(const val& js, const std::string& which);
// {lengths, markers, where, combos, seed, methods}: each list a number or an array; methods default to the
// default method. Refused as ValidateProtocolOptions refuses.
ProtocolOptions ProtocolOptionsFrom(const val& spec);

}  // namespace gapfill::wasm
