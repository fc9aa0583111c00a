// test_output_safety.cpp: property test — random sequences of real API commands on an offline
// engine never drive an output beyond its limits or its slew rate, and every fault parks in time.
//
// The engine runs offline (Engine::start_offline + step): the RT period function on this thread,
// on a simulated clock, so 10^5 steps render quickly and deterministically (fixed seeds). The
// driver is the null driver's declaration (its channels, FIFO depth) with a FIFO emulated on the
// engine's simulated clock and a checker of every written sample:
//  - within the hard limits, and within the limits.set ones once slewed: a narrowed bound moves
//    at the channel's slew from the bound in force when the snapshot is taken (the engine's rule);
//  - |Δ| between consecutive output samples ≤ slew_V_per_s / sample_rate_hz of the limits in force;
//  - after every latched fault, every output is at park at an output time within
//    max |V − park| / slew + (samples in the FIFO) / fs + one period of the fault's origin (the
//    emergency_stop request; the period that latched any other fault).
// Faults are also injected: a driver write that fails (kDeviceError, the block not output), a
// run of full-queue writes (kQueueFull, dropped blocks), and a starved RT thread (Engine::stall,
// past underrun_fault_s).
// Random frames stay modest (≤ 48 × 24 pixels). Every setter (accepted or refused by range)
// costs one range check, which today renders two frames at a reduced rate on this thread
// (≈ 5–10 ms): that, not the engine (≈ 3 µs a period offline), sets this test's run time.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>

#include "drivers/fifo_clock.hpp"
#include "drivers/null_driver.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

/// The null driver's declaration with its FIFO on the engine's clock, checking every sample.
class CheckingDriver final : public Driver {
 public:
  std::function<std::int64_t()> now;  ///< the engine's (simulated) clock

  Result<DriverInfo> configure(const json& options, double fs) override {
    auto info = null_.configure(options, fs);
    if (!info) return info;
    info_ = info.value();
    fs_ = fs;
    fifo_.configure(fs, info_.fifo_samples);
    return info;
  }
  DriverCode activate() override {
    fifo_.start();
    active_ = true;
    return DriverCode::kOk;
  }
  DriverCode deactivate() override {
    active_ = false;
    return DriverCode::kOk;
  }
  std::uint32_t queued_samples() const noexcept override { return fifo_.queued_at(now()); }
  bool true_position(double*, double*) const noexcept override { return false; }
  std::string last_error() const override { return "injected by the property test"; }

  DriverCode write(const OutputBlock& b) noexcept override {
    if (!active_) return DriverCode::kNotActive;
    const std::size_t n = b.volts[0].size();
    const std::int64_t t = now();
    if (fail_writes_ > 0) {  // injected: the device failed, nothing was output
      --fail_writes_;
      return refused(DriverCode::kDeviceError, t);
    }
    if (full_writes_ > 0) {  // injected: the I/O queue is full, the block is dropped
      --full_writes_;
      return refused(DriverCode::kQueueFull, t);
    }
    if (!fifo_.fits(n, t)) return refused(DriverCode::kQueueFull, t);
    const std::uint32_t q = fifo_.queued_at(t);
    const bool dry = fifo_.commit(n, t);
    take_limits();
    for (std::size_t i = 0; i < n; ++i) {
      const double t_out = static_cast<double>(t) * 1e-9 + static_cast<double>(q + i) / fs_;
      bool parked = true;
      for (int c = 0; c < kChannels; ++c) {
        check(c, b.volts[c][i], t_out);
        parked = parked && b.volts[c][i] == limits_.channel[c].park_V;
      }
      if (parked && park_due_ > 0) {
        if (t_out > park_due_ + 1e-9) {
          ADD_FAILURE() << "parked at " << t_out << " s, " << (t_out - park_due_)
                        << " s after the bound (fault at " << fault_at_
                        << " s)\n  after: " << trail;
        }
        worst_park_margin_ = std::min(worst_park_margin_, park_due_ - t_out);
        park_due_ = 0;
      }
      ++samples_;
    }
    return dry ? DriverCode::kUnderrun : DriverCode::kOk;
  }

