// bench_figure.hpp: one JSON line per figure (value beside its same-run baseline) for the
// accuracy benches, and must() for their set-up steps.
#pragma once

#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "model/result.hpp"

namespace spmscan::bench {

/// Prints {"name", "value", "unit", "baseline", "baseline_name", extra…} on one line.
inline void report(const std::string& name, double value, const std::string& unit, double baseline,
                   const std::string& baseline_name,
                   const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json j{{"name", name},
                   {"value", value},
                   {"unit", unit},
                   {"baseline", baseline},
                   {"baseline_name", baseline_name}};
  for (const auto& [k, v] : extra.items())
    j[k] = v;
  std::cout << j.dump() << std::endl;
}

/// The value of a set-up step, or the step's error on stderr and exit(1): a bench that cannot
/// build its case has no figure to print.
template <class T>
T must(Result<T> r, const std::string& what) {
  if (!r) {
    std::cerr << "bench: " << what << ": " << r.error().message() << "\n";
    std::exit(1);
  }
  return std::move(r.value());
}

}  // namespace spmscan::bench
