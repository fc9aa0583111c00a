// test_wake_latency.cpp: the engine's wake-up latency histogram — 1 µs bins up to
// rt::kLatencyRangeUs, an overflow beyond, and the quantiles read from them — offline, where the
// simulated clock makes each period's lateness exact.
#include <gtest/gtest.h>

#include <cmath>

#include "engine_fixture.hpp"
#include "rt/latency_histogram.hpp"

namespace spmscan::engine_test {
namespace {

struct OfflineRig {
  MockDriver driver{1000};
  std::unique_ptr<engine::Engine> engine;
  OfflineRig() {
    auto info = driver.configure(nlohmann::json::object(), quick_setup().sample_rate_hz);
    auto e = engine::Engine::make(quick_setup(), driver, info.value(), quick_settings());
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
    EXPECT_TRUE(engine->start_offline().ok());
  }
};

TEST(WakeLatency, EachPeriodIsCountedInItsMicrosecond) {
  OfflineRig rig;
  rig.engine->step(10);  // on time: 0 µs late
  // A stall of one period plus L makes the next period L late; the one after it is on time.
  auto late = [&rig](double seconds) {
    rig.engine->stall(1e-3 + seconds);
    rig.engine->step(2);
  };
  late(37.6e-6);  // the bin of 37 µs (truncated, as cyclictest counts)
  late(38e-6);
  late(1.5e-3);  // beyond a period (skipped), within the bins
  late(5e-3);    // beyond the bins: overflow
  const rt::LatencyCounts c = rig.engine->wake_latency();
  EXPECT_EQ(c.bins[0], 14u);
  EXPECT_EQ(c.bins[37], 1u);
  EXPECT_EQ(c.bins[38], 1u);
  EXPECT_EQ(c.bins[1500], 1u);
  EXPECT_EQ(c.overflow, 1u);
  EXPECT_EQ(c.total(), 18u);
  EXPECT_EQ(c.max_us, 5000u);
  EXPECT_EQ(rig.engine->status().wake_latency_max_us, 5000u);
  EXPECT_EQ(c.quantile_us(0.5), 0.0);
  EXPECT_EQ(c.quantile_us(14.5 / 18), 37.0);
  EXPECT_EQ(c.quantile_us(15.5 / 18), 38.0);
  EXPECT_EQ(c.quantile_us(16.5 / 18), 1500.0);
  EXPECT_EQ(c.quantile_us(17.5 / 18), 5000.0);  // in the overflow: the max, an upper bound
  rig.engine->shutdown();
}

TEST(WakeLatency, NothingCountedHasNoQuantile) {
  const rt::LatencyCounts c;
  EXPECT_TRUE(std::isnan(c.quantile_us(0.99)));
}

}  // namespace
}  // namespace spmscan::engine_test
