// io_queue_test.cpp: the bounded record queue — refusal when full, no loss, drain on stop, errors.
#include "drivers/io_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>

#include "blocks.hpp"

namespace spmscan {
namespace {

// A sink that keeps what it receives; its first write waits until `release` returns true,
// and it can be told to fail.
class TestSink final : public RecordSink {
 public:
  struct Shared {
    std::mutex mutex;
    std::vector<Record> got;
    bool closed = false;
    std::function<bool()> release = [] { return true; };
    bool fail_writes = false;
  };
  explicit TestSink(Shared* s) : s_(s) {}
  bool write(std::span<const Record> r) override {
    while (first_ && !s_->release())
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    first_ = false;
    if (s_->fail_writes) return false;
    std::lock_guard lock(s_->mutex);
    s_->got.insert(s_->got.end(), r.begin(), r.end());
    return true;
  }
  bool close() override {
    std::lock_guard lock(s_->mutex);
    s_->closed = true;
    return true;
  }
  std::string error() const override { return "test sink refused the write"; }

 private:
  Shared* s_;
  bool first_ = true;
};

void expect_records_of(const std::vector<Record>& got, std::uint64_t first, std::uint64_t count) {
  ASSERT_EQ(got.size(), count);
  test::BlockData want(first, count, 1e5);
  for (std::uint64_t i = 0; i < count; ++i) {
    const Record& r = got[i];
    ASSERT_EQ(r.sample, first + i);
    ASSERT_EQ(r.x_V, want.volts[0][i]);
    ASSERT_EQ(r.y_V, want.volts[1][i]);
    ASSERT_EQ(r.z_V, want.volts[2][i]);
    ASSERT_EQ(r.target_x_nm, want.target_x[i]);
    ASSERT_EQ(r.target_y_nm, want.target_y[i]);
    ASSERT_EQ(r.line, want.tags[i].line);
    ASSERT_EQ(r.pixel, want.tags[i].pixel);
    ASSERT_EQ(r.flags, want.tags[i].flags);
    ASSERT_TRUE(std::isnan(r.true_x_nm) && std::isnan(r.true_y_nm));
  }
}

TEST(IoQueue, SubmitBeforeStartIsNotActive) {
  IoQueue q(256);
  test::BlockData b(0, 10, 1e5);
  EXPECT_EQ(q.try_submit(b.block), DriverCode::kNotActive);
}

// The sink is stalled, so the ring fills: the block that does not fit is refused whole, and
// every record accepted before (and after) reaches the sink in order.
TEST(IoQueue, OverflowRefusesTheBlockAndLosesNothingAccepted) {
  TestSink::Shared s;
  std::atomic<bool> open{false};
  s.release = [&open] { return open.load(); };
  IoQueue q(1000, 64);
  q.start(std::make_unique<TestSink>(&s));
  constexpr std::uint64_t kBlock = 100;
  std::uint64_t next = 0;
  bool refused = false;
  for (int i = 0; i < 100 && !refused; ++i) {
    test::BlockData b(next, kBlock, 1e5);
    const DriverCode c = q.try_submit(b.block);
    refused = c == DriverCode::kQueueFull;
    if (c == DriverCode::kOk) next += kBlock;
  }
  ASSERT_TRUE(refused);
  EXPECT_GE(q.refused(), kBlock);
  EXPECT_EQ(q.accepted(), next);
  open = true;
  // Once the sink drains, there is room again and the sequence continues without a gap.
  test::BlockData later(next, kBlock, 1e5);
  while (q.try_submit(later.block) == DriverCode::kQueueFull)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  next += kBlock;
  EXPECT_EQ(q.stop(), DriverCode::kOk);
  EXPECT_TRUE(s.closed);
  expect_records_of(s.got, 0, next);
}

// The sink holds its first batch until stop() was called, so the ring is still full of
// records when the I/O thread is told to stop: all of them must still be written.
TEST(IoQueue, StopDrainsEverythingAccepted) {
  TestSink::Shared s;
  IoQueue q(5000, 64);
  s.release = [&q] { return q.stopping(); };
  q.start(std::make_unique<TestSink>(&s));
  test::BlockData b(0, 4000, 1e5);
  ASSERT_EQ(q.try_submit(b.block), DriverCode::kOk);
  EXPECT_EQ(q.stop(), DriverCode::kOk);
  expect_records_of(s.got, 0, 4000);
  EXPECT_EQ(q.stop(), DriverCode::kOk);  // idempotent
  EXPECT_EQ(q.try_submit(b.block), DriverCode::kNotActive);
}

TEST(IoQueue, SinkFailureLatchesDeviceErrorForTheProducer) {
  TestSink::Shared s;
  s.fail_writes = true;
  IoQueue q(1000);
  q.start(std::make_unique<TestSink>(&s));
  test::BlockData b(0, 10, 1e5);
  ASSERT_EQ(q.try_submit(b.block), DriverCode::kOk);
  while (!q.failed())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(q.try_submit(b.block), DriverCode::kDeviceError);
  EXPECT_EQ(q.last_error(), "test sink refused the write");
  EXPECT_EQ(q.stop(), DriverCode::kDeviceError);
  // A restart clears the latch.
  s.fail_writes = false;
  q.start(std::make_unique<TestSink>(&s));
  EXPECT_FALSE(q.failed());
  EXPECT_EQ(q.try_submit(b.block), DriverCode::kOk);
  EXPECT_EQ(q.stop(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
