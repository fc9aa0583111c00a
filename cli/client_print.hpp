// client_print.hpp: the client's human-readable output — aligned key/value lines, progress bar.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace spmscan::cli {

/// A JSON value as one cell: strings bare, numbers and literals as JSON, arrays of scalars
/// inline ("[1, 2, 3]").
std::string value_text(const nlohmann::json& v);

/// The leaves of `v` as (key, text) pairs, nested keys joined by '.', array elements that are
/// not scalars as key[i]: {"drift": {"x_nm": 1}} gives ("drift.x_nm", "1").
std::vector<std::pair<std::string, std::string>> flatten(const nlohmann::json& v,
                                                         const std::string& prefix = "");

/// `v` as lines of "key  value", the values aligned in one column.
std::string aligned_lines(const nlohmann::json& v);

/// A method's result for a person (aligned lines; "ok" for null or true; a string bare) or,
/// with `as_json`, for a script (the result as indented JSON).
void print_result(const nlohmann::json& result, bool as_json, std::ostream& out);

/// One line of a frame's progress, e.g. "[#########...........]  45.0 %  frame 1  line 230",
/// the bar `width` cells wide.
std::string progress_line(double fraction, std::uint64_t frame, std::uint64_t line, int width);

}  // namespace spmscan::cli
