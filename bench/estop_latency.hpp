// estop_latency.hpp: emergency-stop latency beside a heavy request — bench_daemon's `estop`.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/e2e/heavy_request.hpp"
#include "tests/e2e/rpc_client.hpp"

namespace spmscan::bench {

/// Prints one figure: name, value, unit, baseline, baseline name, statistic.
using FigureSink = std::function<void(const std::string&, double, const std::string&, double,
                                      const std::string&, const std::string&)>;

/// One emergency stop of a scanning daemon: ms to its reply and ms to status parked (fault);
/// then fault.reset and scan.start again. Negative times on failure.
inline std::pair<double, double> one_stop(e2e::RpcClient& c) {
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
  };
  const auto t0 = Clock::now();
  const nlohmann::json r = c.call("emergency_stop", nullptr, std::chrono::seconds(60));
  const auto t1 = Clock::now();
  if (!r.contains("result")) return {-1, -1};
  for (;;) {
    const nlohmann::json s = c.call("status.get", nullptr, std::chrono::seconds(60));
    if (!s.contains("result")) return {-1, -1};
    if (s["result"].value("state", "") == "fault" && s["result"]["outputs"].value("parked", false))
      break;
  }
  const auto t2 = Clock::now();
  for (int i = 0; i < 1000 && !c.call("fault.reset").contains("result"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  c.call("scan.start");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // scanning again, away from park
  return {ms(t1 - t0), ms(t2 - t0)};
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// `estop`: `repeats` emergency stops of a scanning daemon with another client's heavy request
/// (a 200000-point model.fit) running, against the same without it; medians, in ms.
inline int estop_latency(const std::string& socket, int repeats, const FigureSink& figure) {
  e2e::RpcClient c, heavy;
  if (!c.connect(socket) || !heavy.connect(socket)) {
    std::cerr << "bench_daemon estop: " << c.error() << heavy.error() << "\n";
    return 1;
  }
  const std::string fit = e2e::heavy_fit_request(200000, 1);
  std::vector<double> reply_base, park_base, reply_heavy, park_heavy;
  for (int k = 0; k < repeats; ++k) {
    const auto [r0, p0] = one_stop(c);
    reply_base.push_back(r0);
    park_base.push_back(p0);
    const auto sent = std::chrono::steady_clock::now();
    if (!heavy.send_line(fit)) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the fit is under way
    const auto [r1, p1] = one_stop(c);
    const auto fit_reply = heavy.read_line(std::chrono::seconds(600));
    const double fit_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
    if (!fit_reply || r0 < 0 || r1 < 0) {
      std::cerr << "bench_daemon estop: a call failed: " << c.error() << heavy.error() << "\n";
      return 1;
    }
    std::cerr << "bench_daemon estop: repeat " << k << ": reply " << r1 << " ms, parked " << p1
              << " ms beside a fit of " << fit_ms << " ms; alone " << r0 << ", " << p0 << " ms\n";
    reply_heavy.push_back(r1);
    park_heavy.push_back(p1);
  }
  const std::string stat = "median of " + std::to_string(repeats);
  figure("emergency_stop reply beside a heavy request (200000-point model.fit)",
         median(reply_heavy), "ms", median(reply_base), "emergency_stop reply alone", stat);
  figure("emergency_stop to status parked beside a heavy request (200000-point model.fit)",
         median(park_heavy), "ms", median(park_base), "emergency_stop to parked alone", stat);
  return 0;
}

}  // namespace spmscan::bench
