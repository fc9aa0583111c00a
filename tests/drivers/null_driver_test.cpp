// null_driver_test.cpp: the null driver's contract and its FIFO emulated from the clock.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "drivers/null_driver.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

TEST(NullDriver, WriteBeforeActivateOrAfterDeactivateIsNotActive) {
  NullDriver d;
  test::BlockData b(0, 10, 1000.0);
  EXPECT_EQ(d.write(b.block), DriverCode::kNotActive);
  ASSERT_TRUE(d.configure(json::object(), 1000.0).ok());
  EXPECT_EQ(d.write(b.block), DriverCode::kNotActive);
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  EXPECT_EQ(d.write(b.block), DriverCode::kOk);
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  EXPECT_EQ(d.write(b.block), DriverCode::kNotActive);
  double x, y;
  EXPECT_FALSE(d.true_position(&x, &y));
}

TEST(NullDriver, ActivateBeforeConfigureIsADeviceError) {
  NullDriver d;
  EXPECT_EQ(d.activate(), DriverCode::kDeviceError);
  EXPECT_NE(d.last_error().find("configure"), std::string::npos);
}

// At 1 sample per second a block written now stays queued for as long as any test runs.
TEST(NullDriver, WritingAheadQueuesSamplesUpToTheFifo) {
  NullDriver d;
  ASSERT_TRUE(d.configure(json{{"fifo_samples", 1000}}, 1.0).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  EXPECT_EQ(d.queued_samples(), 0u);
  test::BlockData a(0, 600, 1.0);
  ASSERT_EQ(d.write(a.block), DriverCode::kOk);
  const std::uint32_t q = d.queued_samples();
  EXPECT_GT(q, 0u);  // drains one sample per second
  EXPECT_LE(q, 600u);
  test::BlockData b(600, 500, 1.0);
  EXPECT_EQ(d.write(b.block), DriverCode::kQueueFull);  // 600 + 500 > 1000: dropped whole
  EXPECT_LE(d.queued_samples(), 600u);
  EXPECT_EQ(d.underrun_samples(), 0u);
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

// 10 samples at 1 kHz last 10 ms; after a 60 ms sleep at least 50 samples were due unwritten.
TEST(NullDriver, ABlockAfterTheFifoRanDryIsAnUnderrunAndCounted) {
  NullDriver d;
  ASSERT_TRUE(d.configure(json{{"fifo_samples", 1000}}, 1000.0).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  test::BlockData a(0, 10, 1000.0);
  ASSERT_EQ(d.write(a.block), DriverCode::kOk);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(d.queued_samples(), 0u);
  test::BlockData b(10, 10, 1000.0);
  EXPECT_EQ(d.write(b.block), DriverCode::kUnderrun);
  EXPECT_GE(d.underrun_samples(), 50u);
  // A new activation starts from an empty FIFO and a zero count.
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  EXPECT_EQ(d.underrun_samples(), 0u);
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

TEST(NullDriver, RefusesARateAboveItsMaximumAndMismatchedSpans) {
  NullDriver d;
  ASSERT_TRUE(d.configure(json{{"max_update_rate_hz", 2000}}, 1000.0).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  test::BlockData fast(0, 10, 5000.0);
  EXPECT_EQ(d.write(fast.block), DriverCode::kRateTooHigh);
  test::BlockData b(0, 10, 1000.0);
  OutputBlock bad = b.block;
  bad.tags = bad.tags.first(9);
  EXPECT_EQ(d.write(bad), DriverCode::kDeviceError);
  EXPECT_NE(d.last_error().find("differ in length"), std::string::npos) << d.last_error();
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