  /// The limits the next rendered block is made with (the snapshot the engine takes next).
  void next_limits(const engine::Limits& l) {
    pending_ = l;
    has_pending_ = true;
  }
  void start(const engine::Limits& hard) {  ///< hard limits; outputs start at park
    hard_ = limits_ = hard;
    for (int c = 0; c < kChannels; ++c) {
      prev_[c] = hard.channel[c].park_V;
      lo_[c] = hard.channel[c].min_V;
      hi_[c] = hard.channel[c].max_V;
    }
  }
  /// A fault latched at output time origin_s with this many samples in the FIFO: every output
  /// must reach park by the bound. A block refused later (the driver's doing) re-arms it.
  void expect_park(double origin_s, std::uint32_t queued, double period_s) {
    if (park_due_ > 0) return;  // the earlier fault's bound is the tighter one
    period_s_ = period_s;
    arm(origin_s, queued);
  }
  /// The RT thread was starved until t_s: the engine could not render, so a pending park's
  /// bound runs again from there.
  void starved_until(double t_s) {
    if (park_due_ > 0) arm(t_s, fifo_.queued_at(static_cast<std::int64_t>(t_s * 1e9)));
  }
  bool park_pending() const { return park_due_ > 0; }
  double park_due() const { return park_due_; }
  double last(int c) const { return prev_[c]; }  ///< the last sample written on channel c

  void fail_next_writes(int n) { fail_writes_ = n; }  ///< inject kDeviceError
  void fill_next_writes(int n) { full_writes_ = n; }  ///< inject kQueueFull

  std::string trail;  ///< the last commands, for failure messages
  std::uint64_t samples_ = 0;
  std::uint64_t violations_ = 0;
  double worst_park_margin_ = 1e300;

 private:
  DriverCode refused(DriverCode c, std::int64_t t) {
    if (park_due_ > 0) arm(static_cast<double>(t) * 1e-9, fifo_.queued_at(t));
    return c;
  }
  void arm(double origin_s, std::uint32_t queued) {
    double ramp = 0;
    for (int c = 0; c < kChannels; ++c) {
      const engine::ChannelLimits& l = limits_.channel[c];
      ramp = std::max(ramp, std::abs(prev_[c] - l.park_V) / l.slew_V_per_s);
    }
    fault_at_ = origin_s;
    park_due_ = std::max(park_due_, origin_s + ramp + queued / fs_ + period_s_ + 1.0 / fs_);
  }
  // The engine takes a new snapshot at the start of a period, before it renders: the block
  // written next is the first one made with it.
  void take_limits() {
    if (!has_pending_) return;
    has_pending_ = false;
    limits_ = pending_;
    for (int c = 0; c < kChannels; ++c) {  // widening at once; narrowing from the bound in force
      lo_[c] = std::min(lo_[c], limits_.channel[c].min_V);
      hi_[c] = std::max(hi_[c], limits_.channel[c].max_V);
    }
  }
  void check(int c, double v, double t_out) {
    const engine::ChannelLimits& h = hard_.channel[c];
    const engine::ChannelLimits& l = limits_.channel[c];
    const double step = l.slew_V_per_s / fs_;
    constexpr double eps = 1e-9;
    // The narrowed bound moves towards the limit in force at the slew rate, one sample a time.
    if (lo_[c] < l.min_V) lo_[c] = std::min(l.min_V, lo_[c] + step);
    if (hi_[c] > l.max_V) hi_[c] = std::max(l.max_V, hi_[c] - step);
    const bool in_hard = v >= h.min_V - eps && v <= h.max_V + eps;
    const bool in_force = v >= lo_[c] - eps && v <= hi_[c] + eps;
    const bool slew_ok = std::abs(v - prev_[c]) <= step * (1 + 1e-9) + eps;
    if ((!in_hard || !in_force || !slew_ok || !std::isfinite(v)) && ++violations_ <= 10) {
      ADD_FAILURE() << "channel " << c << " at " << t_out << " s: " << v << " V after " << prev_[c]
                    << " V (Δ " << v - prev_[c] << ", step ≤ " << step << "), limits [" << lo_[c]
                    << ", " << hi_[c] << "], hard [" << h.min_V << ", " << h.max_V << "]";
    }
    prev_[c] = v;
  }

  NullDriver null_;
  DriverInfo info_;
  double fs_ = 1;
  FifoClock fifo_;
  bool active_ = false;
  int fail_writes_ = 0, full_writes_ = 0;
  engine::Limits hard_, limits_, pending_;
  bool has_pending_ = false;
  double prev_[kChannels]{}, lo_[kChannels]{}, hi_[kChannels]{};
  double park_due_ = 0, fault_at_ = 0, period_s_ = 0;
};

