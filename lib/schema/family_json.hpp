// family_json.hpp: the "family" form of the loop parameter object — FamilySpec ⇄ JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "family/family.hpp"
#include "model/result.hpp"

namespace spmscan {

/// Parses {"family": "backlash_gain", "a": 1, …, "parts": [ … ]}: the family's keys (booleans as
/// JSON true / false, integer kinds as integers; 3.0 is 3), then validate_family (ranges, part
/// counts, fallbacks for absent keys) and the family's own cross-field rules (make_family). A part
/// without "family" is a smooth loop object. Errors name the JSON path under `path`, e.g.
/// "/parts/1/gamma_deg", with the value and the allowed range. The result is validated.
Result<FamilySpec> family_spec_from_json(const nlohmann::json& j, const std::string& path = "");

/// The object of a spec: "family", every key of its family (so that it round-trips) and, for a
/// family built from parts, "parts" with each part's own "family".
nlohmann::json to_json(const FamilySpec& spec);

/// The registry as JSON: per family its name, title, equations, figure, parts range and keys
/// (key, kind, default, min, max, open ends, range in words, meaning) — `spmscan loop families`.
nlohmann::ordered_json families_json();

/// The JSON Schema (draft 2020-12) of the family form: a "family" enum of every name and, per
/// family, its keys with type, bounds and default (cross-field rules are spmscan's only).
nlohmann::ordered_json family_json_schema();

}  // namespace spmscan
