// test_gpio_dac.cpp: the gpio_dac driver — its configure errors (no GPIO chip here, a line
// used twice, a DAC's missing bits), the samples it bit-bangs on the recording back end, and
// the interlock's fault event.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "blocks.hpp"
#include "drivers/driver.hpp"
#include "fixtures/dac_fixture.hpp"
#include "fixtures/gpio_rig.hpp"
#include "scan/raster.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

ParamError configure_error(const json& options, double rate = 20e3) {
  GpioDacDriver d;
  auto r = d.configure(options, rate);
  EXPECT_FALSE(r.ok()) << options.dump();
  return r.ok() ? ParamError{} : r.error();
}

TEST(GpioDac, IsRegistered) {
  EXPECT_NE(make_driver("gpio_dac"), nullptr);
  EXPECT_NE(driver_names().find("gpio_dac"), std::string::npos);
}

TEST(GpioDac, WithoutAGpioChipConfigureNamesTheChipItLookedFor) {
  json o = test::gpio_ad5686_options();
  o["backend"] = "libgpiod";
  ParamError e = configure_error(o);
  EXPECT_EQ(e.field, "driver.options.chip");
  EXPECT_NE(e.message().find("no GPIO chip \"gpiochip0\""), std::string::npos) << e.message();
  o["chip"] = "pinctrl-bcm2711";
  e = configure_error(o);
  EXPECT_NE(e.message().find("\"pinctrl-bcm2711\""), std::string::npos) << e.message();
}

TEST(GpioDac, BadWiringIsNamed) {
  json o = test::gpio_ad5686_options();
  o["lines"]["ldac"] = 11;  // SCLK's line
  ParamError e = configure_error(o);
  EXPECT_EQ(e.field, "driver.options.lines.ldac");
  EXPECT_NE(e.message().find("also driver.options.lines.sclk"), std::string::npos) << e.message();

  o = test::gpio_ad5686_options();
  o["lines"]["interlock"] = 8;  // CS's line
  e = configure_error(o);
  EXPECT_EQ(e.field, "driver.options.lines.interlock");

  o = test::gpio_ad5686_options();
  o["lines"].erase("sdi");
  EXPECT_EQ(configure_error(o).field, "driver.options.lines.sdi");

  o = test::gpio_ad5686_options();
  o["lines"]["cs"] = {8, 7, 9};  // three chip selects for a four-channel DAC
  e = configure_error(o);
  EXPECT_EQ(e.field, "driver.options.lines.cs");
  EXPECT_NE(e.message().find("1 for the ad5686"), std::string::npos) << e.message();

  o = test::gpio_ad5686_options();
  o["dac"] = {{"type", "ad5791"}};  // one AD5791 per axis needs three chip selects
  EXPECT_EQ(configure_error(o).field, "driver.options.lines.cs");

  o = test::gpio_ad5686_options();
  o["lines"]["sclk"] = -1;
  EXPECT_EQ(configure_error(o).field, "driver.options.lines.sclk");
}

TEST(GpioDac, BadFrameAndRateAreNamed) {
  json o = test::gpio_ad5686_options();
  o["dac"]["bits"] = 20;
  EXPECT_EQ(configure_error(o).field, "driver.options.dac.bits");
  o = test::gpio_ad5686_options();
  o["dac"]["prefix"] = 0;
  EXPECT_EQ(configure_error(o).field, "driver.options.dac.prefix");
  o = test::gpio_ad5686_options();
  o["dac"]["type"] = "ltc2758";
  EXPECT_EQ(configure_error(o).field, "driver.options.dac.type");
  o = test::gpio_ad5686_options();
  o["lines"].erase("ldac");
  o["dac"]["update"] = "ldac";
  EXPECT_EQ(configure_error(o).field, "driver.options.dac.update");
  // Above the declared rate, with the numbers.
  const ParamError e = configure_error(test::gpio_ad5686_options(), 2 * kGpioDacDefaultRateHz);
  EXPECT_EQ(e.field, "driver.options.max_update_rate_hz");
  EXPECT_NE(e.message().find("80000"), std::string::npos) << e.message();  // the sample rate
  o = test::gpio_ad5686_options();
  o["backend"] = "libgpiod";
  o["recording"] = {{"interlock_at_sample", 5}};
  EXPECT_EQ(configure_error(o).field, "driver.options.recording");
  o = test::gpio_ad5686_options();
  o["backend"] = "mmap";
  EXPECT_EQ(configure_error(o).field, "driver.options.backend");
}

TEST(GpioDac, DeclaresTheMeasuredRateAndARejectedConfigChangesNothing) {
  GpioDacDriver d;
  auto r = d.configure(test::gpio_ad5686_options(), 20e3);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->name, "gpio_dac");
  EXPECT_EQ(r->max_update_rate_hz, kGpioDacDefaultRateHz);
  json bad = test::gpio_ad5686_options();
  bad["lines"]["sdi"] = 11;
  EXPECT_FALSE(d.configure(bad, 20e3).ok());
  EXPECT_EQ(d.gpio().wiring.sdi, 1);  // the earlier wiring: SDI is output 1 (offset 10)
  EXPECT_EQ(d.gpio().lines.offsets[1], 10u);
}

