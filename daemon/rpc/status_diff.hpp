// status_diff.hpp: what a status.update push carries — a top-level merge patch between two pushes.
#pragma once

#include <nlohmann/json.hpp>

namespace spmscan::rpc {

/// The top-level JSON merge patch (RFC 7386) that turns `last` into `now` (both objects; `last`
/// null for the first push, which then gets all of `now`): every member of `now` whose value
/// differs from `last`'s (nested objects and arrays compared whole and sent whole), and every
/// member of `last` that `now` lacks, as null. An empty object: nothing changed.
nlohmann::json status_diff(const nlohmann::json& last, const nlohmann::json& now);

}  // namespace spmscan::rpc
