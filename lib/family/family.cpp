// family.cpp: the family registry — lookup by name, validation of specs against the tables.
#include "family/family.hpp"

#include <array>
#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::num;

namespace {

// The modules' constant tables, in the paper's order.
std::array<std::span<const FamilyInfo>, 4> modules() {
  return {core_families(), trapezoid_families(), triangle_families(), compound_families()};
}

const FamilyParam* find_param(const FamilyInfo& info, std::string_view key) {
  for (const FamilyParam& p : info.params)
    if (key == p.key) return &p;
  return nullptr;
}

bool in_range(const FamilyParam& p, double v) {
  if (!std::isfinite(v)) return false;
  if (p.min_open ? !(v > p.min) : !(v >= p.min)) return false;
  if (p.max_open ? !(v < p.max) : !(v <= p.max)) return false;
  const bool whole = v == std::floor(v);
  switch (p.kind) {
    case ParamKind::kReal:
      return true;
    case ParamKind::kInteger:
      return whole;
    case ParamKind::kOddInteger:
      return whole && std::fmod(std::abs(v), 2.0) == 1.0;
    case ParamKind::kBoolean:
      return v == 0.0 || v == 1.0;
  }
  return false;
}

std::string names_list() {
  std::string s;
  for (const FamilyInfo& f : families()) {
    if (!s.empty()) s += ", ";
    s += f.name;
  }
  return s;
}

}  // namespace

std::string family_param_range(const FamilyParam& p) {
  switch (p.kind) {
    case ParamKind::kBoolean:
      return "true or false";
    case ParamKind::kOddInteger:
      return "an odd integer " + num(p.min) + " … " + num(p.max);
    case ParamKind::kInteger:
      return "an integer " + num(p.min) + " … " + num(p.max);
    case ParamKind::kReal:
      break;
  }
  const std::string lo = p.min_open ? " < " : " ≤ ";
  const std::string hi = p.max_open ? " < " : " ≤ ";
  return num(p.min) + lo + p.key + hi + num(p.max);
}

double FamilySpec::get(std::string_view key) const {
  if (auto it = values.find(std::string(key)); it != values.end()) return it->second;
  if (const FamilyInfo* info = family_by_name(family))
    if (const FamilyParam* p = find_param(*info, key)) return p->fallback;
  return std::nan("");
}

std::vector<FamilyInfo> families() {
  std::vector<FamilyInfo> all;
  for (auto part : modules())
    all.insert(all.end(), part.begin(), part.end());
  return all;
}

const FamilyInfo* family_by_name(std::string_view name) {
  for (auto part : modules())
    for (const FamilyInfo& f : part)
      if (name == f.name) return &f;
  return nullptr;
}

Result<FamilySpec> validate_family(const FamilySpec& spec, const std::string& path) {
  const FamilyInfo* info = family_by_name(spec.family);
  if (!info) {
    return ParamError{path + "/family", "\"" + spec.family + "\"", "one of " + names_list(), {}};
  }
  for (const auto& [key, v] : spec.values) {
    if (!find_param(*info, key)) {
      std::string keys;
      for (const FamilyParam& p : info->params)
        keys += (keys.empty() ? "" : ", ") + std::string(p.key);
      return ParamError{
          path + "/" + key, num(v),
          keys.empty() ? "no parameters" : "a key of " + std::string(info->name) + ": " + keys,
          "unknown key"};
    }
  }
  FamilySpec out{spec.family, {}, {}};
  for (const FamilyParam& p : info->params) {
    const auto it = spec.values.find(p.key);
    const double v = it == spec.values.end() ? p.fallback : it->second;
    if (!in_range(p, v)) return bad(path + "/" + p.key, v, family_param_range(p), p.meaning);
    out.values[p.key] = v;
  }
  const int parts = static_cast<int>(spec.parts.size());
  if (parts < info->min_parts || parts > info->max_parts) {
    const std::string want =
        info->min_parts == info->max_parts
            ? std::to_string(info->min_parts)
            : std::to_string(info->min_parts) + " … " + std::to_string(info->max_parts);
    return ParamError{path + "/parts", std::to_string(parts) + " loops", want + " loops",
                      std::string(info->name) + " is built from " + want};
  }
  for (int i = 0; i < parts; ++i) {
    auto part = validate_family(spec.parts[static_cast<std::size_t>(i)],
                                path + "/parts/" + std::to_string(i));
    if (!part) return part.error();
    out.parts.push_back(std::move(part.value()));
  }
  return out;
}

Result<std::shared_ptr<const FamilyCurve>> make_family(const FamilySpec& spec,
                                                       const std::string& path) {
  auto valid = validate_family(spec, path);
  if (!valid) return valid.error();
  const FamilyInfo& info = *family_by_name(valid->family);
  auto made = info.make(valid.value());
  if (!made) {
    ParamError e = made.error();
    if (e.field.empty() || e.field.front() != '/') e.field = "/" + e.field;
    e.field = path + e.field;
    return e;
  }
  return made;
}

FamilySpec default_family_spec(const FamilyInfo& info) {
  FamilySpec s{info.name, {}, {}};
  for (const FamilyParam& p : info.params)
    s.values[p.key] = p.fallback;
  const FamilyInfo* smooth = family_by_name("smooth");
  for (int i = 0; i < info.min_parts && smooth; ++i)
    s.parts.push_back(default_family_spec(*smooth));
  return s;
}

}  // namespace spmscan
