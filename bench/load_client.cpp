// load_client.cpp: the client side of bench/load.sh beside bench_daemon — status.get round
// trips of 1, 16 and 64 closed-loop clients, a subscriber that never reads (and how soon spmscand
// drops it), the engine's overruns and wake-up latency of a loaded run against an unloaded one, and
// the soak's per-minute samples, as JSON lines.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/e2e/rpc_client.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

int usage() {
  std::cerr << "usage: load_client rtt SOCKET SECONDS REPEATS LABEL\n"
               "       load_client stall SOCKET RATE_HZ TIMEOUT_S\n"
               "       load_client latency UNLOADED_BEFORE UNLOADED_AFTER LOADED_BEFORE "
               "LOADED_AFTER LABEL\n"
               "       load_client sample SOCKET PID ELAPSED_S\n"
               "       load_client figure NAME VALUE UNIT BASELINE BASELINE_NAME STATISTIC\n"
               "(the *_BEFORE/*_AFTER files: status.get results saved by bench_daemon call)\n";
  return 2;
}

// The same line as bench_daemon's figures (bench/bench_report.hpp's fields).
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

// `stall`: connects, subscribes at `rate_hz` and never reads a byte; waits (poll for the hang-up
// only) until spmscand closes the connection or `timeout_s` passes. Prints whether and when it
// was dropped and how much it had left unread in its socket.
int stall(const std::string& socket, double rate_hz, double timeout_s) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket.c_str(), sizeof addr.sun_path - 1);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::cerr << "load_client: connect " << socket << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  const std::string req = json{{"jsonrpc", "2.0"},
                               {"id", 1},
                               {"method", "status.subscribe"},
                               {"params", {{"rate_hz", rate_hz}}}}
                              .dump() +
                          "\n";
  if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) {
    std::cerr << "load_client: send: " << std::strerror(errno) << "\n";
    return 1;
  }
  const auto t0 = Clock::now();
  const auto end = t0 + std::chrono::duration<double>(timeout_s);
  bool dropped = false;
  while (Clock::now() < end) {
    pollfd p{fd, 0, 0};  // no POLLIN: only the hang-up is reported
    if (::poll(&p, 1, 50) > 0 && (p.revents & (POLLHUP | POLLERR))) {
      dropped = true;
      break;
    }
  }
  const double after = std::chrono::duration<double>(Clock::now() - t0).count();
  // Now read what was left unread (only after the drop, or at the timeout).
  std::size_t bytes = 0, lines = 0;
  char chunk[65536];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, dropped ? 1000 : 0) <= 0) break;
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) break;
    bytes += static_cast<std::size_t>(n);
    for (ssize_t k = 0; k < n; ++k)
      lines += chunk[k] == '\n';
  }
  ::close(fd);
  std::cout << json{{"dropped", dropped},
                    {"after_s", after},
                    {"unread_bytes", bytes},
                    {"unread_lines", lines},
                    {"rate_hz", rate_hz}}
                   .dump()
            << "\n";
  return 0;
}

// A connected Unix stream socket, or -1 (the reason on stderr).
int connect_unix(const std::string& socket) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, socket.c_str(), sizeof addr.sun_path - 1);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    std::cerr << "load_client: connect " << socket << ": " << std::strerror(errno) << "\n";
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}

