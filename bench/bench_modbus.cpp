// bench_modbus.cpp: the Modbus driver's set-point rate and round trip on loopback against a
// pymodbus TCP server, beside a bare libmodbus write loop against the same server (baseline).
//
//   bench_modbus <tests/drivers/modbus_server.py>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <modbus.h>

#include "bench_figure.hpp"
#include "drivers/modbus_driver.hpp"

namespace {

using spmscan::bench::must;
using spmscan::bench::report;
using Clock = std::chrono::steady_clock;

constexpr int kPort = 15702;
constexpr int kSamples = 6000;  // per run
constexpr int kRuns = 3;        // medians of these

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

pid_t start_server(const std::string& script, const std::string& ready) {
  std::filesystem::remove(ready);
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    execl("/usr/bin/python3", "/usr/bin/python3", script.c_str(), "--tcp",
          std::to_string(kPort).c_str(), "--ready", ready.c_str(), nullptr);
    _exit(127);
  }
  for (int i = 0; i < 2000 && !std::filesystem::exists(ready); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return pid;
}

double quantile(std::vector<double> v, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double median(std::vector<double> v) {
  return quantile(std::move(v), 0.5);
}

struct Run {
  double rate = 0, p50 = 0, p99 = 0;
};

// The server alone: write_registers of three registers back to back, as fast as it answers.
Run bare_loop() {
  modbus_t* c = modbus_new_tcp("127.0.0.1", kPort);
  modbus_set_slave(c, 1);
  if (modbus_connect(c) < 0) {
    std::fprintf(stderr, "bench_modbus: connect: %s\n", modbus_strerror(errno));
    std::exit(1);
  }
  std::vector<double> rtt;
  std::uint16_t w[3] = {0, 0, 0};
  const auto t0 = Clock::now();
  for (int i = 0; i < kSamples; ++i) {
    w[0] = static_cast<std::uint16_t>(i);
    const auto t = Clock::now();
    modbus_write_registers(c, 0, 3, w);
    rtt.push_back(seconds(Clock::now() - t));
  }
  Run r{kSamples / seconds(Clock::now() - t0), quantile(rtt, 0.5), quantile(rtt, 0.99)};
  modbus_close(c);
  modbus_free(c);
  return r;
}

// The driver: blocks of 64 samples queued as fast as the ring takes them, at a declared rate
// far above what the bus can do (so the bus, not the pacing, limits), or at `rate_hz`.
Run driver_run(double rate_hz) {
  spmscan::ModbusDriver d;
  const nlohmann::json ch = {{"min_V", -10}, {"max_V", 10}};
  nlohmann::json x = ch, y = ch, z = ch;
  x["address"] = 0;
  y["address"] = 1;
  z["address"] = 2;
  const nlohmann::json o = {
      {"transport", {{"type", "tcp"}, {"host", "127.0.0.1"}, {"port", kPort}}},
      {"channels", {{"x", x}, {"y", y}, {"z", z}}},
      {"update_rate_hz", rate_hz}};
  must(d.configure(o, rate_hz), "configure");
  if (d.activate() != spmscan::DriverCode::kOk) {
    std::fprintf(stderr, "bench_modbus: %s\n", d.last_error().c_str());
    std::exit(1);
  }
  constexpr std::size_t kBlock = 64;
  std::array<std::vector<double>, 3> v;
  for (auto& c : v)
    c.assign(kBlock, 0.0);
  spmscan::OutputBlock b;
  b.sample_rate_hz = rate_hz;
  for (int c = 0; c < 3; ++c)
    b.volts[c] = v[c];
  const auto t0 = Clock::now();
  for (std::uint64_t first = 0; first < kSamples;) {
    for (std::size_t i = 0; i < kBlock; ++i)
      v[0][i] = static_cast<double>((first + i) % 20) - 10;
    b.first_sample = first;
    if (d.write(b) == spmscan::DriverCode::kOk)
      first += kBlock;
    else
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  while (d.queued_samples() > 0)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  const double t = seconds(Clock::now() - t0);
  Run r{static_cast<double>(d.link_status().written) / t, d.round_trip_quantile(0.5),
        d.round_trip_quantile(0.99)};
  d.deactivate();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_modbus tests/drivers/modbus_server.py\n");
    return 2;
  }
  const std::string ready = "/tmp/bench_modbus_ready." + std::to_string(getpid());
  const pid_t server = start_server(argv[1], ready);
  std::vector<double> br, bp50, bp99, dr, dp50, dp99, paced;
  for (int i = 0; i < kRuns; ++i) {
    const Run b = bare_loop();
    const Run d = driver_run(spmscan::modbus::kMaxUpdateRateHz);
    const Run p = driver_run(spmscan::modbus::kDefaultUpdateRateHz);
    br.push_back(b.rate), bp50.push_back(b.p50), bp99.push_back(b.p99);
    dr.push_back(d.rate), dp50.push_back(d.p50), dp99.push_back(d.p99);
    paced.push_back(p.rate);
  }
  kill(server, SIGTERM);
  waitpid(server, nullptr, 0);
  std::filesystem::remove(ready);
  const nlohmann::json extra = {{"axes", 3},
                                {"samples", kSamples},
                                {"runs", kRuns},
                                {"server", "pymodbus 3.0 TCP, loopback"}};
  report("modbus_tcp_setpoint_rate", median(dr), "samples/s per axis", median(br),
         "bare libmodbus write_registers loop", extra);
  report("modbus_tcp_round_trip_p50", median(dp50) * 1e6, "us", median(bp50) * 1e6,
         "bare libmodbus write_registers loop", extra);
  report("modbus_tcp_round_trip_p99", median(dp99) * 1e6, "us", median(bp99) * 1e6,
         "bare libmodbus write_registers loop", extra);
  report("modbus_tcp_paced_rate", median(paced), "samples/s per axis",
         spmscan::modbus::kDefaultUpdateRateHz, "the declared update_rate_hz", extra);
  return 0;
}
