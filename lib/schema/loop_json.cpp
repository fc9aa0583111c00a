// loop_json.cpp: parsing and printing of the loop parameter object, errors named by JSON path.
#include "schema/loop_json.hpp"

#include <cmath>
#include <cstddef>
#include <string_view>

namespace spmscan {
namespace {

using nlohmann::json;

const std::string kMaxPowerText = std::to_string(kMaxPower);

// One key of the loop parameter object: its member and, for type errors, the allowed values in
// words (the range checks themselves are validate()'s, so the model stays the one authority).
struct Key {
  const char* name;
  std::variant<double LoopParams::*, int LoopParams::*, bool LoopParams::*> member;
  std::string allowed;
};

const std::vector<Key>& loop_keys() {
  static const std::vector<Key> keys = {
      {"a", &LoopParams::a, "a number ≥ 0 (split point)"},
      {"bx", &LoopParams::bx, "a number > 0 (saturation point)"},
      {"by", &LoopParams::by, "a number > 0 (saturation point)"},
      {"m", &LoopParams::m, "an odd integer 1 … " + kMaxPowerText},
      {"n", &LoopParams::n, "an integer 1 … " + kMaxPowerText},
      {"dalpha1_rad", &LoopParams::dalpha1_rad, "a number (phase shift, rad)"},
      {"dalpha2_rad", &LoopParams::dalpha2_rad, "a number (phase shift, rad)"},
      {"dalpha3_rad", &LoopParams::dalpha3_rad, "a number (phase shift, rad)"},
      {"rotation_theta_rad", &LoopParams::rotation_theta_rad, "a number, |θ| < π/2 (rad)"},
      {"skew_theta_rad", &LoopParams::skew_theta_rad, "a number, |θ| < π/2 (rad)"},
      {"skew_kappa_rad", &LoopParams::skew_kappa_rad, "a number, |κ| < π/2 (rad)"},
      {"x0", &LoopParams::x0, "a number"},
      {"y0", &LoopParams::y0, "a number"},
      {"y_power", &LoopParams::y_power,
       "an integer 1 … " + kMaxPowerText + " (1 plain, even Bat, odd ≥ 3 Astro)"},
      {"y_abs", &LoopParams::y_abs, "true or false"},
  };
  return keys;
}

const char* const kTermKeys[] = {"loop", "x_weight", "x_power", "y_weight", "y_power"};

// path + "/" + key with the key escaped as RFC 6901 demands (a key may hold '/' or '~').
std::string child(const std::string& path, const std::string& key) {
  return path + (json::json_pointer() / key).to_string();
}
std::string child(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}
// The root has the empty pointer; "/" reads better in a message.
std::string shown(const std::string& path) {
  return path.empty() ? "/" : path;
}

std::string key_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::string> loop_key_names() {
  std::vector<std::string> v;
  for (const auto& k : loop_keys())
    v.emplace_back(k.name);
  return v;
}

ParamError type_error(const std::string& path, const json& v, const std::string& allowed,
                      std::string reason = {}) {
  return {shown(path), v.dump(), allowed, std::move(reason)};
}

ParamError unknown_key(const std::string& path, const json& v, const std::vector<std::string>& ok) {
  return {path, v.dump(), "one of the keys " + key_list(ok), "unknown key"};
}

// A family loop where only a plain one is accepted (a term's loop, the daemon's axes).
ParamError family_not_here(const std::string& at, const json& v) {
  return {at, v.dump(), "a plain loop object here (no \"family\" key)",
          "a family loop is not accepted here: only smooth loops"};
}

// An integer field: JSON integers, and floats with no fractional part (3.0 is 3, 3.5 is not).
// Values far outside any power's range are rejected here, before the cast to int could overflow.
Result<int> integer_from_json(const json& v, const std::string& path, const std::string& allowed) {
  if (!v.is_number()) return type_error(path, v, allowed, "not a number");
  const double d = v.get<double>();
  if (v.is_number_float() && !(std::isfinite(d) && d == std::trunc(d))) {
    return type_error(path, v, allowed, "not an integer");
  }
  constexpr double kFarOutOfRange = 1e6;
  if (std::abs(d) > kFarOutOfRange) return type_error(path, v, allowed);
  return static_cast<int>(d);
}

Result<double> number_from_json(const json& v, const std::string& path,
                                const std::string& allowed) {
  if (!v.is_number()) return type_error(path, v, allowed, "not a number");
  return v.get<double>();
}

// Rewrites a model error's field names ("m", or "dalpha1_rad, dalpha2_rad, dalpha3_rad") as JSON
// paths under `path`, and its value as the user wrote it (or, for a default, as JSON prints it).
ParamError with_paths(ParamError e, const std::string& path, const json& given,
                      const LoopParams& p) {
  const json printed = to_json(p);
  std::string fields, values;
  std::string_view rest = e.field;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(", ");
    const std::string name(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 2);
    fields += (fields.empty() ? "" : ", ") + child(path, name);
    const auto in = given.find(name);
    const auto out = printed.find(name);
    const std::string value = in != given.end()      ? in->dump()
                              : out != printed.end() ? out->dump()
                                                     : e.value;
    values += (values.empty() ? "" : ", ") + value;
  }
  e.field = fields;
  e.value = values;
  return e;
}

// The keys of one plain loop object, unvalidated: type and integer checks only.
Result<LoopParams> read_loop_keys(const json& j, const std::string& path) {
  if (!j.is_object()) return type_error(path, j, "a loop parameter object {\"a\": …, …}");
  LoopParams p;
  for (const auto& [name, v] : j.items()) {
    const std::string at = child(path, name);
    const Key* key = nullptr;
    for (const auto& k : loop_keys()) {
      if (name == k.name) key = &k;
    }
    if (key == nullptr) {
      if (name == "terms") {
        return ParamError{at, v.dump(), "a plain loop object here",
                          "composite loops cannot be nested"};
      }
      if (name == "family") return family_not_here(at, v);
      return unknown_key(at, v, loop_key_names());
    }
    if (auto* d = std::get_if<double LoopParams::*>(&key->member)) {
      auto r = number_from_json(v, at, key->allowed);
      if (!r) return r.error();
      p.*(*d) = r.value();
    } else if (auto* i = std::get_if<int LoopParams::*>(&key->member)) {
      auto r = integer_from_json(v, at, key->allowed);
      if (!r) return r.error();
      p.*(*i) = r.value();
    } else {
      if (!v.is_boolean()) return type_error(at, v, key->allowed, "not a boolean");
      p.*std::get<bool LoopParams::*>(key->member) = v.get<bool>();
    }
  }
  return p;
}

Result<LoopParams> plain_from_json(const json& j, const std::string& path) {
  auto p = read_loop_keys(j, path);
  if (!p) return p;
  auto v = validate(p.value());
  if (!v) return with_paths(v.error(), path, j, p.value());
  return v;
}

Result<CompositeTerm> term_from_json(const json& j, const std::string& path) {
  const std::string object_text =
      "a term object {\"loop\": {…}, \"x_weight\", \"x_power\", "
      "\"y_weight\", \"y_power\"}";
  if (!j.is_object()) return type_error(path, j, object_text);
  if (!j.contains("loop")) {
    return ParamError{child(path, "loop"), "(missing)", "a loop parameter object",
                      "every term needs its loop"};
  }
  CompositeTerm t;
  for (const auto& [name, v] : j.items()) {
    const std::string at = child(path, name);
    if (name == "loop") {
      auto p = plain_from_json(v, at);
      if (!p) return p.error();
      t.loop = p.value();
    } else if (name == "x_weight" || name == "y_weight") {
      auto r = number_from_json(v, at, "a number (weight A_i or B_i of 2020:27)");
      if (!r) return r.error();
      (name == "x_weight" ? t.x_weight : t.y_weight) = r.value();
    } else if (name == "x_power" || name == "y_power") {
      auto r = integer_from_json(v, at, "an integer 1 … " + kMaxPowerText);
      if (!r) return r.error();
      (name == "x_power" ? t.x_power : t.y_power) = r.value();
    } else {
      return unknown_key(at, v, {std::begin(kTermKeys), std::end(kTermKeys)});
    }
  }
  return t;
}

Result<std::vector<CompositeTerm>> composite_from_json(const json& j, const std::string& path) {
  for (const auto& [name, v] : j.items()) {
    if (name != "terms") {
      return ParamError{child(path, name), v.dump(), "only the key terms in a composite loop",
                        "a composite loop's parameters belong inside its terms"};
    }
  }
  const std::string terms_path = child(path, "terms");
  const json& arr = j.at("terms");
  if (!arr.is_array()) return type_error(terms_path, arr, "an array of 1 … 16 term objects");
  std::vector<CompositeTerm> terms;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    auto t = term_from_json(arr[i], child(terms_path, i));
    if (!t) return t.error();
    terms.push_back(t.value());
  }
  // The loops are already valid; what remains for make() is the term count and the term fields,
  // reported as "terms" or "terms[i].field".
  auto c = CompositeLoop::make(terms);
  if (!c) {
    ParamError e = c.error();
    const std::size_t open = e.field.find('['), close = e.field.find("].");
    if (open != std::string::npos && close != std::string::npos) {
      e.field = child(child(terms_path, e.field.substr(open + 1, close - open - 1)),
                      e.field.substr(close + 2));
    } else {
      e.field = terms_path;
      e.value = arr.dump();
    }
    return e;
  }
  return terms;
}

}  // namespace