// Round trips (µs, sorted) of `clients` connections each calling status.get back to back (closed
// loop) for `seconds`. The reply line is read, not parsed: the client's own JSON work would
// compete with the daemon for the same cores. Empty when a client failed.
std::vector<double> round_trips(const std::string& socket, int clients, double seconds) {
  std::vector<std::vector<double>> per(clients);
  std::atomic<int> failed{0};
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (int k = 0; k < clients; ++k) {
    threads.emplace_back([&, k] {
      const int fd = connect_unix(socket);
      if (fd < 0) {
        ++failed;
        return;
      }
      per[k].reserve(1 << 16);
      std::string in;
      char chunk[16384];
      for (long id = 1; Clock::now() < end; ++id) {
        const std::string req =
            R"({"jsonrpc":"2.0","method":"status.get","id":)" + std::to_string(id) + "}\n";
        const auto t0 = Clock::now();
        if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) {
          ++failed;
          break;
        }
        std::size_t nl;
        while ((nl = in.find('\n')) == std::string::npos) {
          const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
          if (n <= 0) {
            ++failed;
            ::close(fd);
            return;
          }
          in.append(chunk, static_cast<std::size_t>(n));
        }
        const auto t1 = Clock::now();
        // The reply to this call: {"id":<id>,"jsonrpc":"2.0","result":…}.
        if (in.rfind("{\"id\":" + std::to_string(id) + ",", 0) != 0 ||
            in.find("\"result\":") >= nl) {
          ++failed;
          break;
        }
        in.erase(0, nl + 1);
        per[k].push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      ::close(fd);
    });
  }
  for (auto& t : threads)
    t.join();
  if (failed) {
    std::cerr << "load_client: " << failed << " of " << clients << " clients failed\n";
    return {};
  }
  std::vector<double> all;
  for (const auto& v : per)
    all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  return all;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1));
  return sorted[k];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// `rtt`: status.get round-trip p50 and p99 with 1, 16 and 64 closed-loop clients, `repeats`
