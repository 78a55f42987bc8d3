// JSON documents gapfill reads and writes (mask files, the CLI's reports, manifests and benchmark results), built
// and parsed with nlohmann/json (Debian's nlohmann-json3-dev) and printed in one layout.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace gapfill {

// Members keep the order they were added in, so a document reads in the order it was written.
using Json = nlohmann::ordered_json;

// Prints `document` (an object) the way every gapfill JSON file looks: one top-level member per line, indented by
// two spaces; the arrays named in `row_arrays` (tables: gaps, runs, removed samples) one element per line, indented
// by four; everything else on one line with ", " and ": " between items; a newline at the end.
//  - Strings are made valid UTF-8 first (ValidUtf8: bytes that are not become the Latin-1 characters they stand
//    for), so labels and file names from any file can be written.
//  - Numbers: integers as integers; doubles as the shortest text that reads back to the same double (what
//    std::to_chars writes, the same text on every target); NaN and infinities as null, since JSON has neither.
std::string WriteJson(const Json& document, std::initializer_list<std::string_view> row_arrays = {});

// `value` on one line, as WriteJson prints a value inside a line (no newline).
std::string WriteJsonLine(const Json& value);

}  // namespace gapfill
