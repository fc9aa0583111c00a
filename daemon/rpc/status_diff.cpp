// status_diff.cpp: what a status.update push carries — a top-level merge patch between two pushes.
#include "rpc/status_diff.hpp"

namespace spmscan::rpc {

using nlohmann::json;

json status_diff(const json& last, const json& now) {
  if (!last.is_object()) return now;
  json patch = json::object();
  for (const auto& [key, value] : now.items()) {
    const auto before = last.find(key);
    if (before == last.end() || *before != value) patch[key] = value;
  }
  for (const auto& [key, value] : last.items()) {
    if (!now.contains(key)) patch[key] = nullptr;
  }
  return patch;
}

}  // namespace spmscan::rpc
