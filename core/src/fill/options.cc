// FillOptions: the table that documents every field, text conversion for the CLI and the page, validation.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <variant>

#include "gapfill/error.h"
#include "gapfill/fill.h"

namespace gapfill {
namespace {

using Member = std::variant<int FillOptions::*, double FillOptions::*, bool FillOptions::*,
                            std::string FillOptions::*, unsigned FillOptions::*>;

struct Field {
  OptionInfo info;
  Member member;
};

std::string FormatDouble(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string ToText(const FillOptions& o, const Member& m) {
  return std::visit(
      [&](auto ptr) -> std::string {
        using T = std::decay_t<decltype(o.*ptr)>;
        if constexpr (std::is_same_v<T, std::string>) return o.*ptr;
        else if constexpr (std::is_same_v<T, bool>) return (o.*ptr) ? "true" : "false";
        else if constexpr (std::is_same_v<T, double>) return FormatDouble(o.*ptr);
        else return std::to_string(o.*ptr);
      },
      m);
}

std::string TypeName(const Member& m) {
  switch (m.index()) {
    case 0: return "int";
    case 1: return "double";
    case 2: return "bool";
    case 3: return "string";
    default: return "unsigned";
  }
}

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = [] {
    std::vector<Field> f;
    const FillOptions d;
    auto add = [&](std::string name, std::string methods, std::string description, Member m) {
      f.push_back({{name, TypeName(m), std::move(methods), std::move(description), ToText(d, m)}, m});
    };
    add("method", "all", "fill method: gomes2021 (default), gomes2021_rigid, linear, spline, pattern, rigid, pca, auto",
        &FillOptions::method);
    add("max_auxiliary_markers", "gomes2021", "a_thr (§3.1.1): at most this many auxiliary markers per marker",
        &FillOptions::max_auxiliary_markers);
    add("auxiliary_distance_sd_mm", "gomes2021",
        "d_thr (§3.1.1): a marker is auxiliary when the SD of its distance is below this, in mm",
        &FillOptions::auxiliary_distance_sd_mm);
    add("ukf_alpha", "gomes2021", "α (§3.1.2): spread of the UKF sigma points", &FillOptions::ukf_alpha);
    add("ukf_beta", "gomes2021", "β (§3.1.2): prior knowledge of the distribution (2 for Gaussian)",
        &FillOptions::ukf_beta);
    add("ukf_kappa", "gomes2021", "κ (§3.1.2): secondary sigma-point scaling", &FillOptions::ukf_kappa);
    add("measurement_error_mm", "gomes2021", "ε (Eq. 4): measurement noise of the mocap system, in mm",
        &FillOptions::measurement_error_mm);
    add("bidirectional", "gomes2021",
        "§3.3: fill gaps forward and backward and fuse with a sigmoid weight (false: forward only)",
        &FillOptions::bidirectional);
    add("fusion_steepness", "gomes2021", "slope of the sigmoid fusion weight across a gap (per gap length)",
        &FillOptions::fusion_steepness);
    add("extrapolation_horizon_s", "gomes2021",
        "information rule: where no auxiliary marker is measured, a pass estimates at most this many seconds past "
        "the marker's own last measured sample",
        &FillOptions::extrapolation_horizon_s);
    add("max_gap_frames", "all", "gaps longer than this many frames are left missing (0: no limit)",
        &FillOptions::max_gap_frames);
    add("rigid_donors", "rigid", "number of donor markers fitted rigidly (at least 3)", &FillOptions::rigid_donors);
    add("pca_variance", "pca",
        "the kept principal components' share of the summed singular values (Gløersen & Federolf's MinCumSV)",
        &FillOptions::pca_variance);
    add("dropout_interpolation_s", "all",
        "frames where no marker is measured are filled only inside drop-outs this short (s), by interpolating the "
        "marker's own samples on both sides",
        &FillOptions::dropout_interpolation_s);
    add("plausibility_speed_factor", "all",
        "a filled sample may move at most this factor times the marker's fastest measured speed",
        &FillOptions::plausibility_speed_factor);
    add("partnerless_horizon_s", "all",
        "a filled sample with none of the marker's steadiest partners measured in its frame is kept only this close "
        "(s) to the marker's own measured samples",
        &FillOptions::partnerless_horizon_s);
    add("auto_methods", "auto", "candidate methods auto chooses from, comma-separated", &FillOptions::auto_methods);
    add("auto_trials", "auto", "knock-out trials per gap shape to estimate each candidate's error",
        &FillOptions::auto_trials);
    add("auto_seed", "auto", "seed of auto's knock-out trials", &FillOptions::auto_seed);
    return f;
  }();
  return fields;
}

const Field* FindField(std::string_view name) {
  for (const auto& f : Fields())
    if (f.info.name == name) return &f;
  return nullptr;
}

[[noreturn]] void BadValue(std::string_view name, std::string_view value, std::string_view what) {
  throw Error(ErrorKind::kInvalidOptions,
              "option " + std::string(name) + ": '" + std::string(value) + "' is not " + std::string(what));
}

}  // namespace

const std::vector<OptionInfo>& OptionTable() {
  static const std::vector<OptionInfo> table = [] {
    std::vector<OptionInfo> t;
    for (const auto& f : Fields()) t.push_back(f.info);
    return t;
  }();
  return table;
}

void SetOption(FillOptions& options, std::string_view name, std::string_view value) {
  const Field* field = FindField(name);
  if (!field) throw Error(ErrorKind::kInvalidOptions, "unknown option '" + std::string(name) + "'");
  const std::string text(value);
  std::visit(
      [&](auto ptr) {
        using T = std::decay_t<decltype(options.*ptr)>;
        if constexpr (std::is_same_v<T, std::string>) {
          options.*ptr = text;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (text == "true" || text == "1" || text == "yes") options.*ptr = true;
          else if (text == "false" || text == "0" || text == "no") options.*ptr = false;
          else BadValue(name, value, "true or false");
        } else if constexpr (std::is_same_v<T, double>) {
          char* end = nullptr;
          const double v = std::strtod(text.c_str(), &end);
          if (text.empty() || *end != '\0' || !std::isfinite(v)) BadValue(name, value, "a finite number");
          options.*ptr = v;
        } else {
          T v{};
          auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
          if (text.empty() || ec != std::errc() || p != text.data() + text.size())
            BadValue(name, value, std::is_same_v<T, unsigned> ? "a non-negative integer" : "an integer");
          options.*ptr = v;
        }
      },
      field->member);
}

std::string GetOption(const FillOptions& options, std::string_view name) {
  const Field* field = FindField(name);
  if (!field) throw Error(ErrorKind::kInvalidOptions, "unknown option '" + std::string(name) + "'");
  return ToText(options, field->member);
}

std::vector<std::string> ValidateOptions(const FillOptions& o) {
  std::vector<std::string> errors;
  auto rule = [&](bool ok, std::string_view name, const std::string& value, std::string_view what) {
    if (!ok) errors.push_back(std::string(name) + " = " + value + ": " + std::string(what));
  };
  auto num = [](double v) { return FormatDouble(v); };
  rule(FindMethod(o.method) != nullptr, "method", o.method, "no such method");
  rule(o.max_auxiliary_markers >= 1, "max_auxiliary_markers", std::to_string(o.max_auxiliary_markers),
       "must be at least 1");
  rule(o.auxiliary_distance_sd_mm > 0, "auxiliary_distance_sd_mm", num(o.auxiliary_distance_sd_mm),
       "must be greater than 0");
  rule(o.ukf_alpha > 0 && o.ukf_alpha <= 1, "ukf_alpha", num(o.ukf_alpha), "must be in (0, 1]");
  rule(o.ukf_beta >= 0, "ukf_beta", num(o.ukf_beta), "must be at least 0");
  rule(o.ukf_kappa >= 0, "ukf_kappa", num(o.ukf_kappa), "must be at least 0");
  rule(o.measurement_error_mm > 0, "measurement_error_mm", num(o.measurement_error_mm), "must be greater than 0");
  rule(o.fusion_steepness > 0, "fusion_steepness", num(o.fusion_steepness), "must be greater than 0");
  rule(o.extrapolation_horizon_s >= 0, "extrapolation_horizon_s", num(o.extrapolation_horizon_s),
       "must be at least 0");
  rule(o.dropout_interpolation_s >= 0, "dropout_interpolation_s", num(o.dropout_interpolation_s),
       "must be at least 0");
  rule(o.partnerless_horizon_s >= 0, "partnerless_horizon_s", num(o.partnerless_horizon_s), "must be at least 0");
  rule(o.plausibility_speed_factor >= 1, "plausibility_speed_factor", num(o.plausibility_speed_factor),
       "must be at least 1");
  rule(o.max_gap_frames >= 0, "max_gap_frames", std::to_string(o.max_gap_frames), "must be at least 0");
  rule(o.rigid_donors >= 3, "rigid_donors", std::to_string(o.rigid_donors), "must be at least 3");
  rule(o.pca_variance > 0 && o.pca_variance <= 1, "pca_variance", num(o.pca_variance), "must be in (0, 1]");
  rule(o.auto_trials >= 1, "auto_trials", std::to_string(o.auto_trials), "must be at least 1");
  if (o.method == "auto") {  // the candidate list only matters to auto
    std::stringstream s(o.auto_methods);
    std::string name;
    while (std::getline(s, name, ','))
      rule(name != "auto" && FindMethod(name) != nullptr, "auto_methods", o.auto_methods,
           "'" + name + "' is not a method auto can use");
  }
  return errors;
}

}  // namespace gapfill
