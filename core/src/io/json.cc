#include "gapfill/json.h"

#include <algorithm>
#include <cmath>

#include "gapfill/error.h"
#include "io/text_common.h"

namespace gapfill {
namespace {

void AppendLine(std::string& out, const Json& v) {
  switch (v.type()) {
    case Json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [key, item] : v.items()) {
        if (!first) out += ", ";
        first = false;
        out += Json(ValidUtf8(key)).dump();
        out += ": ";
        AppendLine(out, item);
      }
      out += '}';
      return;
    }
    case Json::value_t::array: {
      out += '[';
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) out += ", ";
        AppendLine(out, v[i]);
      }
      out += ']';
      return;
    }
    case Json::value_t::string:
      out += Json(ValidUtf8(v.get_ref<const std::string&>())).dump();
      return;
    case Json::value_t::number_float: {
      const double d = v.get<double>();
      out += std::isfinite(d) ? text::FormatNumber(d) : "null";
      return;
    }
    default:
      out += v.dump();  // null, booleans, integers
      return;
  }
}

}  // namespace

std::string WriteJsonLine(const Json& value) {
  std::string out;
  AppendLine(out, value);
  return out;
}

std::string WriteJson(const Json& document, std::initializer_list<std::string_view> row_arrays) {
  if (!document.is_object()) return WriteJsonLine(document) + "\n";
  std::string out = "{";
  bool first = true;
  for (const auto& [key, value] : document.items()) {
    out += first ? "\n  " : ",\n  ";
    first = false;
    out += Json(ValidUtf8(key)).dump();
    out += ": ";
    const bool rows = std::find(row_arrays.begin(), row_arrays.end(), key) != row_arrays.end();
    if (!rows || !value.is_array() || value.empty()) {
      AppendLine(out, value);
      continue;
    }
    out += '[';
    for (std::size_t i = 0; i < value.size(); ++i) {
      out += i ? ",\n    " : "\n    ";
      AppendLine(out, value[i]);
    }
    out += "\n  ]";
  }
  return out + (first ? "}\n" : "\n}\n");
}

}  // namespace gapfill
