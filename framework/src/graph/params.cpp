#include "graph/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "graph/suggest.hpp"

namespace lvo::graph {

namespace {

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string bound_text(double v, lvo_param_type type) {
  if (type == LVO_PARAM_INT && std::isfinite(v) && std::abs(v) < 9e18) return std::to_string(static_cast<long long>(v));
  return format_number(v);
}

std::string bounds_text(const host::ParamInfo& p) {
  const bool lo = std::isfinite(p.min_value), hi = std::isfinite(p.max_value);
  if (!lo && !hi) return "";
  return " in [" + (lo ? bound_text(p.min_value, p.type) : "-inf") + ", " + (hi ? bound_text(p.max_value, p.type) : "inf") + "]";
}

bool parse_int(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  size_t pos = 0;
  try {
    out = std::stoll(s, &pos, 10);
  } catch (...) {
    return false;
  }
  return pos == s.size();
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  size_t pos = 0;
  try {
    out = std::stod(s, &pos);
  } catch (...) {
    return false;
  }
  return pos == s.size() && std::isfinite(out);
}

}  // namespace

std::string describe_param_type(const host::ParamInfo& p) {
  switch (p.type) {
    case LVO_PARAM_BOOL: return "bool (true/false)";
    case LVO_PARAM_INT: return "integer" + bounds_text(p) + (p.unit.empty() ? "" : " " + p.unit);
    case LVO_PARAM_DOUBLE: return "number" + bounds_text(p) + (p.unit.empty() ? "" : " " + p.unit);
    default: {
      if (p.choices.empty()) return "string";
      std::string s = "one of ";
      for (size_t i = 0; i < p.choices.size(); ++i) s += (i ? "|" : "") + p.choices[i];
      return s;
    }
  }
}

std::string format_default(const host::ParamInfo& p) {
  switch (p.type) {
    case LVO_PARAM_BOOL: return p.default_number != 0 ? "true" : "false";
    case LVO_PARAM_INT: return std::to_string(static_cast<int64_t>(p.default_number));
    case LVO_PARAM_DOUBLE: return format_number(p.default_number);
    default: return p.default_string;
  }
}

void check_unique_keys(const YAML::Node& map, const std::string& path, const YamlContext& ctx) {
  if (!is_map(map)) return;
  // Otherwise a second `fixed_lag_smoothing: false` appended to a config would be ignored.
  std::vector<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      ctx.fail(kv.first, path.empty() ? key : path + "." + key, "given twice (a key may appear once)");
    seen.push_back(key);
  }
}

host::ParamValues validate_params(const YAML::Node& params, const std::vector<host::ParamInfo>& schema,
                                  const std::string& yaml_path, const std::string& owner, const YamlContext& ctx) {
  if (!is_absent(params) && !params.IsMap())
    ctx.fail(params, yaml_path, "expected a map of parameter: value");
  std::vector<std::string> known;
  for (const auto& p : schema) known.push_back(p.name);
  if (is_map(params)) {
    check_unique_keys(params, yaml_path, ctx);
    for (const auto& kv : params) {
      const std::string key = kv.first.as<std::string>();
      bool found = false;
      for (const auto& p : schema) found = found || p.name == key;
      if (!found)
        ctx.fail(kv.first, yaml_path + "." + key, "unknown parameter of " + owner + suggestion(key, known));
    }
  }
  host::ParamValues values;
  for (const host::ParamInfo& p : schema) {
    const YAML::Node v = child(params, p.name);
    const std::string path = yaml_path + "." + p.name;
    const std::string expected = "expected " + describe_param_type(p);
    if (is_absent(v)) {
      switch (p.type) {
        case LVO_PARAM_BOOL: values.set_bool(p.name, p.default_number != 0); break;
        case LVO_PARAM_INT: values.set_int(p.name, static_cast<int64_t>(p.default_number)); break;
        case LVO_PARAM_DOUBLE: values.set_double(p.name, p.default_number); break;
        default: values.set_string(p.name, p.default_string); break;
      }
      continue;
    }
    if (!v.IsScalar()) ctx.fail(v, path, expected + ", got a " + (v.IsMap() ? "map" : "list"));
    const std::string text = v.Scalar();
    switch (p.type) {
      case LVO_PARAM_BOOL: {
        if (text != "true" && text != "false") ctx.fail(v, path, expected + ", got '" + text + "'");
        values.set_bool(p.name, text == "true");
        break;
      }
      case LVO_PARAM_INT: {
        int64_t i = 0;
        if (!parse_int(text, i)) ctx.fail(v, path, expected + ", got '" + text + "'");
        if (static_cast<double>(i) < p.min_value || static_cast<double>(i) > p.max_value)
          ctx.fail(v, path, "value " + text + " out of range: " + expected);
        values.set_int(p.name, i);
        break;
      }
      case LVO_PARAM_DOUBLE: {
        double d = 0;
        if (!parse_double(text, d)) ctx.fail(v, path, expected + ", got '" + text + "'");
        if (d < p.min_value || d > p.max_value) ctx.fail(v, path, "value " + text + " out of range: " + expected);
        values.set_double(p.name, d);
        break;
      }
      default: {
        if (!p.choices.empty()) {
          bool ok = false;
          for (const auto& c : p.choices) ok = ok || c == text;
          if (!ok) ctx.fail(v, path, "'" + text + "' is not allowed" + suggestion(text, p.choices));
        }
        values.set_string(p.name, text);
        break;
      }
    }
  }
  return values;
}

double param_number(const host::ParamValues& values, const std::string& name) {
  for (const lvo_param_value& v : values.values())
    if (name == v.name) return v.type == LVO_PARAM_DOUBLE ? v.double_value : static_cast<double>(v.int_value);
  throw ConfigError("internal: parameter '" + name + "' missing");
}

std::string param_string(const host::ParamValues& values, const std::string& name) {
  for (const lvo_param_value& v : values.values())
    if (name == v.name) return v.string_value ? v.string_value : "";
  throw ConfigError("internal: parameter '" + name + "' missing");
}

}  // namespace lvo::graph
