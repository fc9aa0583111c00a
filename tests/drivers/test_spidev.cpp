// test_spidev.cpp: the spidev driver — the spi_ioc_transfer array of a sample against the
// hand-written data-sheet fixtures (no SPI controller here: the layout is tested through the
// build_transfers seam), and the clear errors where no device exists.
#include <gtest/gtest.h>

#include <linux/spi/spidev.h>

#include <nlohmann/json.hpp>

#include "drivers/dac_frame_options.hpp"
#include "drivers/driver.hpp"
#include "drivers/spidev_driver.hpp"
#include "fixtures/dac_fixture.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

// The fixtures without an LDAC line: what a spidev device (one chip select, no LDAC) sends.
constexpr const char* kNoLdacFixtures[] = {"ad5686_software_update.txt", "ad5684_write_update.txt",
                                           "dac8568_update_all.txt"};

TEST(Spidev, EachSampleIsOneTransferPerFixtureWordWithTheChipDeselectedBetween) {
  for (const char* name : kNoLdacFixtures) {
    SCOPED_TRACE(name);
    const test::DacFixture fx = test::read_dac_fixture(name);
    driver_options::OutputOptions shared;
    for (int c = 0; c < kChannels; ++c) {
      shared.channels[c].min_V = fx.config["span_V"][c == 0 ? "x" : c == 1 ? "y" : "z"][0];
      shared.channels[c].max_V = fx.config["span_V"][c == 0 ? "x" : c == 1 ? "y" : "z"][1];
    }
    FrameConfig f;
    ASSERT_FALSE(read_dac_frame({{"dac", fx.config}}, shared, false, &f).has_value());
    SampleFrame frame;
    encode_sample(f, fx.volts, &frame);
    SpidevMessage m;
    build_transfers(frame, {2000000, 3}, &m);
    ASSERT_EQ(m.count, static_cast<int>(fx.words.size()));
    for (int i = 0; i < m.count; ++i) {
      const spi_ioc_transfer& x = m.xfer[i];
      const std::string& bits = fx.words[i];
      ASSERT_EQ(x.len * 8, bits.size()) << "transfer " << i;
      const auto* tx = reinterpret_cast<const std::uint8_t*>(static_cast<std::uintptr_t>(x.tx_buf));
      for (std::size_t b = 0; b < x.len; ++b)  // MSB first: byte b is bits 8b … 8b+7
        EXPECT_EQ(tx[b], test::bits_value(bits.substr(8 * b, 8)))
            << "transfer " << i << " byte " << b;
      EXPECT_EQ(x.rx_buf, 0u);
      EXPECT_EQ(x.speed_hz, 2000000u);
      EXPECT_EQ(x.delay_usecs, 3u);
      EXPECT_EQ(x.bits_per_word, 8u);
      EXPECT_EQ(x.cs_change, i + 1 < m.count ? 1u : 0u);  // SYNC rises after every word
    }
  }
}

TEST(Spidev, TheModeByteIsTheKernelsSpiMode) {
  EXPECT_EQ(spidev_mode({true, false}), SPI_MODE_2);
  EXPECT_EQ(spidev_mode({false, true}), SPI_MODE_1);
}

json spidev_options(const std::string& device) {
  return {{"device", device}, {"dac", {{"type", "dac8568"}}}};
}

TEST(Spidev, WithoutTheDeviceConfigureSaysSo) {
  SpidevDriver d;
  auto r = d.configure(spidev_options("/dev/spidev0.0"), 10e3);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "driver.options.device");
  EXPECT_NE(r.error().message().find("cannot open SPI device /dev/spidev0.0: No such file"),
            std::string::npos)
      << r.error().message();
  EXPECT_EQ(d.activate(), DriverCode::kDeviceError);  // never configured
}

TEST(Spidev, BadOptionsAreNamed) {
  SpidevDriver d;
  json o = spidev_options("/dev/null");
  o["dac"] = {{"type", "ad5791"}};
  EXPECT_EQ(d.configure(o, 10e3).error().field, "driver.options.dac.type");
  o = spidev_options("/dev/null");
  o["dac"]["update"] = "ldac";
  EXPECT_EQ(d.configure(o, 10e3).error().field, "driver.options.dac.update");
  o = spidev_options("/dev/null");
  o["speed_hz"] = 1e9;
  EXPECT_EQ(d.configure(o, 10e3).error().field, "driver.options.speed_hz");
  EXPECT_EQ(d.configure(spidev_options("/dev/null"), 20e3).error().field,
            "driver.options.max_update_rate_hz");
  EXPECT_EQ(d.configure(spidev_options("/tmp"), 10e3).error().field, "driver.options.device");
  EXPECT_EQ(d.configure({{"dac", {{"type", "ad5686"}}}}, 10e3).error().field,
            "driver.options.device");
}

TEST(Spidev, ACharacterDeviceThatIsNotSpiFailsAtActivateWithTheReason) {
  auto d = make_driver("spidev");
  ASSERT_NE(d, nullptr);
  auto r = d->configure(spidev_options("/dev/null"), 10e3);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->max_update_rate_hz, kSpidevDefaultRateHz);
  EXPECT_EQ(d->activate(), DriverCode::kDeviceError);
  EXPECT_NE(d->last_error().find("SPI_IOC_WR_MODE failed"), std::string::npos) << d->last_error();
}

}  // namespace
}  // namespace spmscan