/// A fresh directory on tmpfs (every accepted setter fsyncs tunables.json), removed afterwards.
class ShmDir {
 public:
  ShmDir() {
    char tmpl[] = "/dev/shm/spmscan-safety-XXXXXX";
    char tmpl2[] = "/tmp/spmscan-safety-XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    path_ = p ? p : ::mkdtemp(tmpl2);
  }
  ~ShmDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }  ///< the directory

 private:
  std::string path_;
};

/// The API on an offline engine over the checking driver, as service_rig's Rig but stepped.
struct OfflineRig {
  OfflineRig() : cfg(rig_config(dir.path())), persistence(cfg.state_dir) {
    cfg.setup.sample_rate_hz = 20e3;  // 20 samples a period: fast, and still many per block
    auto info = driver.configure(cfg.driver_options, cfg.setup.sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    std::vector<std::string> warnings;
    const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
    auto e = engine::Engine::make(cfg.setup, driver, info.value(), initial, cfg.hard_limits);
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
    driver.now = [this] { return engine->clock_ns(); };
    driver.start(cfg.hard_limits);
    driver.next_limits(engine->settings().limits);
    EXPECT_TRUE(engine->start_offline().ok());
    server = std::make_unique<rpc::Server>(io, cfg.api);
    ctx = std::make_unique<api::Context>(api::Context{*engine, cfg, persistence});
    api::register_methods(*server, *ctx);
  }
  ~OfflineRig() { engine->shutdown(); }

  json reply(const std::string& method, const json& params) {
    json req = {{"jsonrpc", "2.0"}, {"id", ++id}, {"method", method}};
    if (!params.is_null()) req["params"] = params;
    rpc::CallContext call;
    return json::parse(server->handle_line(req.dump(), call));
  }
  double now_s() const { return static_cast<double>(engine->clock_ns()) * 1e-9; }

  ShmDir dir;
  config::DaemonConfig cfg;
  api::Persistence persistence;
  CheckingDriver driver;
  std::unique_ptr<engine::Engine> engine;
  boost::asio::io_context io;
  std::unique_ptr<rpc::Server> server;
  std::unique_ptr<api::Context> ctx;
  int id = 0;
};

/// Random API commands, valid and invalid.
class Commands {
 public:
  explicit Commands(std::uint64_t seed) : rng_(seed) {}

  double uni(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<>(0, n - 1)(rng_); }
  bool chance(double p) { return uni(0, 1) < p; }

  /// A number mostly in [lo, hi], sometimes just beyond, sometimes of the wrong type.
  json num(double lo, double hi) {
    const int k = pick(20);
    if (k == 0) return "12";
    if (k == 1) return hi + (hi - lo) * uni(0.01, 1);
    if (k == 2) return lo - (hi - lo) * uni(0.01, 1);
    return uni(lo, hi);
  }
  json integer(int lo, int hi) {
    const int k = pick(20);
    if (k == 0) return 1.5;
    if (k == 1) return hi + 1 + pick(10);
    if (k == 2) return lo - 1 - pick(10);
    return lo + pick(hi - lo + 1);
  }