Result<LoopSpec> loop_spec_from_json(const json& j, const std::string& path) {
  if (j.is_object() && j.contains("family")) {
    auto f = family_spec_from_json(j, path);
    if (!f) return f.error();
    return LoopSpec{f.value()};
  }
  if (j.is_object() && j.contains("terms")) {
    auto c = composite_from_json(j, path);
    if (!c) return c.error();
    return LoopSpec{c.value()};
  }
  auto p = plain_from_json(j, path);
  if (!p) return p.error();
  return LoopSpec{p.value()};
}

Result<LoopParams> loop_params_from_json(const json& j, const std::string& path) {
  if (j.is_object() && j.contains("terms")) {
    return ParamError{child(path, "terms"), j.at("terms").dump(), "a plain loop object",
                      "a composite loop is not accepted here"};
  }
  if (j.is_object() && j.contains("family"))
    return family_not_here(child(path, "family"), j.at("family"));
  return plain_from_json(j, path);
}

json to_json(const LoopParams& p) {
  json j = json::object();
  for (const auto& k : loop_keys()) {
    std::visit([&](auto member) { j[k.name] = p.*member; }, k.member);
  }
  return j;
}

json to_json(const std::vector<CompositeTerm>& terms) {
  json arr = json::array();
  for (const auto& t : terms) {
    arr.push_back({{"loop", to_json(t.loop)},
                   {"x_weight", t.x_weight},
                   {"x_power", t.x_power},
                   {"y_weight", t.y_weight},
                   {"y_power", t.y_power}});
  }
  return {{"terms", arr}};
}

json to_json(const LoopSpec& spec) {
  return std::visit([](const auto& s) { return to_json(s); }, spec);
}

}  // namespace spmscan
