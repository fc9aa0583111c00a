// client_print.cpp: flattening JSON results into aligned lines; the progress bar.
#include "client_print.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace spmscan::cli {

using nlohmann::json;

namespace {

bool scalar(const json& v) {
  return v.is_primitive();
}

}  // namespace

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array() && std::all_of(v.begin(), v.end(), scalar)) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      s += (i ? ", " : "") + value_text(v[i]);
    return s + "]";
  }
  return v.dump();
}

std::vector<std::pair<std::string, std::string>> flatten(const json& v, const std::string& prefix) {
  std::vector<std::pair<std::string, std::string>> out;
  if (v.is_object() && !v.empty()) {
    for (const auto& [key, child] : v.items()) {
      auto sub = flatten(child, prefix.empty() ? key : prefix + "." + key);
      out.insert(out.end(), sub.begin(), sub.end());
    }
  } else if (v.is_array() && !v.empty() && !std::all_of(v.begin(), v.end(), scalar)) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      auto sub = flatten(v[i], prefix + "[" + std::to_string(i) + "]");
      out.insert(out.end(), sub.begin(), sub.end());
    }
  } else {
    out.emplace_back(prefix, value_text(v));
  }
  return out;
}

std::string aligned_lines(const json& v) {
  const auto rows = flatten(v);
  std::size_t width = 0;
  for (const auto& [key, text] : rows)
    width = std::max(width, key.size());
  std::string s;
  for (const auto& [key, text] : rows)
    s += key + std::string(width - key.size() + 2, ' ') + text + "\n";
  return s;
}

void print_result(const json& result, bool as_json, std::ostream& out) {
  if (as_json) {
    out << result.dump(2) << "\n";
  } else if (result.is_null() || result == json(true)) {
    out << "ok\n";
  } else if (result.is_primitive()) {
    out << value_text(result) << "\n";
  } else {
    out << aligned_lines(result);
  }
}

std::string progress_line(double fraction, std::uint64_t frame, std::uint64_t line, int width) {
  const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  const int filled = static_cast<int>(std::lround(f * width));
  char pct[16];
  std::snprintf(pct, sizeof pct, "%5.1f %%", 100.0 * f);
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(width - filled), '.') + "] " + pct + "  frame " +
         std::to_string(frame) + "  line " + std::to_string(line);
}

}  // namespace spmscan::cli
