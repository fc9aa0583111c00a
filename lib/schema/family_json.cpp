// family_json.cpp: parsing and printing of the "family" form, errors named by JSON path.
#include "schema/family_json.hpp"

#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Beyond this a number cannot be any integer key's value; rejected before the cast.
constexpr double kFarOutOfRange = 1e9;

std::string child(const std::string& path, const std::string& key) {
  return path + (json::json_pointer() / key).to_string();
}

const FamilyParam* find_param(const FamilyInfo& info, const std::string& key) {
  for (const FamilyParam& p : info.params)
    if (key == p.key) return &p;
  return nullptr;
}

bool integer_kind(ParamKind k) {
  return k == ParamKind::kInteger || k == ParamKind::kOddInteger;
}

ParamError type_error(const std::string& at, const json& v, const FamilyParam& p,
                      const char* reason) {
  return {at, v.dump(), family_param_range(p), reason};
}

// One value as the table's kind reads it: booleans from true / false, integers from JSON
// integers or floats without a fraction, reals from any number. Ranges are validate_family's.
Result<double> value_from_json(const json& v, const FamilyParam& p, const std::string& at) {
  if (p.kind == ParamKind::kBoolean) {
    if (!v.is_boolean()) return type_error(at, v, p, "not a boolean");
    return v.get<bool>() ? 1.0 : 0.0;
  }
  if (!v.is_number()) return type_error(at, v, p, "not a number");
  const double d = v.get<double>();
  if (integer_kind(p.kind) && !(std::isfinite(d) && d == std::trunc(d))) {
    return type_error(at, v, p, "not an integer");
  }
  return d;
}

// The keys of one object into a spec, recursing into "parts"; no range checks yet.
Result<FamilySpec> read_spec(const json& j, const std::string& path) {
  if (!j.is_object()) {
    return ParamError{path.empty() ? "/" : path,
                      j.dump(),
                      "a loop object {\"family\": …, …} (or a smooth loop's keys)",
                      {}};
  }
  FamilySpec spec{"smooth", {}, {}};  // a part without "family" is a smooth loop object
  if (const auto f = j.find("family"); f != j.end()) {
    if (!f->is_string()) {
      return ParamError{child(path, "family"), f->dump(), "a family name (a string)", {}};
    }
    spec.family = f->get<std::string>();
  }
  const FamilyInfo* info = family_by_name(spec.family);
  if (!info) return validate_family(spec, path).error();  // names /family and lists the names
  for (const auto& [key, v] : j.items()) {
    const std::string at = child(path, key);
    if (key == "family") continue;
    if (key == "parts") {
      if (!v.is_array()) {
        return ParamError{at, v.dump(), "an array of loop objects", {}};
      }
      for (std::size_t i = 0; i < v.size(); ++i) {
        auto part = read_spec(v[i], child(at, std::to_string(i)));
        if (!part) return part;
        spec.parts.push_back(std::move(part.value()));
      }
      continue;
    }
    const FamilyParam* p = find_param(*info, key);
    if (!p) {
      std::string keys;
      for (const FamilyParam& q : info->params)
        keys += (keys.empty() ? "" : ", ") + std::string(q.key);
      if (info->max_parts > 0) keys += (keys.empty() ? "" : ", ") + std::string("parts");
      return ParamError{at, v.dump(), "a key of " + std::string(info->name) + ": " + keys,
                        "unknown key"};
    }
    auto d = value_from_json(v, *p, at);
    if (!d) return d.error();
    if (integer_kind(p->kind) && std::abs(d.value()) > kFarOutOfRange) {
      return type_error(at, v, *p, "far out of range");
    }
    spec.values[key] = d.value();
  }
  return spec;
}

json value_json(double v, ParamKind kind) {
  if (kind == ParamKind::kBoolean) return v != 0.0;
  if (integer_kind(kind) && std::isfinite(v) && v == std::trunc(v) && std::abs(v) < 1e15) {
    return static_cast<long long>(v);
  }
  return v;
}