  json frame() {
    json p = json::object();
    if (chance(0.3)) p["centre_x_nm"] = num(-300, 300);
    if (chance(0.3)) p["centre_y_nm"] = num(-300, 300);
    if (chance(0.4)) p["size_x_nm"] = num(50, 2000);
    if (chance(0.4)) p["size_y_nm"] = num(50, 2000);
    if (chance(0.3)) p["angle_deg"] = num(-90, 90);
    if (chance(0.4)) p["pixels_per_line"] = integer(1, 48);
    if (chance(0.4)) p["lines"] = integer(1, 24);
    if (chance(0.3)) p["line_rate_hz"] = num(2, 100);
    if (chance(0.1)) p["tip_speed_nm_s"] = num(1e3, 1e5);
    if (chance(0.2)) p["overscan"] = num(0, 0.3);
    if (chance(0.1)) p["backward_speed_ratio"] = num(0.5, 2);
    if (chance(0.03)) p["bogus"] = 1;
    return p;
  }
  json mode() {
    static const char* modes[] = {"raster", "raster_idle", "circle", "spiral", "cycloid", "zigzag"};
    json p = {{"mode", modes[pick(6)]}};
    if (chance(0.3)) p["spiral_turns"] = integer(1, 12);
    if (chance(0.2)) p["idle_speed_ratio"] = num(1, 10);
    if (chance(0.2)) p["cycloid_radius"] = num(0.05, 0.5);
    if (chance(0.1)) p["spiral_constant_linear_speed"] = chance(0.5);
    return p;
  }
  json drift() {
    json p = json::object();
    if (chance(0.7)) p["velocity_nm_s"] = {{"x", num(-200, 200)}, {"y", num(-200, 200)}};
    if (chance(0.3)) p["offset_nm"] = {{"x", num(-300, 300)}, {"y", num(-300, 300)}};
    return p;
  }
  json limits() {
    static const char* axes[] = {"x", "y", "z"};
    json p = json::object();
    const int c = pick(3);
    const double range = c == 2 ? 10 : 300;
    json l = json::object();
    if (chance(0.6)) l["min_V"] = num(-range * 1.1, -range * 0.1);
    if (chance(0.6)) l["max_V"] = num(range * 0.1, range * 1.1);
    if (chance(0.5)) l["slew_V_per_s"] = num(1e3, 2.2e5);
    if (chance(0.2)) l["park_V"] = num(-range * 0.1, range * 0.1);
    p[axes[c]] = l;
    if (chance(0.1)) p["centre_slew_nm_s"] = num(100, 1e4);
    return p;
  }
  json model() {
    json p = json::object();
    if (chance(0.6)) p["hce_enabled"] = chance(0.5);
    if (chance(0.4)) p["minor_split_exponent"] = num(0.5, 4);
    if (chance(0.2))
      p["x"] = {
          {"a", num(20, 40)}, {"bx", 299.91}, {"by", 953.93}, {"m", 1}, {"n", chance(0.9) ? 5 : 4}};
    return p;
  }
  json move() {
    json p = {{"x_nm", num(-400, 400)}, {"y_nm", num(-400, 400)}};
    if (chance(0.5)) p["speed_nm_s"] = num(1e3, 5e4);
    if (chance(0.2)) p["settle_s"] = num(0, 0.01);
    if (chance(0.2)) p["approach_nm"] = num(0, 100);
    return p;
  }

