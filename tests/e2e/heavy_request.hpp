// heavy_request.hpp: a request that keeps spmscand's request worker busy for seconds — model.fit
// of many points with n chosen by BIC — for the control-path tests and bench.
#pragma once

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace spmscan::e2e {

/// One model.fit request line of `points` points of a 5-cycle hysteretic loop (≈ 13 bytes a
/// point: raise api.max_line_bytes for 200000), its cost whatever the frame range check costs.
inline std::string heavy_fit_request(int points, int id) {
  std::ostringstream drive, disp;
  drive.precision(6);
  disp.precision(6);
  for (int i = 0; i < points; ++i) {
    const double t = 10.0 * std::numbers::pi * i / points;
    const double v = 100.0 * std::sin(t);
    drive << (i ? "," : "") << v;
    disp << (i ? "," : "") << 3.0 * v - 40.0 * std::cos(t);
  }
  return R"({"jsonrpc":"2.0","method":"model.fit","id":)" + std::to_string(id) +
         R"(,"params":{"axis":"x","n":0,"drive_V":[)" + drive.str() + "],\"displacement_nm\":[" +
         disp.str() + "]}}";
}

}  // namespace spmscan::e2e
