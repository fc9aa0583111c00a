// offline_sim.hpp: the sim driver on the offline engine's simulated clock — its FIFO emulated from
// Engine::clock_ns(), its sensor rows delivered `latency` samples after output — recording every
// sample written and every sensor row delivered, for the play tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/sim_driver.hpp"
#include "engine/engine.hpp"
#include "engine_fixture.hpp"

namespace spmscan::engine_test {

/// A Driver around SimDriver for the offline engine: queued_samples() counts from the engine's
/// simulated clock (the sim's own FIFO, on CLOCK_MONOTONIC, is made deep enough never to fill),
/// and the sensor row of sample k is readable once sample k + latency was output. Records the
/// X/Y/Z volts of every sample and the sensor row delivered for it (by tag), preallocated.
class OfflineSim final : public Driver {
 public:
  explicit OfflineSim(std::uint32_t latency = 0, std::size_t capacity = 1u << 19)
      : latency_(latency), capacity_(capacity) {
    for (auto& v : volts_)
      v.assign(capacity, std::numeric_limits<double>::quiet_NaN());
    for (auto& v : rows_)
      v.assign(capacity, std::numeric_limits<double>::quiet_NaN());
    in_tags_.assign(4096, 0);
    in_values_.assign(4096 * 2, 0.0);
  }
  void set_clock(const engine::Engine* e) { engine_ = e; }  ///< the engine whose clock paces it

  Result<DriverInfo> configure(const nlohmann::json& options, double rate) override {
    rate_ = rate;
    nlohmann::json o = options;
    o["fifo_samples"] = capacity_;  // never full: the pacing is queued_samples() below
    auto info = sim_.configure(o, rate);
    if (!info) return info;
    DriverInfo i = info.value();
    i.fifo_samples = 4096;
    i.input_latency_samples = latency_;
    return i;
  }
  DriverCode activate() override {
    written_ = 0;
    t0_ = -1;
    return sim_.activate();
  }
  DriverCode write(const OutputBlock& b) noexcept override {
    const std::size_t n = b.volts[0].size();
    if (t0_ < 0) t0_ = now();
    const DriverCode c = sim_.write(b);
    if (c != DriverCode::kOk && c != DriverCode::kUnderrun) return c;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t k = b.first_sample + i;
      if (k < capacity_)
        for (int ch = 0; ch < 3; ++ch)
          volts_[ch][k] = b.volts[ch][i];
    }
    written_ += n;
    return DriverCode::kOk;
  }
  std::uint32_t queued_samples() const noexcept override {
    const std::uint64_t due = output();
    return written_ > due ? static_cast<std::uint32_t>(written_ - due) : 0;
  }
  std::size_t read_inputs(const InputRows& into) noexcept override {
    // Everything the sim made readable goes into the record by tag; rows leave in tag order
    // once their sample plus the latency was output.
    for (;;) {
      const std::size_t got = sim_.read_inputs({in_tags_, in_values_});
      for (std::size_t r = 0; r < got; ++r) {
        if (in_tags_[r] >= capacity_) continue;
        rows_[0][in_tags_[r]] = in_values_[2 * r];
        rows_[1][in_tags_[r]] = in_values_[2 * r + 1];
        sensed_ = std::max<std::uint64_t>(sensed_, in_tags_[r] + 1);
      }
      if (got < in_tags_.size()) break;
    }
    const std::uint64_t out = output();
    const std::uint64_t ready =
        std::min<std::uint64_t>(sensed_, out > latency_ ? out - latency_ : 0);
    std::size_t n = 0;
    for (; next_ < ready && n < into.sample.size() && 2 * n + 1 < into.values.size();
         ++n, ++next_) {
      into.sample[n] = next_;
      into.values[2 * n] = rows_[0][next_];
      into.values[2 * n + 1] = rows_[1][next_];
    }
    delivered_ = next_;
    return n;
  }
  bool poll_fault(DriverFault* f) noexcept override { return sim_.poll_fault(f); }
  bool sensor_position(double* x, double* y) const noexcept override {
    return sim_.sensor_position(x, y);
  }
  bool true_position(double* x, double* y) const noexcept override {
    return sim_.true_position(x, y);
  }
  bool read_back(std::array<double, kChannels>* v) override { return sim_.read_back(v); }
  DriverCode deactivate() override { return sim_.deactivate(); }
  std::string last_error() const override { return sim_.last_error(); }

  double volts(int c, std::size_t k) const { return volts_[c][k]; }     ///< sample k's drive
  double row(int axis, std::size_t k) const { return rows_[axis][k]; }  ///< sensor row of k
  std::uint64_t written() const { return written_; }                    ///< samples written
  std::uint64_t delivered() const { return delivered_; }  ///< rows handed to the engine

  /// The engine sample at which `x` starts in the recorded X drive (the unique alignment where
  /// every sample matches), or −1.
  std::int64_t find(const std::vector<double>& x) const {
    for (std::uint64_t s = 0; s + x.size() <= std::min<std::uint64_t>(written_, capacity_); ++s) {
      bool all = true;
      for (std::size_t k = 0; k < x.size() && all; ++k)
        all = volts_[0][s + k] == x[k];
      if (all) return static_cast<std::int64_t>(s);
    }
    return -1;
  }

 private:
  std::int64_t now() const { return engine_ ? engine_->clock_ns() : 0; }
  // Samples output by now: the clock started at the first write.
  std::uint64_t output() const {
    if (t0_ < 0) return 0;
    return static_cast<std::uint64_t>(std::floor(static_cast<double>(now() - t0_) * 1e-9 * rate_));
  }

  SimDriver sim_;
  std::uint32_t latency_;
  std::size_t capacity_;
  const engine::Engine* engine_ = nullptr;
  double rate_ = 0;
  std::int64_t t0_ = -1;
  std::uint64_t written_ = 0, sensed_ = 0, next_ = 0, delivered_ = 0;
  std::array<std::vector<double>, 3> volts_;
  std::array<std::vector<double>, 2> rows_;
  std::vector<std::uint64_t> in_tags_;
  std::vector<double> in_values_;
};

/// An offline engine (quick setup and settings) on OfflineSim, started at the simulated clock.
struct PlayRig {
  explicit PlayRig(std::uint32_t latency = 0, engine::Settings settings = quick_settings())
      : sim(latency) {
    auto info = sim.configure(nlohmann::json{{"piezo", {{"mechanics", false}}}},
                              quick_setup().sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    auto e = engine::Engine::make(quick_setup(), sim, info.value(), settings);
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
    sim.set_clock(engine.get());
    EXPECT_TRUE(engine->start_offline().ok());
  }
  ~PlayRig() {
    if (engine) engine->shutdown();
  }
  /// Runs periods until pred(status) holds (at most `periods`); true when it did.
  template <class P>
  bool run_until(P pred, std::size_t periods = 20000) {
    for (std::size_t k = 0; k < periods; ++k) {
      if (pred(engine->status())) return true;
      engine->step(1);
    }
    return pred(engine->status());
  }

  OfflineSim sim;
  std::unique_ptr<engine::Engine> engine;
};

}  // namespace spmscan::engine_test
