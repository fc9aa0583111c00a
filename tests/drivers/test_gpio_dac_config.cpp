// test_gpio_dac_config.cpp: the shipped example configs config/gpio-dac.json and
// config/spidev.json — on this machine (no GPIO chip, no SPI controller) each fails with the
// clear error; gpio-dac.json on the recording back end configures and scans through the engine.
#include <gtest/gtest.h>

#include <fstream>

#include "drivers/spidev_driver.hpp"
#include "engine/engine_fixture.hpp"
#include "fixtures/gpio_rig.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

json read_config(const std::string& name) {
  std::ifstream in(std::string(SPMSCAN_SOURCE_DIR) + "/config/" + name);
  EXPECT_TRUE(in.good()) << name;
  return json::parse(in);
}

TEST(GpioDacConfig, TheShippedConfigNamesTheMissingChip) {
  const json c = read_config("gpio-dac.json");
  ASSERT_EQ(c["driver"]["name"], "gpio_dac");
  GpioDacDriver d;
  const auto r = d.configure(c["driver"]["options"], c["engine"]["sample_rate_hz"]);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "driver.options.chip");
  EXPECT_NE(r.error().message().find("no GPIO chip \"gpiochip0\""), std::string::npos)
      << r.error().message();
}

TEST(GpioDacConfig, OnTheRecordingBackEndTheShippedConfigScans) {
  const json c = read_config("gpio-dac.json");
  json options = c["driver"]["options"];
  options["backend"] = "recording";
  GpioDacDriver d;
  engine::EngineSetup setup = engine_test::quick_setup();
  setup.sample_rate_hz = c["engine"]["sample_rate_hz"];
  setup.rt_priority = 0;
  auto info = d.configure(options, setup.sample_rate_hz);
  ASSERT_TRUE(info.ok()) << info.error().message();
  auto e = engine::Engine::make(setup, d, info.value(), engine_test::quick_settings());
  ASSERT_TRUE(e.ok()) << e.error().message();
  auto& engine = *e.value();
  ASSERT_TRUE(engine.start().ok());
  ASSERT_TRUE(engine.scan_start().ok());
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (engine.status().frame < 1 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_GE(engine.status().frame, 1u);
  engine.shutdown();
  const auto ev = test::decode_recording(d);
  ASSERT_GT(ev.size(), 4000u);
  // Three words and an LDAC pulse per sample (unless the recording reached its cap mid-sample).
  if (d.recording()->dropped() == 0) {
    EXPECT_EQ(ev.size() % 4, 0u);
  }
}

TEST(SpidevConfig, TheShippedConfigNamesTheMissingDevice) {
  const json c = read_config("spidev.json");
  ASSERT_EQ(c["driver"]["name"], "spidev");
  SpidevDriver d;
  const auto r = d.configure(c["driver"]["options"], c["engine"]["sample_rate_hz"]);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "driver.options.device");
  EXPECT_NE(r.error().message().find("/dev/spidev0.0"), std::string::npos) << r.error().message();
  // With a character device in its place, every other option of the file is accepted.
  json options = c["driver"]["options"];
  options["device"] = "/dev/null";
  EXPECT_TRUE(d.configure(options, c["engine"]["sample_rate_hz"]).ok());
}

}  // namespace
}  // namespace spmscan
