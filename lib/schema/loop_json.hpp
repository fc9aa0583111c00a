// loop_json.hpp: the loop parameter object as JSON — parsing with field-path errors and printing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "model/composite.hpp"
#include "model/loop_params.hpp"
#include "model/result.hpp"
#include "schema/family_json.hpp"

namespace spmscan {

/// A loop as the schema describes it: a plain smooth loop, a weighted sum of loops (2020:27) or
/// a loop of a named family (2020 §II.B–D).
using LoopSpec = std::variant<LoopParams, std::vector<CompositeTerm>, FamilySpec>;

/// Parses a loop parameter object. Unknown keys, wrong types, non-integers for m, n and the
/// powers, and out-of-range values are errors whose field is the JSON path (e.g. "/terms/1/m").
/// Missing keys take the defaults of LoopParams. A "terms" array makes a composite loop; a
/// "family" key a family loop (family_spec_from_json). `path` prefixes every field name (e.g.
/// "/params/x" inside a request).
Result<LoopSpec> loop_spec_from_json(const nlohmann::json& j, const std::string& path = "");

/// Parses a plain loop only (a composite is an error naming "/terms", a family loop one naming
/// "/family": what a caller that drives only smooth loops, e.g. the daemon, accepts).
Result<LoopParams> loop_params_from_json(const nlohmann::json& j, const std::string& path = "");

/// The loop parameter object of p: every key, so that the output round-trips.
nlohmann::json to_json(const LoopParams& p);
/// The composite object {"terms": [...]}.
nlohmann::json to_json(const std::vector<CompositeTerm>& terms);
/// Any form.
nlohmann::json to_json(const LoopSpec& spec);

}  // namespace spmscan
