// test_gpio_dac_rt.cpp: gpio_dac's and the spidev seam's RT side allocates nothing — write(),
// queued_samples() and poll_fault() on the calling thread (operator new counted), the I/O
// thread bit-banging meanwhile.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "blocks.hpp"
#include "common/alloc_counter.hpp"
#include "drivers/spidev_transfer.hpp"
#include "fixtures/gpio_rig.hpp"

namespace spmscan {
namespace {

TEST(GpioDacRt, WriteAndPollFaultAllocateNothing) {
  constexpr int kBlocks = 100;
  constexpr std::size_t kN = 100;
  nlohmann::json o = test::gpio_ad5686_options();
  o["pace"] = false;
  o["max_update_rate_hz"] = 1e6;
  o["fifo_samples"] = 1 << 16;
  o["recording"] = {{"interlock_at_sample", 5000}};
  GpioDacDriver d;
  ASSERT_TRUE(d.configure(o, 1e6).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  std::vector<std::unique_ptr<test::BlockData>> blocks;
  for (int k = 0; k < kBlocks; ++k)
    blocks.push_back(std::make_unique<test::BlockData>(k * kN, kN, 1e6));
  std::vector<DriverCode> codes(kBlocks);
  std::uint64_t queued = 0, faults = 0;
  DriverFault f;
  const std::uint64_t before = test::thread_allocations();
  for (int k = 0; k < kBlocks; ++k) {
    codes[k] = d.write(blocks[k]->block);
    queued += d.queued_samples();
    faults += d.poll_fault(&f);
  }
  const std::uint64_t after = test::thread_allocations();
  EXPECT_EQ(after - before, 0u);
  for (DriverCode c : codes)
    EXPECT_TRUE(c == DriverCode::kOk || c == DriverCode::kUnderrun) << driver_code_text(c);
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  faults += d.poll_fault(&f);
  EXPECT_EQ(faults, 1u);  // the interlock at sample 5000, once
  EXPECT_EQ(test::decode_recording(d).size(), 4u * (kBlocks * kN + 1));  // every sample output
}

TEST(SpidevRt, BuildingATransferAllocatesNothing) {
  FrameConfig f;
  f.type = DacType::kDac8568;
  f.update = DacUpdate::kSoftware;
  SampleFrame frame;
  SpidevMessage m;
  const std::uint64_t before = test::thread_allocations();
  for (int i = 0; i < 1000; ++i) {
    encode_sample(f, {0.01 * i, -0.01 * i, 0.0}, &frame);
    build_transfers(frame, {}, &m);
  }
  EXPECT_EQ(test::thread_allocations() - before, 0u);
  EXPECT_EQ(m.count, 3);
}

}  // namespace
}  // namespace spmscan
