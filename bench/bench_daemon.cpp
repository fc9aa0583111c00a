// bench_daemon.cpp: the client side of bench/daemon_bench.sh — API round trips under concurrent
// clients, the engine's wake-up latency histogram beside cyclictest's, and emergency-stop latency
// beside a heavy request, as JSON figures.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "estop_latency.hpp"
#include "rt/latency_histogram.hpp"
#include "tests/e2e/rpc_client.hpp"

namespace {

using nlohmann::json;
using spmscan::e2e::RpcClient;
using Clock = std::chrono::steady_clock;

int usage() {
  std::cerr
      << "usage: bench_daemon call SOCKET METHOD [PARAMS_JSON]\n"
         "       bench_daemon rtt SOCKET CLIENTS SECONDS\n"
         "       bench_daemon latency STATUS_JSON LABEL CYCLICTEST_OUTPUT\n"
         "       bench_daemon underruns SOCKET LABEL\n"
         "       bench_daemon estop SOCKET REPEATS   (scanning daemon, max_line_bytes ≥ 8 MB)\n"
         "       bench_daemon config BASE_JSON PATCH_JSON   (RFC 7386 merge patch)\n";
  return 2;
}

void figure(const std::string& name, double value, const std::string& unit, double baseline,
            const std::string& baseline_name, const std::string& statistic) {
  std::cout << json{{"name", name},
                    {"value", value},
                    {"unit", unit},
                    {"baseline", baseline},
                    {"baseline_name", baseline_name},
                    {"ratio", baseline != 0 ? value / baseline : 0.0},
                    {"statistic", statistic}}
                   .dump()
            << "\n";
}

// The q-quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const std::size_t i = std::min(sorted.size() - 1, static_cast<std::size_t>(q * sorted.size()));
  return sorted[i];
}

// `call`: one request; prints the result (or the error) and fails on an error.
int call(const std::string& socket, const std::string& method, const std::string& params) {
  RpcClient c;
  if (!c.connect(socket)) {
    std::cerr << c.error() << "\n";
    return 1;
  }
  const json p = params.empty() ? json(nullptr) : json::parse(params);
  const json r = c.call(method, p);
  if (!r.is_object() || !r.contains("result")) {
    std::cerr << method << ": " << (r.is_null() ? c.error() : r.dump()) << "\n";
    return 1;
  }
  std::cout << r["result"].dump() << "\n";
  return 0;
}

