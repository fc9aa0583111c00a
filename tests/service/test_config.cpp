// test_config.cpp: the config file — the embedded default, field errors by JSON path, paths.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "config/config.hpp"

namespace spmscan::config {
namespace {

using nlohmann::json;

// config/spmscand.json of the source tree (SPMSCAN_SOURCE_DIR, from tests/CMakeLists.txt).
std::string source_config_path() {
  return std::string(SPMSCAN_SOURCE_DIR) + "/config/spmscand.json";
}

json default_json() {
  return json::parse(embedded_default());
}

// The error of the default config with `patch` merged in (RFC 7386).
ParamError error_of(const json& patch) {
  json j = default_json();
  j.merge_patch(patch);
  auto r = parse(j.dump(), "test.json");
  EXPECT_FALSE(r.ok()) << "accepted: " << patch.dump();
  return r.ok() ? ParamError{} : r.error();
}

TEST(Config, EmbeddedDefaultIsValid) {
  auto r = load("");
  ASSERT_TRUE(r.ok()) << r.error().message();
  const DaemonConfig& c = r.value();
  EXPECT_EQ(c.source, "(embedded default)");
  EXPECT_EQ(c.driver, "sim");
  EXPECT_EQ(c.driver_options, nlohmann::json({{"fifo_samples", 16384}}));  // README: the lead
  EXPECT_DOUBLE_EQ(c.setup.sample_rate_hz, 1e5);
  EXPECT_DOUBLE_EQ(c.setup.period_s, 4e-3);
  EXPECT_EQ(c.setup.lead_periods, 32);
  ASSERT_EQ(c.profiles.count("default"), 1u);
  for (const LoopParams& p : c.profiles.at("default").loops) {
    EXPECT_DOUBLE_EQ(p.a, 31.26);
    EXPECT_DOUBLE_EQ(p.bx, 299.91);
    EXPECT_DOUBLE_EQ(p.by, 953.93);
    EXPECT_EQ(p.m, 1);
    EXPECT_EQ(p.n, 5);
  }
  EXPECT_EQ(c.defaults.loops, c.profiles.at("default").loops);
  EXPECT_DOUBLE_EQ(c.defaults.window.size_x_nm, 1000);
  EXPECT_EQ(c.defaults.trajectory.frame.pixels_per_line, 128);
  EXPECT_EQ(c.defaults.trajectory.frame.lines, 128);
  EXPECT_DOUBLE_EQ(c.defaults.trajectory.frame.line_rate_hz, 2);
  EXPECT_DOUBLE_EQ(c.defaults.trajectory.frame.overscan, 0.05);
  EXPECT_DOUBLE_EQ(c.defaults.trajectory.frame.sample_rate_hz, 1e5);
  EXPECT_DOUBLE_EQ(c.hard_limits.channel[0].max_V, 300);
  EXPECT_DOUBLE_EQ(c.hard_limits.channel[2].min_V, -10);
  EXPECT_NEAR(c.hard_limits.rotation_slew_rad_s, 60 * 3.14159265358979 / 180, 1e-12);
  EXPECT_DOUBLE_EQ(c.defaults.limits.channel[1].slew_V_per_s, 2e5);
  EXPECT_EQ(c.voltage_reference, "amplifier_output");
}

TEST(Config, ShippedFileEqualsEmbeddedDefault) {
  std::ifstream in(source_config_path(), std::ios::binary);
  ASSERT_TRUE(in) << source_config_path();
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), std::string(embedded_default()));
  auto r = load(source_config_path());
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value().source, source_config_path());
}

TEST(Config, OutOfRangeNamesPathValueAndRange) {
  const ParamError e = error_of({{"engine", {{"sample_rate_hz", 5e6}}}});
  EXPECT_EQ(e.field, "/engine/sample_rate_hz");
  EXPECT_EQ(e.value, "5000000.0");
  EXPECT_EQ(e.allowed, "1000 … 200000 Hz");
  EXPECT_NE(
      e.message().find("/engine/sample_rate_hz = 5000000.0 is invalid: allowed 1000 … 200000"),
      std::string::npos)
      << e.message();
}

TEST(Config, WrongTypeIsRefused) {
  ParamError e = error_of({{"engine", {{"lock_memory", "yes"}}}});
  EXPECT_EQ(e.field, "/engine/lock_memory");
  EXPECT_EQ(e.allowed, "true or false");
  e = error_of({{"defaults", {{"frame", {{"lines", 12.5}}}}}});
  EXPECT_EQ(e.field, "/defaults/frame/lines");
  EXPECT_NE(e.reason.find("not an integer"), std::string::npos);
  e = error_of({{"api", {{"tcp", {{"port", "7766"}}}}}});
  EXPECT_EQ(e.field, "/api/tcp/port");
  e = error_of({{"limits", 3}});
  EXPECT_EQ(e.field, "/limits");
}