// rounds of `seconds` each per client count (interleaved, so that every round has its own
// one-client baseline); the medians of the rounds, each with the one-client median of the run.
int rtt(const std::string& socket, double seconds, int repeats, const std::string& label) {
  const int counts[] = {1, 16, 64};
  std::vector<double> p50[3], p99[3];
  std::size_t calls[3] = {};
  for (int r = 0; r < repeats; ++r) {
    for (int k = 0; k < 3; ++k) {
      const auto t = round_trips(socket, counts[k], seconds);
      if (t.empty()) return 1;
      p50[k].push_back(quantile(t, 0.5));
      p99[k].push_back(quantile(t, 0.99));
      calls[k] += t.size();
    }
  }
  const double one50 = median(p50[0]), one99 = median(p99[0]);
  for (int k = 0; k < 3; ++k) {
    const std::string tag = std::to_string(counts[k]) + (counts[k] == 1 ? " client" : " clients") +
                            " in closed loop, " + label;
    const std::string stat = "median of " + std::to_string(repeats) + " rounds of " +
                             json(seconds).dump() + " s (" + std::to_string(calls[k]) + " calls)";
    figure("API status.get round trip p50, " + tag, median(p50[k]), "us", one50,
           "one client alone p50, same run", "p50, " + stat);
    figure("API status.get round trip p99, " + tag, median(p99[k]), "us", one99,
           "one client alone p99, same run", "p99, " + stat);
  }
  return 0;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Wake-up latency counts accumulated between two status.get results, in 1 µs bins (the sparse
// wake_latency.bins of docs/api.md made dense), the overflow beyond range_us as the last entry.
std::vector<double> counts_between(const json& before, const json& after) {
  auto dense = [](const json& w) {
    std::vector<double> c(w.at("range_us").get<std::size_t>() + 1, 0.0);
    for (const json& b : w.at("bins"))
      c.at(b.at(0).get<std::size_t>()) += b.at(1).get<double>();
    c.back() += w.at("overflow").get<double>();
    return c;
  };
  auto a = dense(after.at("wake_latency"));
  const auto b = dense(before.at("wake_latency"));
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    a[k] -= b[k];
  return a;
}

// The 1 µs bin holding quantile q (bench_daemon reads the histogram the same way); the range
// (the overflow's lower edge) when it lies beyond the bins.
double bin_quantile(const std::vector<double>& counts, double q) {
  double total = 0;
  for (double c : counts)
    total += c;
  double acc = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    acc += counts[k];
    if (acc >= q * total) return static_cast<double>(k);
  }
  return static_cast<double>(counts.size() - 1);
}

double delta(const json& before, const json& after, const char* key) {
  return after.at(key).get<double>() - before.at(key).get<double>();
}

// `latency`: overruns, underruns and wake-up latency percentiles of the loaded window against the
// unloaded one (each the difference of two status.get results of its own daemon run).
int latency(const std::string& ub, const std::string& ua, const std::string& lb,
            const std::string& la, const std::string& label) {
  const json u0 = read_json(ub), u1 = read_json(ua), l0 = read_json(lb), l1 = read_json(la);
  const std::string base = "unloaded run, same script";
  const double wakes = delta(l0, l1, "heartbeat");
  figure("RT overruns, " + label, delta(l0, l1, "overruns"), "periods", delta(u0, u1, "overruns"),
         base, "count in the window of " + std::to_string(static_cast<long>(wakes)) + " periods");
  figure("output underruns, " + label, delta(l0, l1, "underrun_samples"), "samples",
         delta(u0, u1, "underrun_samples"), base, "count in the window");
  const auto lc = counts_between(l0, l1), uc = counts_between(u0, u1);
  for (const auto& [q, name] : {std::pair{0.5, "p50"}, {0.99, "p99"}, {0.999, "p99.9"}})
    figure("engine wake-up latency " + std::string(name) + ", " + label, bin_quantile(lc, q), "us",
           bin_quantile(uc, q), base, "1 µs bins (a quantile in the overflow: its lower edge)");
  figure("engine wake-up latency max, " + label, l1.at("wake_latency").at("max_us").get<double>(),
         "us", u1.at("wake_latency").at("max_us").get<double>(), base,
         "max since the daemon started (warm-up included)");
  std::cerr << "load_client: sched_fifo=" << l1.value("sched_fifo", false)
            << " memory_locked=" << l1.value("memory_locked", false)
            << " state=" << l1.value("state", "") << " fault=" << l1.value("fault", json()).dump()
            << "\n";
  return 0;
}

// A field of /proc/PID/status in kB ("VmRSS"), or -1.
long proc_kb(int pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  return -1;
}

// `sample`: one soak line — RSS, open descriptors, threads and the engine's counters.
int sample(const std::string& socket, int pid, double elapsed_s) {
  spmscan::e2e::RpcClient c;
  json st;
  if (c.connect(socket)) {
    const json r = c.call("status.get");
    if (r.contains("result")) st = r["result"];
  }
  std::size_t fds = 0;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++fds;
  json line{{"t_s", elapsed_s},
            {"rss_kB", proc_kb(pid, "VmRSS")},
            {"hwm_kB", proc_kb(pid, "VmHWM")},
            {"threads", proc_kb(pid, "Threads")},
            {"fds", fds},
            {"answered", st.is_object()}};
  if (st.is_object()) {
    line["overruns"] = st.value("overruns", -1);
    line["underrun_samples"] = st.value("underrun_samples", -1);
    line["wake_max_us"] = st["wake_latency"].value("max_us", -1.0);
    line["state"] = st.value("state", "");
    line["fault"] = st["fault"].value("latched", false);
    line["frame"] = st["scan"].value("frame", -1);
  }
  std::cout << line.dump() << "\n";
  return st.is_object() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 5 && a[0] == "rtt") return rtt(a[1], std::stod(a[2]), std::stoi(a[3]), a[4]);
    if (a.size() == 4 && a[0] == "stall") return stall(a[1], std::stod(a[2]), std::stod(a[3]));
    if (a.size() == 6 && a[0] == "latency") return latency(a[1], a[2], a[3], a[4], a[5]);
    if (a.size() == 4 && a[0] == "sample") return sample(a[1], std::stoi(a[2]), std::stod(a[3]));
    if (a.size() == 7 && a[0] == "figure") {
      figure(a[1], std::stod(a[2]), a[3], std::stod(a[4]), a[5], a[6]);
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "load_client: " << e.what() << "\n";
    return 1;
  }
  return usage();
}