// Round-trip times (µs) of status.get calls by `clients` connections, each calling back to back
// for `seconds`.
std::vector<double> round_trips(const std::string& socket, int clients, double seconds) {
  std::vector<std::vector<double>> per(clients);
  std::vector<std::thread> threads;
  std::atomic<int> failed{0};
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (int k = 0; k < clients; ++k) {
    threads.emplace_back([&, k] {
      RpcClient c;
      if (!c.connect(socket)) {
        ++failed;
        return;
      }
      while (Clock::now() < end) {
        const auto t0 = Clock::now();
        const json r = c.call("status.get");
        const auto t1 = Clock::now();
        if (!r.contains("result")) {
          ++failed;
          return;
        }
        per[k].push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    });
  }
  for (auto& t : threads)
    t.join();
  std::vector<double> all;
  for (const auto& v : per)
    all.insert(all.end(), v.begin(), v.end());
  if (failed) std::cerr << "bench_daemon: " << failed << " clients failed\n";
  std::sort(all.begin(), all.end());
  return all;
}

// `rtt`: p50 and p99 with `clients` concurrent clients, against one client alone.
int rtt(const std::string& socket, int clients, double seconds) {
  const auto one = round_trips(socket, 1, seconds / 4);
  const auto many = round_trips(socket, clients, seconds);
  if (one.empty() || many.empty()) return 1;
  const std::string tag = std::to_string(clients) + " concurrent clients while scanning";
  figure("API status.get round trip p50, " + tag, quantile(many, 0.5), "us", quantile(one, 0.5),
         "one client alone p50", "p50 of " + std::to_string(many.size()) + " calls");
  figure("API status.get round trip p99, " + tag, quantile(many, 0.99), "us", quantile(one, 0.99),
         "one client alone p99", "p99 of " + std::to_string(many.size()) + " calls");
  return 0;
}

// The engine's histogram from a status.get result: wake_latency.bins as [late_us, count] pairs
// in 1 µs bins, its overflow and max (docs/api.md).
spmscan::rt::LatencyCounts engine_counts(const json& st) {
  const json& w = st.at("wake_latency");
  spmscan::rt::LatencyCounts c;
  for (const json& b : w.at("bins")) {
    const auto us = b.at(0).get<std::size_t>();
    if (us < c.bins.size()) c.bins[us] += b.at(1).get<std::uint64_t>();
  }
  c.overflow = w.at("overflow").get<std::uint64_t>();
  c.max_us = w.at("max_us").get<std::uint64_t>();
  return c;
}

// cyclictest -q -h RANGE output, one thread: "UUUUUU CCCCCC" per 1 µs bin (latencies of U µs,
// truncated, as the engine bins them), then "# Total:", "# Min/Avg/Max Latencies: …",
// "# Histogram Overflows: N" (latencies beyond RANGE, in no bin) and "# Histogram Overflow at
// cycle number:" with a "# Thread 0: …" list of cycles (not counts). Bins beyond the engine's
// range count as its overflow.
bool cyclictest_counts(const std::string& path, spmscan::rt::LatencyCounts* c) {
  std::ifstream in(path);
  if (!in) return false;
  *c = {};
  bool any = false;
  auto field = [](const std::string& line, const std::string& key, std::uint64_t* v) {
    if (line.rfind(key, 0) != 0) return false;
    std::istringstream l(line.substr(key.size()));
    return static_cast<bool>(l >> *v);
  };
  for (std::string line; std::getline(in, line);) {
    std::uint64_t v = 0;
    if (field(line, "# Max Latencies:", &v)) c->max_us = v;
    if (field(line, "# Histogram Overflows:", &v)) c->overflow += v;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream l(line);
    std::uint64_t us = 0, count = 0;
    if (!(l >> us >> count)) continue;
    (us < c->bins.size() ? c->bins[us] : c->overflow) += count;
    any = true;
  }
  return any;
}

// `latency`: the engine's wake-up latency p50/p99/p99.9/max (a status.get result saved by
// `call`) beside cyclictest's at the same priority and interval, both in 1 µs bins.
int latency(const std::string& status_path, const std::string& label, const std::string& ct_path) {
  std::ifstream in(status_path);
  const json st = json::parse(in);
  const spmscan::rt::LatencyCounts engine = engine_counts(st);
  spmscan::rt::LatencyCounts ct;
  if (!cyclictest_counts(ct_path, &ct)) {
    std::cerr << "bench_daemon: no cyclictest histogram in " << ct_path << "\n";
    return 1;
  }
  const std::string stat = "1 µs bins, " + std::to_string(engine.total()) + " engine wake-ups, " +
                           std::to_string(ct.total()) + " cyclictest cycles";
  for (const auto& [q, name] : {std::pair{0.5, "p50"}, {0.99, "p99"}, {0.999, "p99.9"}}) {
    figure("engine wake-up latency " + std::string(name) + ", " + label, engine.quantile_us(q),
           "us", ct.quantile_us(q),
           std::string("cyclictest ") + name + ", same priority and interval", stat);
  }
  figure("engine wake-up latency max, " + label, static_cast<double>(engine.max_us), "us",
         static_cast<double>(ct.max_us), "cyclictest max", "max");
  std::cerr << "bench_daemon: " << label << " engine sched_fifo=" << st.value("sched_fifo", false)
            << " overruns=" << st.value("overruns", 0) << " overflow=" << engine.overflow
            << " (cyclictest " << ct.overflow << ", beyond " << spmscan::rt::kLatencyRangeUs
            << " µs: a quantile there is the max)\n";
  return 0;
}

// `underruns`: the samples the output lacked so far, against the samples rendered.
int underruns(const std::string& socket, const std::string& label) {
  RpcClient c;
  if (!c.connect(socket)) {
    std::cerr << c.error() << "\n";
    return 1;
  }
  const json s = c.call("status.get");
  if (!s.contains("result")) {
    std::cerr << "status.get: " << s.dump() << "\n";
    return 1;
  }
  const json& st = s["result"];
  figure("output underruns, " + label, st.at("underrun_samples").get<double>(), "samples",
         st.at("samples").get<double>(), "samples rendered in the run", "count");
  std::cerr << "bench_daemon: " << label << " overruns=" << st.value("overruns", 0)
            << " sched_fifo=" << st.value("sched_fifo", false)
            << " memory_locked=" << st.value("memory_locked", false)
            << " state=" << st.value("state", "") << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() >= 3 && a[0] == "call") return call(a[1], a[2], a.size() > 3 ? a[3] : "");
    if (a.size() == 4 && a[0] == "rtt") return rtt(a[1], std::stoi(a[2]), std::stod(a[3]));
    if (a.size() == 4 && a[0] == "latency") return latency(a[1], a[2], a[3]);
    if (a.size() == 3 && a[0] == "underruns") return underruns(a[1], a[2]);
    if (a.size() == 3 && a[0] == "estop") {
      return spmscan::bench::estop_latency(a[1], std::stoi(a[2]), figure);
    }
    if (a.size() == 3 && a[0] == "config") {
      std::ifstream in(a[1]);
      json base = json::parse(in);
      base.merge_patch(json::parse(a[2]));
      std::cout << base.dump(2) << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_daemon: " << e.what() << "\n";
    return 1;
  }
  return usage();
}
