// engine_hooks_test.cpp: the engine's side of the driver interface, on the sim driver with the
// RT thread running — a fault event latches the engine's fault and parks only the reachable
// channels; a read-back starts the engine from the outputs the driver holds, ramping, not jumping.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "drivers/record_file.hpp"
#include "drivers/sim_driver.hpp"
#include "engine/engine_fixture.hpp"

namespace spmscan {
namespace {

using engine::Fault;
using engine::State;
using engine::Status;
using nlohmann::json;

// An engine (the engine tests' quick setup and settings) on a sim driver configured by options.
struct SimRig {
  SimDriver sim;
  std::unique_ptr<engine::Engine> engine;
  engine::EngineSetup setup = engine_test::quick_setup();

  explicit SimRig(const json& options) {
    setup.rt_priority = 0;  // the outcome, not the timing, is under test
    auto info = sim.configure(options, setup.sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    auto e = engine::Engine::make(setup, sim, info.value(), engine_test::quick_settings());
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
  }
  bool wait(const std::function<bool(const Status&)>& pred, double timeout_s = 10.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (pred(engine->status())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
};

TEST(EngineDriverHooks, FaultEventLatchesAndParksOnlyTheReachableChannels) {
  test::TempDir dir;
  const std::string rec = dir.file("fault.rec");
  SimRig rig(
      {{"record_path", rec},
       {"piezo", {{"mechanics", false}}},
       {"inject", {{"fault_at_write", 300}, {"fault_kind", "link_lost"}, {"unreachable", {"x"}}}}});
  ASSERT_TRUE(rig.engine->start().ok());
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.state == State::kFault; }));
  ASSERT_TRUE(rig.wait([](const Status& s) {
    return s.output_V[0] == 0.0 && s.output_V[1] == 0.0 && s.output_V[2] == 0.0;
  }));  // every command ramped to park
  const Status s = rig.engine->status();
  EXPECT_EQ(s.fault, Fault::kDriverFault);
  EXPECT_EQ(s.driver_fault, DriverFaultKind::kLinkLost);
  EXPECT_EQ(s.unreachable_channels, channel_bit(Channel::kX));
  EXPECT_FALSE(s.parked);                        // X is not known to be at park
  EXPECT_FALSE(rig.engine->fault_reset().ok());  // nor can the fault be reset
  EXPECT_GT(s.driver_fault_sample, 0u);
  rig.engine->shutdown(0.2);

  // What the outputs really hold: Y and Z parked, X where the link was lost.
  std::array<double, kChannels> held{};
  ASSERT_TRUE(rig.sim.read_back(&held));
  EXPECT_EQ(held[1], 0.0);
  EXPECT_EQ(held[2], 0.0);
  EXPECT_GT(std::abs(held[0]), 1.0);  // the scan had X away from park
  // Judged by the true displacement: from the fault's sample on, X does not move while the
  // engine's command for it ramps to park; Y moves and ends at rest.
  const auto records = read_records(rec);
  std::size_t k = 0;
  while (k < records.size() && records[k].sample < s.driver_fault_sample)
    ++k;
  ASSERT_GT(k, 0u);
  ASSERT_LT(k + 10, records.size());
  const double x_at_fault = records[k - 1].true_x_nm;
  double y_moved = 0;
  for (std::size_t i = k; i < records.size(); ++i) {
    ASSERT_EQ(records[i].true_x_nm, x_at_fault) << "sample " << records[i].sample;
    y_moved = std::max(y_moved, std::abs(records[i].true_y_nm - records[k - 1].true_y_nm));
  }
  EXPECT_EQ(records.back().x_V, 0.0);  // commanded to park …
  EXPECT_EQ(records.back().y_V, 0.0);
  EXPECT_GT(std::abs(x_at_fault), 10.0);  // … but X held, away from rest
  EXPECT_GT(y_moved, 1.0);                // Y ramped to park …
  EXPECT_EQ(records.back().true_y_nm, records[records.size() - 2].true_y_nm);  // … and rests
}

// The sim holds (100, −80, 0) V when the engine starts: with the read-back the engine starts
// there and ramps to park at the slew limit; without it, it would start at park and the sim's
// outputs would jump by 100 V in one sample.
TEST(EngineDriverHooks, ReadBackStartsTheEngineFromTheHeldOutputs) {
  test::TempDir dir;
  const std::string rec = dir.file("readback.rec");
  SimRig rig({{"record_path", rec}, {"piezo", {{"mechanics", false}}}});
  rig.sim.assume_outputs({100.0, -80.0, 0.0});  // the driver's state, not told to the engine
  ASSERT_TRUE(rig.engine->start().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.parked && s.state == State::kIdle; }));
  ASSERT_TRUE(rig.engine->initial_outputs().has_value());
  EXPECT_EQ(rig.engine->initial_outputs()->at(0), 100.0);
  rig.engine->shutdown();
  const auto records = read_records(rec);
  ASSERT_GT(records.size(), 100u);
  const double step =
      engine_test::quick_settings().limits.channel[0].slew_V_per_s / rig.setup.sample_rate_hz;
  EXPECT_NEAR(records.front().x_V, 100.0, step + 1e-9);
  EXPECT_NEAR(records.front().y_V, -80.0, step + 1e-9);
  double prev_x = 100.0, prev_y = -80.0, max_step = 0;
  for (const Record& r : records) {
    max_step = std::max({max_step, std::abs(r.x_V - prev_x), std::abs(r.y_V - prev_y)});
    prev_x = r.x_V;
    prev_y = r.y_V;
  }
  EXPECT_LE(max_step, step + 1e-9);
  EXPECT_EQ(records.back().x_V, 0.0);
  EXPECT_EQ(records.back().y_V, 0.0);
}

}  // namespace
}  // namespace spmscan