TEST(Config, UnknownKeyIsRefused) {
  ParamError e = error_of({{"engine", {{"sample_rate", 1e5}}}});
  EXPECT_EQ(e.field, "/engine/sample_rate");
  EXPECT_NE(e.reason.find("unknown key"), std::string::npos);
  EXPECT_NE(e.allowed.find("sample_rate_hz"), std::string::npos);
  e = error_of({{"colour", "blue"}});
  EXPECT_EQ(e.field, "/colour");
  e = error_of({{"limits", {{"x", {{"max_v", 10}}}}}});
  EXPECT_EQ(e.field, "/limits/x/max_v");
}

TEST(Config, BadLoopInsideProfileNamesItsPath) {
  ParamError e = error_of({{"profiles", {{"default", {{"x", {{"bx", -1}}}}}}}});
  EXPECT_EQ(e.field, "/profiles/default/x/bx");
  e = error_of({{"profiles", {{"cold", {{"y", {{"m", 2}}}}}}}});
  EXPECT_EQ(e.field, "/profiles/cold/y/m");
  e = error_of({{"profiles", {{"cold", {{"x", {{"colour", 1}}}}}}}});
  EXPECT_EQ(e.field, "/profiles/cold/x/colour");
  // A loop the model accepts but the HCE cannot invert (a Crescent, even n).
  e = error_of({{"profiles", {{"cold", {{"x", {{"n", 2}}}}}}}});
  EXPECT_EQ(e.field, "/profiles/cold/x");
  e = error_of({{"profiles", {{"default", {{"minor_split_exponent", 9}}}}}});
  EXPECT_EQ(e.field, "/profiles/default/minor_split_exponent");
}

TEST(Config, CrossFieldChecks) {
  ParamError e = error_of({{"limits", {{"x", {{"min_V", 400}}}}}});
  EXPECT_EQ(e.field, "/limits/x/max_V");
  e = error_of({{"limits", {{"z", {{"park_V", 20}}}}}});
  EXPECT_EQ(e.field, "/limits/z/park_V");
  e = error_of({{"defaults", {{"profile", "missing"}}}});
  EXPECT_EQ(e.field, "/defaults/profile");
  e = error_of({{"engine", {{"period_s", 1.5e-3 + 1e-6}}}});
  EXPECT_EQ(e.field, "/engine/period_s");
  e = error_of({{"defaults", {{"frame", {{"tip_speed_nm_s", 5000}}}}}});
  EXPECT_EQ(e.field, "/defaults/frame/tip_speed_nm_s");  // line_rate_hz is given too
  e = error_of({{"driver", {{"name", "nonesuch"}}}});
  EXPECT_EQ(e.field, "/driver/name");
  e = error_of({{"voltage_reference", "amplifier"}});
  EXPECT_EQ(e.field, "/voltage_reference");
  json j = default_json();
  j["profiles"].erase("default");
  auto r = parse(j.dump(), "t");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "/profiles/default");
}

TEST(Config, NotJsonIsAnError) {
  auto r = parse("{\"engine\": ", "broken.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "broken.json");
  EXPECT_FALSE(load("/nonexistent/spmscand.json").ok());
}

// Sets or clears an environment variable for one scope.
class EnvVar {
 public:
  EnvVar(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~EnvVar() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

TEST(Config, PathsFromConfigElseEnvironmentElseDefaults) {
  {
    EnvVar runtime("RUNTIME_DIRECTORY", nullptr), state("STATE_DIRECTORY", nullptr);
    auto r = load("");
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value().api.socket_path, "/run/spmscand/spmscand.sock");
    EXPECT_EQ(r.value().state_dir, "/var/lib/spmscand");
  }
  {
    EnvVar runtime("RUNTIME_DIRECTORY", "/tmp/rt"), state("STATE_DIRECTORY", "/tmp/st");
    auto r = load("");
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value().api.socket_path, "/tmp/rt/spmscand.sock");
    EXPECT_EQ(r.value().state_dir, "/tmp/st");
    json j = default_json();
    j["api"]["socket_path"] = "/srv/s.sock";
    j["state_dir"] = "/srv/state";
    auto c = parse(j.dump(), "t");
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c.value().api.socket_path, "/srv/s.sock");
    EXPECT_EQ(c.value().state_dir, "/srv/state");
  }
}

}  // namespace
}  // namespace spmscan::config
