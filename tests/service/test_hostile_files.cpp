// test_hostile_files.cpp: a config or tunables.json with an overflowing number, deep nesting, a
// NUL byte, invalid UTF-8 or a duplicate key is refused with a message naming it — never an abort.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/persistence.hpp"
#include "config/config.hpp"
#include "temp_dir.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Hostile {
  std::string name;
  std::string text;
  std::string expected;  // in the message
};

std::string deep(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

// Bad texts shaped like a config, each with the words its message must hold.
std::vector<Hostile> hostile_texts() {
  return {
      {"overflow", R"({"engine": {"sample_rate_hz": 1e400}})",
       "number overflow at byte 30: 1e400 is beyond ±1.8e308"},
      {"negative overflow", R"({"engine": {"period_s": -1e400}})", "-1e400 is beyond"},
      {"2e308", R"({"limits": {"x": {"max_V": 2e308}}})", "2e308 is beyond"},
      {"309 digits", R"({"engine": {"cpu": )" + std::string(309, '9') + "}}", "number overflow"},
      {"deep", R"({"driver": {"name": "sim", "options": {"a": )" + deep(100000) + "}}}",
       "nesting deeper than 64 levels at byte"},
      {"nul", std::string("{\"log_level\": \"info\"}") + '\0' + "{}", "NUL byte at byte 21"},
      {"utf-8", "{\"log_level\": \"inf\xc0\xafo\"}", "invalid UTF-8 at byte 18"},
      {"duplicate", R"({"log_level": "info", "log_level": "off"})",
       "duplicate key at byte 22: \"log_level\" appears twice"},
  };
}

TEST(HostileConfig, EachBadTextIsACleanError) {
  for (const Hostile& h : hostile_texts()) {
    auto r = config::parse(h.text, "bad.json");
    ASSERT_FALSE(r.ok()) << h.name;
    EXPECT_EQ(r.error().field, "bad.json") << h.name;
    const std::string message = r.error().message();
    EXPECT_NE(message.find(h.expected), std::string::npos) << h.name << ": " << message;
  }
}

TEST(HostileConfig, MultiLineConfigNamesTheLine) {
  auto r = config::parse("{\n  \"engine\": {\n    \"period_s\": 1e400\n  }\n}\n", "bad.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("at byte 32 (line 3, column 17)"), std::string::npos)
      << r.error().message();
}

TEST(HostileConfig, TcpAddressMustBeAnAddressLiteral) {
  json j = json::parse(config::embedded_default());
  for (const std::string bad : {"localhost", "127.0.0.1.5", "", "::g"}) {
    j["api"]["tcp"]["address"] = bad;
    auto r = config::parse(j.dump(), "test.json");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().field, "/api/tcp/address");
    EXPECT_EQ(r.error().value, "\"" + bad + "\"");
    EXPECT_NE(r.error().allowed.find("an IPv4 or IPv6 address literal"), std::string::npos);
  }
  // A non-loopback literal parses too, once allow_remote says it is meant (the access rule).
  j["api"]["tcp"]["allow_remote"] = true;
  for (const std::string good : {"127.0.0.1", "::1", "0.0.0.0", "fe80::1"}) {
    j["api"]["tcp"]["address"] = good;
    auto r = config::parse(j.dump(), "test.json");
    EXPECT_TRUE(r.ok()) << good << ": " << (r.ok() ? "" : r.error().message());
  }
}

TEST(HostileConfig, ShippedConfigFitsTheDepthLimit) {
  // The embedded default equals config/spmscand.json (test_config checks that).
  EXPECT_TRUE(config::parse(config::embedded_default(), "(embedded default)").ok());
}

// One temp dir per test, with the prefix of this file's tests.
struct TempDir : test::TempDir {
  TempDir() : test::TempDir("hostile") {}
};
using test::read_text;

TEST(HostileTunables, EachBadFileIsSetAsideWithAWarning) {
  for (const Hostile& h : hostile_texts()) {
    TempDir dir;
    api::Persistence p(dir.path());
    std::ofstream(p.path(), std::ios::binary) << h.text;
    std::vector<std::string> warnings;
    p.load(&warnings);
    EXPECT_TRUE(p.tunables().empty()) << h.name;
    ASSERT_EQ(warnings.size(), 1u) << h.name;
    EXPECT_NE(warnings[0].find("is corrupt"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find(h.expected), std::string::npos) << h.name << ": " << warnings[0];
    EXPECT_FALSE(fs::exists(p.path())) << h.name;
    EXPECT_EQ(read_text(p.path() + ".bad"), h.text) << h.name;
    // The next start finds no file: no crash loop, no warning.
    warnings.clear();
    p.load(&warnings);
    EXPECT_TRUE(warnings.empty()) << h.name;
  }
}

TEST(HostileTunables, ParseTextIsPure) {
  auto ok = api::Persistence::parse_text(R"({"hce_enabled": false})");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.value(), json({{"hce_enabled", false}}));
  auto array = api::Persistence::parse_text("[1]");
  ASSERT_FALSE(array.ok());
  EXPECT_EQ(array.error().reason, "not a JSON object");
  for (const Hostile& h : hostile_texts()) {
    auto r = api::Persistence::parse_text(h.text);
    ASSERT_FALSE(r.ok()) << h.name;
    EXPECT_NE(r.error().reason.find(h.expected), std::string::npos) << r.error().reason;
  }
}

}  // namespace
}  // namespace spmscan
