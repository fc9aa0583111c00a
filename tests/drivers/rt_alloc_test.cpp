// rt_alloc_test.cpp: write(), queued_samples() and true_position() allocate nothing on the
// calling (RT) thread, for every driver (global operator new counted in alloc_counter.cpp).
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "common/alloc_counter.hpp"
#include "drivers/driver.hpp"
#include "drivers/sim_driver.hpp"
#include "engine/driver_io.hpp"
#include "engine/engine_fixture.hpp"
#include "engine/snapshot.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

void expect_no_allocation_in_write(const std::string& name, const json& options) {
  constexpr int kBlocks = 200;
  constexpr std::size_t kN = 100;
  auto d = make_driver(name);
  const auto info = d->configure(options, 1e6);
  ASSERT_TRUE(info.ok()) << name;
  ASSERT_EQ(d->activate(), DriverCode::kOk) << d->last_error();
  // All test data exists before counting; the loop itself only calls the driver.
  std::vector<std::unique_ptr<test::BlockData>> blocks;
  for (int k = 0; k < kBlocks; ++k)
    blocks.push_back(std::make_unique<test::BlockData>(k * kN, kN, 1e6));
  std::array<DriverCode, kBlocks> codes{};
  double x = 0, y = 0;
  std::uint64_t queued = 0, rows = 0, faults = 0;
  std::vector<std::uint64_t> sample(kN);
  std::vector<double> values(kN * kMaxInputs);
  DriverFault f;
  const std::uint64_t before = test::thread_allocations();
  for (int k = 0; k < kBlocks; ++k) {
    codes[k] = d->write(blocks[k]->block);
    queued += d->queued_samples();
    d->true_position(&x, &y);
    d->sensor_position(&x, &y);
    rows += d->read_inputs({sample, values});
    faults += d->poll_fault(&f);
  }
  const std::uint64_t after = test::thread_allocations();
  EXPECT_EQ(after - before, 0u) << name;
  for (DriverCode c : codes)
    EXPECT_TRUE(c == DriverCode::kOk || c == DriverCode::kUnderrun)
        << name << ": " << driver_code_text(c);
  EXPECT_LE(queued, std::uint64_t{kBlocks} * info->fifo_samples);  // never beyond the FIFO
  EXPECT_EQ(rows, info->inputs.empty() ? 0u : std::uint64_t{kBlocks} * kN) << name;
  EXPECT_EQ(faults,
            options.contains("inject") && options["inject"].contains("fault_at_write") ? 1u : 0u)
      << name;
  EXPECT_EQ(d->deactivate(), DriverCode::kOk) << d->last_error();
}

TEST(RtSafety, CounterSeesAnAllocation) {
  const std::uint64_t before = test::thread_allocations();
  auto p = std::make_unique<std::vector<int>>(10);
  EXPECT_GE(test::thread_allocations() - before, 2u);
}

TEST(RtSafety, NullWriteAllocatesNothing) {
  expect_no_allocation_in_write("null", json{{"fifo_samples", 1 << 20}});
}

TEST(RtSafety, FileWriteAllocatesNothing) {
  test::TempDir dir;
  for (const char* format : {"csv", "binary"})
    expect_no_allocation_in_write(
        "file", json{{"path", dir.file("rt.out")}, {"format", format}, {"fifo_samples", 1 << 16}});
}

TEST(RtSafety, SimWriteAllocatesNothing) {
  test::TempDir dir;
  expect_no_allocation_in_write("sim", json{{"fifo_samples", 1 << 16}});
  expect_no_allocation_in_write("sim", json{{"record_path", dir.file("rt.rec")},
                                            {"fifo_samples", 1 << 16},
                                            {"piezo", {{"creep", true}, {"drift", true}}}});
  // The sensor's noise and filter, and a fault event with an unreachable channel.
  expect_no_allocation_in_write(
      "sim", json{{"fifo_samples", 1 << 16},
                  {"sensor", {{"noise_nm_rms", 1.0}, {"bandwidth_hz", 1e3}, {"offset_nm", 2.0}}},
                  {"inject", {{"fault_at_write", 50}, {"unreachable", {"x", "z"}}}}});
}

// The engine's per-period poll of the driver (fault events, inputs, sensor, truth).
TEST(RtSafety, EngineDriverPollAllocatesNothing) {
  SimDriver sim;
  const json o = {{"fifo_samples", 1 << 16}, {"inject", {{"fault_at_write", 20}}}};
  const auto info = sim.configure(o, 1e6);
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(sim.activate(), DriverCode::kOk);
  engine::EngineSetup setup;
  auto snap = engine::make_snapshot(engine_test::quick_settings(), setup,
                                    engine_test::quick_settings().limits);
  ASSERT_TRUE(snap.ok()) << snap.error().message();
  engine::Renderer r(setup, snap.value(), 100);
  engine::DriverIo io(info.value(), 100);
  std::vector<std::unique_ptr<test::BlockData>> blocks;
  for (int k = 0; k < 50; ++k)
    blocks.push_back(std::make_unique<test::BlockData>(k * 100, 100, 1e6));
  const std::uint64_t before = test::thread_allocations();
  for (auto& b : blocks) {
    sim.write(b->block);
    io.poll(sim, r, r.status());
  }
  EXPECT_EQ(test::thread_allocations() - before, 0u);
  EXPECT_EQ(r.status().fault, engine::Fault::kDriverFault);
  EXPECT_EQ(r.status().input_rows, 5000u);
  EXPECT_EQ(r.status().input_sample, 4999u);
  EXPECT_TRUE(r.status().has_position_sensor);
  EXPECT_EQ(sim.deactivate(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