 private:
  std::mt19937_64 rng_;
};

bool same_channels(const engine::Limits& a, const engine::Limits& b) {
  for (int c = 0; c < kChannels; ++c) {
    const engine::ChannelLimits &p = a.channel[c], &q = b.channel[c];
    if (p.min_V != q.min_V || p.max_V != q.max_V || p.slew_V_per_s != q.slew_V_per_s ||
        p.park_V != q.park_V)
      return false;
  }
  return true;
}

struct Counts {
  std::uint64_t accepted = 0, refused = 0, faulted = 0, estops = 0, injected = 0, periods = 0;
  std::uint64_t scanning_periods = 0;
};

/// Runs `steps` random commands, each followed by a few periods, with the checks above.
Counts run_property(std::uint64_t seed, int steps) {
  OfflineRig rig;
  // A modest frame to start from.
  EXPECT_TRUE(rig.reply("scan.frame.set", {{"pixels_per_line", 16},
                                           {"lines", 8},
                                           {"line_rate_hz", 40},
                                           {"size_x_nm", 800},
                                           {"size_y_nm", 800}})
                  .contains("result"));
  Commands g(seed);
  Counts n;
  const double period_s = rig.cfg.setup.period_s;
  engine::Limits in_force = rig.engine->settings().limits;
  bool faulted = false;
  auto run = [&](int periods) {
    for (int k = 0; k < periods; ++k) {
      // The origin of a fault that latches in this period: this period's write.
      rig.engine->step(1);
      ++n.periods;
      const engine::Status st = rig.engine->status();
      if (st.state == engine::State::kScanning) ++n.scanning_periods;
      const bool f = st.state == engine::State::kFault;
      if (f && !faulted) {
        ++n.faulted;
        rig.driver.expect_park(rig.now_s(), rig.driver.queued_samples(), period_s);
      }
      faulted = f;
    }
  };
  for (int i = 0; i < steps; ++i) {
    const bool waiting = rig.driver.park_pending();
    std::string method;
    json params;
    const int k = g.pick(100);
    if (k < 14) {
      method = "scan.frame.set", params = g.frame();
    } else if (k < 20) {
      method = "scan.mode.set", params = g.mode();
    } else if (k < 27) {
      method = "drift.set", params = g.drift();
    } else if (k < 37) {
      method = waiting ? "status.get" : "limits.set", params = waiting ? json() : g.limits();
    } else if (k < 42) {
      method = "model.set", params = g.model();
    } else if (k < 54) {
      method = "scan.start";
    } else if (k < 58) {
      method = "scan.stop";
    } else if (k < 63) {
      method = "scan.pause";
    } else if (k < 67) {
      method = "scan.resume";
    } else if (k < 74) {
      method = "move.to", params = g.move();
    } else if (k < 76) {
      method = "emergency_stop";
    } else if (k < 84) {
      method = "fault.reset";
    } else if (k < 85) {
      method = waiting ? "status.get" : "state.reset";
    } else if (k < 88) {
      method = "status.get";
    } else if (k < 89) {
      rig.driver.fail_next_writes(1), ++n.injected;
    } else if (k < 90) {
      rig.driver.fill_next_writes(g.chance(0.5) ? 2 : 6), ++n.injected;
    } else if (k < 91 && g.chance(0.5)) {
      rig.engine->stall(g.chance(0.5) ? 0.05 : 0.2), ++n.injected;  // starved RT thread
      rig.driver.starved_until(rig.now_s());
    }
    auto note = [&](const std::string& what) {
      std::string& t = rig.driver.trail;
      t += std::to_string(rig.now_s()) + " " + what + "; ";
      if (t.size() > 1200) t.erase(0, t.size() - 1200);
    };
    if (method.empty() && k >= 88 && k < 91) note("inject " + std::to_string(k));
    if (!method.empty()) {
      const double t_req = rig.now_s();
      const std::uint32_t q = rig.driver.queued_samples();
      const json r = rig.reply(method, params);
      note(method + (params.is_null() ? "" : " " + params.dump()) +
           (r.contains("result") ? " ok" : " refused"));
      if (r.contains("result")) {
        ++n.accepted;
        if (method == "emergency_stop" && !faulted) {
          // The bound runs from the request: the FIFO's samples, one period, the ramp.
          ++n.estops;
          rig.driver.expect_park(t_req, q, period_s);
        }
      } else {
        EXPECT_TRUE(r.contains("error")) << r.dump();
        ++n.refused;
      }
      if (!same_channels(rig.engine->settings().limits, in_force)) {
        in_force = rig.engine->settings().limits;
        rig.driver.next_limits(in_force);
      }
    }
    // Mostly a few periods; now and then long enough to correct, approach and scan.
    run(g.chance(0.05) ? 100 + g.pick(400) : 1 + g.pick(4));
    if (rig.driver.park_pending() && rig.now_s() > rig.driver.park_due() + 0.1) {
      ADD_FAILURE() << "seed " << seed << " step " << i << ": not parked by "
                    << rig.driver.park_due() << " s (now " << rig.now_s() << " s)";
      break;
    }
    if (rig.driver.violations_ > 10) break;
  }
  EXPECT_EQ(rig.driver.violations_, 0u) << "seed " << seed;
  std::printf(
      "seed %llu: %d steps, %llu periods (%llu scanning), %llu samples checked: %llu accepted, "
      "%llu refused, %llu faulted (%llu emergency stops, %llu injections); worst park margin "
      "%.6f s\n",
      static_cast<unsigned long long>(seed), steps, static_cast<unsigned long long>(n.periods),
      static_cast<unsigned long long>(n.scanning_periods),
      static_cast<unsigned long long>(rig.driver.samples_),
      static_cast<unsigned long long>(n.accepted), static_cast<unsigned long long>(n.refused),
      static_cast<unsigned long long>(n.faulted), static_cast<unsigned long long>(n.estops),
      static_cast<unsigned long long>(n.injected), rig.driver.worst_park_margin_);
  return n;
}

/// The CI short form: 10^4 steps over two seeds (each setter's range check costs milliseconds).
/// The long form, SPMSCAN_SAFETY_STEPS=100000 (or more), is the 10^5 steps.
int steps_per_seed() {
  const char* e = std::getenv("SPMSCAN_SAFETY_STEPS");
  const long n = e ? std::strtol(e, nullptr, 10) : 0;
  return n > 1 ? static_cast<int>(n / 2) : 5000;
}

TEST(OutputSafety, RandomCommandsKeepEveryOutputInLimitsAndSlewAndParkAfterEveryFault) {
  Counts total;
  for (std::uint64_t seed : {1u, 2u}) {
    const Counts n = run_property(seed, steps_per_seed());
    total.accepted += n.accepted;
    total.refused += n.refused;
    total.faulted += n.faulted;
    total.scanning_periods += n.scanning_periods;
  }
  EXPECT_GT(total.accepted, 0u);
  EXPECT_GT(total.refused, 0u);
  EXPECT_GT(total.faulted, 0u);
  EXPECT_GT(total.scanning_periods, 0u);
}

}  // namespace
}  // namespace spmscan::service_test
