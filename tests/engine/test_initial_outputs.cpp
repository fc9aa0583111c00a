// test_initial_outputs.cpp: the engine started from outputs away from park (a crashed run's, or
// a driver's read-back) ramps every channel to park at the slew limit — no jump — and clamps
// values beyond the hard limits, saying so.
#include <gtest/gtest.h>

#include <cmath>

#include "engine_fixture.hpp"

namespace spmscan::engine_test {
namespace {

using engine::State;
using engine::Status;

/// An engine on the mock driver, made but not started.
struct Unstarted {
  Unstarted() : driver(100000) {
    auto info = driver.configure(nlohmann::json::object(), setup.sample_rate_hz);
    auto e = engine::Engine::make(setup, driver, info.value(), settings);
    if (!e) ADD_FAILURE() << e.error().message();
    engine = std::move(e.value());
  }
  ~Unstarted() {
    if (engine) engine->shutdown();
  }
  bool wait(const std::function<bool(const Status&)>& pred, double timeout_s = 5.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (pred(engine->status())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

  engine::EngineSetup setup = quick_setup();
  engine::Settings settings = quick_settings();
  MockDriver driver;
  std::unique_ptr<engine::Engine> engine;
};

TEST(InitialOutputs, StartsFromThemAndRampsEveryChannelToParkWithinTheSlewLimit) {
  Unstarted u;
  auto notes = u.engine->set_initial_outputs({24.0, -117.0, 0.0}, true);
  ASSERT_TRUE(notes.ok()) << notes.error().message();
  EXPECT_TRUE(notes.value().empty());
  const Status before = u.engine->status();
  EXPECT_EQ(before.output_V, (std::array<double, 3>{24.0, -117.0, 0.0}));
  EXPECT_FALSE(before.parked);
  EXPECT_EQ(before.state, State::kParking);
  ASSERT_TRUE(u.engine->start().ok());
  ASSERT_TRUE(u.wait([](const Status& s) { return s.state == State::kIdle && s.parked; }));
  u.engine->shutdown();

  const double step = u.settings.limits.channel[0].slew_V_per_s / u.setup.sample_rate_hz;
  const MockDriver& d = u.driver;
  ASSERT_GT(d.recorded(), 117.0 / step);
  const double from[3] = {24.0, -117.0, 0.0};
  for (int c = 0; c < 3; ++c) {
    // The first sample is one slew step from where the outputs were, not at 0 V.
    EXPECT_LE(std::abs(d.volts(c, 0) - from[c]), step * (1 + 1e-9)) << "channel " << c;
    double worst = 0;
    for (std::size_t i = 1; i < d.recorded(); ++i)
      worst = std::max(worst, std::abs(d.volts(c, i) - d.volts(c, i - 1)));
    EXPECT_LE(worst, step * (1 + 1e-9)) << "channel " << c << " jumped";
    EXPECT_EQ(d.volts(c, d.recorded() - 1), 0.0) << "channel " << c << " not parked";
  }
  // Y needs 117 V / step samples: the amplifier stays on while it ramps, off once parked.
  const auto ramp = static_cast<std::size_t>(std::ceil(117.0 / step));
  EXPECT_TRUE(d.enable(0));
  EXPECT_TRUE(d.enable(ramp - 2));
  EXPECT_FALSE(d.enable(d.recorded() - 1));
  EXPECT_EQ(u.engine->status().fault, engine::Fault::kNone);
}

TEST(InitialOutputs, WithTheAmplifierOffTheyRampWithItOff) {
  Unstarted u;
  ASSERT_TRUE(u.engine->set_initial_outputs({-30.0, 10.0, 1.0}, false).ok());
  EXPECT_EQ(u.engine->status().state, State::kIdle);
  EXPECT_FALSE(u.engine->status().parked);
  ASSERT_TRUE(u.engine->start().ok());
  ASSERT_TRUE(u.wait([](const Status& s) { return s.parked; }));
  u.engine->shutdown();
  const double step = u.settings.limits.channel[0].slew_V_per_s / u.setup.sample_rate_hz;
  EXPECT_LE(std::abs(u.driver.volts(0, 0) + 30.0), step * (1 + 1e-9));
  for (std::size_t i = 0; i < u.driver.recorded(); ++i)
    ASSERT_FALSE(u.driver.enable(i)) << "sample " << i;
}

TEST(InitialOutputs, BeyondTheHardLimitsAreClampedAndSaidSo) {
  Unstarted u;  // ±150 V
  auto notes = u.engine->set_initial_outputs({500.0, -117.0, -151.0}, true);
  ASSERT_TRUE(notes.ok()) << notes.error().message();
  ASSERT_EQ(notes.value().size(), 2u);
  EXPECT_NE(notes.value()[0].find("x output 500 V"), std::string::npos) << notes.value()[0];
  EXPECT_NE(notes.value()[1].find("z output -151 V"), std::string::npos) << notes.value()[1];
  EXPECT_EQ(*u.engine->initial_outputs(), (std::array<double, 3>{150.0, -117.0, -150.0}));
  EXPECT_EQ(u.engine->status().output_V, (std::array<double, 3>{150.0, -117.0, -150.0}));
}

TEST(InitialOutputs, NanIsRefusedAndChangesNothing) {
  Unstarted u;
  auto r = u.engine->set_initial_outputs({0.0, std::nan(""), 0.0}, true);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "initial_outputs.y");
  EXPECT_FALSE(u.engine->initial_outputs().has_value());
  EXPECT_TRUE(u.engine->status().parked);
  EXPECT_EQ(u.engine->status().state, State::kIdle);
}

TEST(InitialOutputs, RefusedOnceStarted) {
  Unstarted u;
  ASSERT_TRUE(u.engine->start().ok());
  EXPECT_FALSE(u.engine->set_initial_outputs({1.0, 1.0, 1.0}, true).ok());
}

}  // namespace
}  // namespace spmscan::engine_test
