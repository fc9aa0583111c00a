// options_test.cpp: configure() of every driver — defaults, and errors naming path, value, range.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "drivers/driver.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

ParamError configure_error(const std::string& driver, const json& options, double rate = 1e5) {
  auto d = make_driver(driver);
  auto r = d->configure(options, rate);
  EXPECT_FALSE(r.ok()) << driver << " accepted " << options.dump();
  return r.ok() ? ParamError{} : r.error();
}

TEST(DriverRegistry, MakesEachNamedDriverAndNothingElse) {
  EXPECT_EQ(driver_names(), "file, gpio_dac, modbus, null, sim, spidev");
  for (const char* name : {"file", "gpio_dac", "modbus", "null", "sim", "spidev"}) {
    auto d = make_driver(name);
    ASSERT_NE(d, nullptr) << name;
  }
  EXPECT_EQ(make_driver("no_such_driver"), nullptr);
}

TEST(DriverOptions, DefaultsAreDeclaredInTheInfo) {
  auto d = make_driver("null");
  auto r = d->configure(json::object(), 1e5);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->name, "null");
  EXPECT_EQ(r->channels[0].min_V, -300.0);
  EXPECT_EQ(r->channels[1].max_V, 300.0);
  EXPECT_EQ(r->channels[2].max_V, 10.0);
  EXPECT_EQ(r->channels[0].park_V, 0.0);
  EXPECT_DOUBLE_EQ(r->channels[0].resolution_V, 600.0 / 1048576.0);
  EXPECT_DOUBLE_EQ(r->channels[2].resolution_V, 20.0 / 1048576.0);
  EXPECT_EQ(r->max_update_rate_hz, 1e6);
  EXPECT_EQ(r->fifo_samples, 8192u);
  EXPECT_FALSE(r->has_true_position);

  auto sim = make_driver("sim");
  auto s = sim->configure(
      json{{"fifo_samples", 1000}, {"channels", {{"x", {{"min_V", -100}, {"max_V", 50}}}}}}, 1e5);
  ASSERT_TRUE(s.ok()) << s.error().message();
  EXPECT_TRUE(s->has_true_position);
  EXPECT_EQ(s->fifo_samples, 1000u);
  EXPECT_EQ(s->channels[0].min_V, -100.0);
  EXPECT_EQ(s->channels[0].max_V, 50.0);
  EXPECT_DOUBLE_EQ(s->channels[0].resolution_V, 150.0 / 1048576.0);
  EXPECT_EQ(s->channels[1].min_V, -300.0);
}

TEST(DriverOptions, ErrorsNameTheJsonPathTheValueAndTheRange) {
  ParamError e = configure_error("null", json{{"fifo_samples", 3}});
  EXPECT_EQ(e.field, "driver.options.fifo_samples");
  EXPECT_EQ(e.value, "3");
  EXPECT_EQ(e.allowed, "an integer in [16, 4194304]");

  e = configure_error("null", json{{"channels", {{"y", {{"park_V", 400.0}}}}}});
  EXPECT_EQ(e.field, "driver.options.channels.y.park_V");
  EXPECT_EQ(e.value, "400");
  EXPECT_EQ(e.allowed, "a number in [-300, 300]");

  e = configure_error("null", json{{"channels", {{"z", {{"min_V", 5}, {"max_V", 5}}}}}});
  EXPECT_EQ(e.field, "driver.options.channels.z.max_V");
  EXPECT_EQ(e.allowed, "> min_V (5)");

  e = configure_error("null", json{{"channels", {{"w", json::object()}}}});
  EXPECT_EQ(e.field, "driver.options.channels.w");
  EXPECT_EQ(e.allowed, "one of the keys x, y, z");

  e = configure_error("null", json{{"max_update_rate_hz", 5e4}});
  EXPECT_EQ(e.field, "driver.options.max_update_rate_hz");
  EXPECT_EQ(e.value, "50000");
  EXPECT_EQ(e.allowed, "≥ the sample rate 1e+05 Hz");

  e = configure_error("null", json{{"fifo_sampels", 100}});
  EXPECT_EQ(e.field, "driver.options.fifo_sampels");
  EXPECT_EQ(e.reason, "unknown option");

  e = configure_error("null", json::array());
  EXPECT_EQ(e.field, "driver.options");

  e = configure_error("file", json::object());
  EXPECT_EQ(e.field, "driver.options.path");
  e = configure_error("file", json{{"path", "/nonexistent-dir/x.csv"}});
  EXPECT_EQ(e.field, "driver.options.path");
  EXPECT_EQ(e.value, "/nonexistent-dir/x.csv");
  e = configure_error("file", json{{"path", "/tmp/x.csv"}, {"format", "xml"}});
  EXPECT_EQ(e.field, "driver.options.format");
  EXPECT_EQ(e.value, "xml");
  EXPECT_EQ(e.allowed, "\"csv\" or \"binary\"");
  e = configure_error(
      "file", json{{"path", "/tmp/x.csv"}, {"fifo_samples", 2000}, {"queue_samples", 1000}});
  EXPECT_EQ(e.field, "driver.options.queue_samples");
  EXPECT_EQ(e.allowed, "an integer in [2000, 16777216]");

  e = configure_error("sim", json{{"piezo", {{"creep", 1}}}});
  EXPECT_EQ(e.field, "driver.options.piezo.creep");
  EXPECT_EQ(e.value, "1");
  EXPECT_EQ(e.allowed, "true or false");
  e = configure_error("sim", json{{"piezo", {{"hysteresis", true}}}});
  EXPECT_EQ(e.field, "driver.options.piezo.hysteresis");
  EXPECT_EQ(e.allowed, "one of the keys creep, drift, mechanics, play, relays, self_heating");
  e = configure_error("sim", json{{"record_path", 7}});
  EXPECT_EQ(e.field, "driver.options.record_path");
}

// A refused configure leaves the previous configuration in force.
TEST(DriverOptions, ARejectedConfigureChangesNothing) {
  auto d = make_driver("null");
  ASSERT_TRUE(d->configure(json{{"fifo_samples", 100}}, 1000.0).ok());
  EXPECT_FALSE(d->configure(json{{"fifo_samples", 200}, {"max_update_rate_hz", -1}}, 1000.0).ok());
  ASSERT_EQ(d->activate(), DriverCode::kOk);
  test::BlockData b(0, 101, 1000.0);
  EXPECT_EQ(d->write(b.block), DriverCode::kQueueFull);  // still a 100-sample FIFO
  EXPECT_EQ(d->deactivate(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