const char* kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::kReal:
      return "real";
    case ParamKind::kInteger:
      return "integer";
    case ParamKind::kOddInteger:
      return "odd integer";
    case ParamKind::kBoolean:
      return "boolean";
  }
  return "?";
}

ordered_json key_schema(const FamilyParam& p) {
  ordered_json s;
  s["description"] = p.meaning;
  if (p.kind == ParamKind::kBoolean) {
    s["type"] = "boolean";
    s["default"] = p.fallback != 0.0;
    return s;
  }
  s["type"] = p.kind == ParamKind::kReal ? "number" : "integer";
  s[p.min_open ? "exclusiveMinimum" : "minimum"] = value_json(p.min, p.kind);
  s[p.max_open ? "exclusiveMaximum" : "maximum"] = value_json(p.max, p.kind);
  if (p.kind == ParamKind::kOddInteger) s["not"] = {{"multipleOf", 2}};
  s["default"] = value_json(p.fallback, p.kind);
  return s;
}

}  // namespace

Result<FamilySpec> family_spec_from_json(const json& j, const std::string& path) {
  auto read = read_spec(j, path);
  if (!read) return read;
  auto valid = validate_family(read.value(), path);
  if (!valid) return valid;
  auto made = make_family(valid.value(), path);
  if (!made) return made.error();
  return valid;
}

json to_json(const FamilySpec& spec) {
  json j = json::object();
  j["family"] = spec.family;
  const FamilyInfo* info = family_by_name(spec.family);
  if (info) {
    for (const FamilyParam& p : info->params)
      j[p.key] = value_json(spec.get(p.key), p.kind);
  } else {
    for (const auto& [key, v] : spec.values)
      j[key] = v;
  }
  if (!spec.parts.empty() || (info && info->max_parts > 0)) {
    json parts = json::array();
    for (const FamilySpec& part : spec.parts)
      parts.push_back(to_json(part));
    j["parts"] = std::move(parts);
  }
  return j;
}

ordered_json families_json() {
  ordered_json all = ordered_json::array();
  for (const FamilyInfo& f : families()) {
    ordered_json keys = ordered_json::array();
    for (const FamilyParam& p : f.params) {
      keys.push_back({{"key", p.key},
                      {"kind", kind_name(p.kind)},
                      {"default", value_json(p.fallback, p.kind)},
                      {"min", value_json(p.min, p.kind)},
                      {"max", value_json(p.max, p.kind)},
                      {"min_open", p.min_open},
                      {"max_open", p.max_open},
                      {"range", family_param_range(p)},
                      {"meaning", p.meaning}});
    }
    all.push_back({{"name", f.name},
                   {"title", f.title},
                   {"equations", f.equations},
                   {"figure", f.figure},
                   {"parts", {{"min", f.min_parts}, {"max", f.max_parts}}},
                   {"keys", std::move(keys)}});
  }
  return all;
}

ordered_json family_json_schema() {
  ordered_json names = ordered_json::array(), branches = ordered_json::array();
  for (const FamilyInfo& f : families()) {
    names.push_back(f.name);
    ordered_json props;
    props["family"] = {{"const", f.name}};
    for (const FamilyParam& p : f.params)
      props[p.key] = key_schema(p);
    if (f.max_parts > 0) {
      props["parts"] = {
          {"type", "array"},
          {"minItems", f.min_parts},
          {"maxItems", f.max_parts},
          {"items", {{"oneOf", {{{"$ref", "#/$defs/family"}}, {{"$ref", "#/$defs/loop"}}}}}}};
    }
    ordered_json b;
    b["title"] = std::string(f.name) + ": " + f.title + " (" + f.equations + ", " + f.figure + ")";
    b["properties"] = std::move(props);
    b["additionalProperties"] = false;
    if (f.min_parts > 0) b["required"] = {"family", "parts"};
    branches.push_back(std::move(b));
  }
  ordered_json s;
  s["title"] = "loop of a named family (2020 paper)";
  s["type"] = "object";
  s["required"] = {"family"};
  s["properties"] = {{"family", {{"enum", std::move(names)}}}};
  s["oneOf"] = std::move(branches);
  return s;
}

}  // namespace spmscan
