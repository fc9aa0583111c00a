// fields.cpp: typed, range-checked reads of JSON object members with JSON-path errors.
#include "codec/fields.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "model/param_check.hpp"

namespace spmscan::config {

using nlohmann::json;

void refuse(const std::string& path, const json& value, const std::string& allowed,
            const std::string& reason) {
  // A long value (an array of samples) is cut: the message must stay one readable line.
  constexpr std::size_t kShown = 80;
  std::string text = value.dump();
  if (text.size() > kShown) text = text.substr(0, kShown) + "…";
  throw FieldError{ParamError{path.empty() ? "/" : path, text, allowed, reason}};
}

std::string child_path(const std::string& path, const std::string& key) {
  return path + (json::json_pointer() / key).to_string();
}

ParamError at_pointer(ParamError e, const std::string& prefix, const std::string& path) {
  if (e.field.rfind(prefix + ".", 0) != 0) return e;
  std::string at = path;
  std::size_t from = prefix.size() + 1;
  while (from <= e.field.size()) {
    const std::size_t dot = std::min(e.field.find('.', from), e.field.size());
    at = child_path(at, e.field.substr(from, dot - from));
    from = dot + 1;
  }
  e.field = at;
  return e;
}

std::string join(const std::vector<std::string>& names, const std::string& sep) {
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : sep) + n;
  return s;
}

namespace {

const json kEmpty = json::object();

// Whole numbers of a readable size print in full ("200000", not "2e+05").
std::string bound(double v) {
  if (v == std::trunc(v) && std::abs(v) < 1e9) return std::to_string(static_cast<long long>(v));
  return check::num(v);
}

std::string range_text(double lo, double hi, const std::string& unit) {
  return bound(lo) + " … " + bound(hi) + (unit.empty() ? "" : " " + unit);
}

}  // namespace

Fields::Fields(const json& j, std::string path, bool null_is_empty)
    : j_(&j), path_(std::move(path)) {
  if (null_is_empty && j.is_null()) {
    j_ = &kEmpty;
    return;
  }
  if (!j.is_object()) refuse(path_, j, "an object {…}", "wrong type");
}

bool Fields::has(const std::string& key) {
  return get(key) != nullptr;
}

const json* Fields::get(const std::string& key) {
  if (known_.insert(key).second) order_.push_back(key);
  const auto it = j_->find(key);
  return it == j_->end() ? nullptr : &*it;
}

void Fields::number(const std::string& key, double& out, double lo, double hi,
                    const std::string& unit) {
  const json* v = get(key);
  if (v == nullptr) return;
  const std::string allowed = range_text(lo, hi, unit);
  if (!v->is_number()) refuse(path(key), *v, allowed, "not a number");
  const double d = v->get<double>();
  if (!(std::isfinite(d) && d >= lo && d <= hi)) refuse(path(key), *v, allowed);
  out = d;
}

void Fields::positive(const std::string& key, double& out, double hi, const std::string& unit) {
  const json* v = get(key);
  if (v == nullptr) return;
  const std::string allowed = "0 < " + key + " ≤ " + bound(hi) + (unit.empty() ? "" : " " + unit);
  if (!v->is_number()) refuse(path(key), *v, allowed, "not a number");
  const double d = v->get<double>();
  if (!(std::isfinite(d) && d > 0 && d <= hi)) refuse(path(key), *v, allowed);
  out = d;
}

void Fields::integer(const std::string& key, int& out, int lo, int hi) {
  const json* v = get(key);
  if (v == nullptr) return;
  const std::string allowed = "an integer " + std::to_string(lo) + " … " + std::to_string(hi);
  if (!v->is_number()) refuse(path(key), *v, allowed, "not a number");
  const double d = v->get<double>();
  if (!(std::isfinite(d) && d == std::trunc(d))) refuse(path(key), *v, allowed, "not an integer");
  if (d < lo || d > hi) refuse(path(key), *v, allowed);
  out = static_cast<int>(d);
}

void Fields::size(const std::string& key, std::size_t& out, std::size_t lo, std::size_t hi) {
  const json* v = get(key);
  if (v == nullptr) return;
  const std::string allowed = "an integer " + std::to_string(lo) + " … " + std::to_string(hi);
  if (!v->is_number()) refuse(path(key), *v, allowed, "not a number");
  const double d = v->get<double>();
  if (!(std::isfinite(d) && d == std::trunc(d))) refuse(path(key), *v, allowed, "not an integer");
  if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) refuse(path(key), *v, allowed);
  out = static_cast<std::size_t>(d);
}

void Fields::boolean(const std::string& key, bool& out) {
  const json* v = get(key);
  if (v == nullptr) return;
  if (!v->is_boolean()) refuse(path(key), *v, "true or false", "not a boolean");
  out = v->get<bool>();
}

void Fields::string(const std::string& key, std::string& out,
                    const std::vector<std::string>& allowed) {
  const json* v = get(key);
  if (v == nullptr) return;
  const std::string set = allowed.empty() ? "a string" : "one of " + join(allowed);
  if (!v->is_string()) refuse(path(key), *v, set, "not a string");
  const std::string s = v->get<std::string>();
  if (!allowed.empty()) {
    bool found = false;
    for (const auto& a : allowed)
      found = found || a == s;
    if (!found) refuse(path(key), *v, set);
  }
  out = s;
}

const json* Fields::object(const std::string& key) {
  const json* v = get(key);
  if (v != nullptr && !v->is_object()) refuse(path(key), *v, "an object {…}", "wrong type");
  return v;
}

void Fields::finish() const {
  for (const auto& [key, v] : j_->items()) {
    if (known_.count(key) == 0) {
      refuse(path(key), v, order_.empty() ? "no keys here" : "one of the keys " + join(order_),
             "unknown key");
    }
  }
}

const json& required(Fields& f, const std::string& key, const std::string& allowed) {
  const json* v = f.get(key);
  if (v == nullptr) {
    throw FieldError{ParamError{f.path(key), "(missing)", allowed, "required"}};
  }
  return *v;
}

}  // namespace spmscan::config