// The code the AD5686 gets for v over the default span −300 … 300 V (X, Y): the data sheet's
// straight binary, V = span · D / 2^16 over 65535 steps.
std::uint32_t ad5686_code(double v) {
  return static_cast<std::uint32_t>(std::lround((v + 300.0) / 600.0 * 65535.0));
}

TEST(GpioDac, EverySampleIsOneFrameOfThreeWordsThenLdac) {
  GpioDacDriver d;
  json o = test::gpio_ad5686_options();
  o["pace"] = false;
  ASSERT_TRUE(d.configure(o, 20e3).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  test::BlockData b(0, 64, 20e3);
  ASSERT_EQ(d.write(b.block), DriverCode::kOk);
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  const auto ev = test::decode_recording(d);
  // The start outputs (park, 0 V) and 64 samples, each three words and one LDAC pulse.
  ASSERT_EQ(ev.size(), 4u * 65u);
  for (std::size_t s = 0; s < 65; ++s) {
    for (int k = 0; k < 3; ++k) {
      const std::string& w = ev[4 * s + k].text;
      ASSERT_EQ(w.size(), 3u + 24u) << w;
      EXPECT_EQ(w.substr(3, 4), "0001") << "write input register, sample " << s;
      EXPECT_EQ(w.substr(7, 4), k == 0 ? "0001" : k == 1 ? "0010" : "1000") << s;
      const double v = s == 0 ? 0.0 : b.volts[k][s - 1];
      const std::uint32_t code =
          k < 2 ? ad5686_code(v)
                : static_cast<std::uint32_t>(std::lround((v + 10.0) / 20.0 * 65535.0));
      EXPECT_EQ(test::bits_value(w.substr(11)), code) << "sample " << s << " axis " << k;
    }
    EXPECT_EQ(ev[4 * s + 3].text, "ldac");
  }
  // A line-sync rise per kLineStart sample, a frame-sync rise per kFrameStart one.
  int line_starts = 0, frame_starts = 0, pixels = 0;
  for (const RasterTag& t : b.tags) {
    line_starts += (t.flags & RasterFlag::kLineStart) != 0;
    frame_starts += (t.flags & RasterFlag::kFrameStart) != 0;
    pixels += t.pixel != kNoPixel;
  }
  int rises[3] = {0, 0, 0};
  const SpiWiring& w = d.gpio().wiring;
  for (const LineTransition& t : d.recording()->transitions()) {
    rises[0] += t.line == w.line_sync && t.level;
    rises[1] += t.line == w.frame_sync && t.level;
    rises[2] += t.line == w.pixel_clock && t.level;
  }
  EXPECT_EQ(rises[0], line_starts);
  EXPECT_EQ(rises[1], frame_starts);
  EXPECT_EQ(rises[2], pixels);
  EXPECT_GT(line_starts, 0);
}

TEST(GpioDac, Ad5791GetsItsControlRegisterAfterTheStartOutputs) {
  GpioDacDriver d;
  json o = test::gpio_ad5686_options();
  o["lines"]["cs"] = {8, 7, 9};
  o["dac"] = {{"type", "ad5791"}};
  ASSERT_TRUE(d.configure(o, 20e3).ok());
  d.assume_outputs({150.0, -300.0, 10.0});  // the page's outputs: no jump to park
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  const auto ev = test::decode_recording(d);
  // DAC register 001 of each chip, LDAC, then control register 010: BIN/2sC and RBUF set.
  const std::vector<std::string> expected = {
      "w0:0001"
      "1011"
      "1111"
      "1111"
      "1111"
      "1111",  // 150 V of ±300 V: 0.75 · 1048575 → 0xBFFFF
      "w1:0001"
      "0000"
      "0000"
      "0000"
      "0000"
      "0000",  // −300 V: code 0
      "w2:0001"
      "1111"
      "1111"
      "1111"
      "1111"
      "1111",  // +10 V of ±10 V: full scale
      "ldac",
      "w0:0010"
      "0000"
      "0000"
      "0000"
      "0001"
      "0010",
      "w1:0010"
      "0000"
      "0000"
      "0000"
      "0001"
      "0010",
      "w2:0010"
      "0000"
      "0000"
      "0000"
      "0001"
      "0010"};
  std::vector<std::string> got;
  for (const auto& e : ev)
    got.push_back(e.text);
  EXPECT_EQ(got, expected);
}

TEST(GpioDac, TheInterlockRaisesOneFaultEventAtItsSample) {
  GpioDacDriver d;
  json o = test::gpio_ad5686_options();
  o["pace"] = false;
  o["recording"] = {{"interlock_at_sample", 50}};
  ASSERT_TRUE(d.configure(o, 20e3).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  test::BlockData b(1000, 100, 20e3);
  ASSERT_EQ(d.write(b.block), DriverCode::kOk);
  DriverFault f;
  bool got = false;
  for (int i = 0; i < 2000 && !got; ++i) {
    got = d.poll_fault(&f);
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(f.kind, DriverFaultKind::kInterlock);
  EXPECT_EQ(f.reachable, kAllChannels);  // the DAC still takes frames: the engine parks all
  EXPECT_EQ(f.sample, 1049u);            // the 50th sample output
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  EXPECT_FALSE(d.poll_fault(&f));  // once
}

}  // namespace
}  // namespace spmscan
