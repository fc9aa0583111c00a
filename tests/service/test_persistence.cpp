// test_persistence.cpp: tunables.json — round trip, atomic replace, corrupt files, clamped limits.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/methods.hpp"
#include "api/persistence.hpp"
#include "config/config.hpp"
#include "temp_dir.hpp"

namespace spmscan::api {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// One temp dir per test, with the prefix of this file's tests.
struct TempDir : test::TempDir {
  TempDir() : test::TempDir("persist") {}
};
using test::read_text;

config::DaemonConfig default_config(const std::string& state_dir) {
  auto c = config::load("");
  EXPECT_TRUE(c.ok());
  config::DaemonConfig cfg = c.value();
  cfg.state_dir = state_dir;
  return cfg;
}

TEST(Persistence, RoundTrip) {
  TempDir dir;
  Persistence p(dir.path() + "/state");  // created on the first save
  std::vector<std::string> warnings;
  p.load(&warnings);
  EXPECT_TRUE(p.tunables().empty());
  ASSERT_TRUE(p.merge({{"frame", {{"size_x_nm", 500}}}}).ok());
  ASSERT_TRUE(p.merge({{"hce_enabled", false}}).ok());
  Persistence q(dir.path() + "/state");
  q.load(&warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(q.tunables(), json({{"frame", {{"size_x_nm", 500}}}, {"hce_enabled", false}}));
  EXPECT_TRUE(q.has("frame"));
  EXPECT_FALSE(q.has("drift"));
}

TEST(Persistence, AtomicReplaceLeavesNoTemporary) {
  TempDir dir;
  Persistence p(dir.path());
  ASSERT_TRUE(p.save({{"profile", "a"}}).ok());
  ASSERT_TRUE(p.save({{"profile", "b"}}).ok());
  EXPECT_EQ(json::parse(read_text(p.path())), json({{"profile", "b"}}));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path()))
    names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"tunables.json"});
  // Merge patch: null removes a key.
  ASSERT_TRUE(p.merge({{"profile", nullptr}, {"mode", {{"mode", "circle"}}}}).ok());
  EXPECT_EQ(json::parse(read_text(p.path())), json({{"mode", {{"mode", "circle"}}}}));
}

TEST(Persistence, SaveFailureChangesNothing) {
  TempDir dir;
  const std::string blocker = dir.path() + "/file";
  std::ofstream(blocker) << "x";
  Persistence p(blocker + "/state");  // a directory under a regular file cannot exist
  EXPECT_FALSE(p.merge({{"hce_enabled", true}}).ok());
  EXPECT_TRUE(p.tunables().empty());
}

TEST(Persistence, CorruptFileIsIgnoredAndKept) {
  TempDir dir;
  Persistence p(dir.path());
  std::ofstream(p.path()) << "{\"frame\": {";
  std::vector<std::string> warnings;
  p.load(&warnings);
  EXPECT_TRUE(p.tunables().empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("corrupt"), std::string::npos);
  EXPECT_FALSE(fs::exists(p.path()));
  EXPECT_EQ(read_text(p.path() + ".bad"), "{\"frame\": {");
  // Not an object is corrupt too.
  std::ofstream(p.path()) << "[1, 2]";
  warnings.clear();
  p.load(&warnings);
  EXPECT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(p.tunables().empty());
}

TEST(Persistence, ResetRemovesTheFile) {
  TempDir dir;
  Persistence p(dir.path());
  ASSERT_TRUE(p.merge({{"hce_enabled", false}}).ok());
  ASSERT_TRUE(fs::exists(p.path()));
  ASSERT_TRUE(p.reset().ok());
  EXPECT_FALSE(fs::exists(p.path()));
  EXPECT_TRUE(p.tunables().empty());
  EXPECT_TRUE(p.reset().ok());  // nothing to remove is fine
}

TEST(Persistence, TunablesOverrideDefaultsButNeverHardLimits) {
  TempDir dir;
  const config::DaemonConfig cfg = default_config(dir.path());
  Persistence p(dir.path());
  ASSERT_TRUE(
      p.save({{"frame", {{"size_x_nm", 400}, {"pixels_per_line", 64}}},
              {"hce_enabled", false},
              {"limits", {{"x", {{"min_V", -500}, {"max_V", 200}}}, {"size_slew_nm_s", 1e9}}}})
          .ok());
  Persistence q(dir.path());
  std::vector<std::string> warnings;
  const engine::Settings s = initial_settings(cfg, q, &warnings);
  EXPECT_DOUBLE_EQ(s.window.size_x_nm, 400);
  EXPECT_EQ(s.trajectory.frame.pixels_per_line, 64);
  EXPECT_EQ(s.trajectory.frame.lines, 128);  // not persisted: the config's
  EXPECT_FALSE(s.hce_enabled);
  EXPECT_DOUBLE_EQ(s.limits.channel[0].max_V, 200);                           // narrowed: kept
  EXPECT_DOUBLE_EQ(s.limits.channel[0].min_V, -300);                          // wider: clamped
  EXPECT_DOUBLE_EQ(s.limits.size_slew_nm_s, cfg.hard_limits.size_slew_nm_s);  // clamped
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("/limits/x/min_V"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("/limits/size_slew_nm_s"), std::string::npos) << warnings[1];
}

TEST(Persistence, InvalidSectionIsReportedAndSkipped) {
  TempDir dir;
  const config::DaemonConfig cfg = default_config(dir.path());
  Persistence p(dir.path());
  ASSERT_TRUE(p.save({{"frame", {{"size_x_nm", 400}, {"lines", -1}}},
                      {"profile", "gone"},
                      {"mode", {{"mode", "spiral"}}}})
                  .ok());
  std::vector<std::string> warnings;
  const engine::Settings s = initial_settings(cfg, p, &warnings);
  EXPECT_DOUBLE_EQ(s.window.size_x_nm, 1000);  // the whole bad section is ignored
  EXPECT_EQ(s.profile, "default");
  EXPECT_EQ(s.trajectory.mode, ScanMode::kSpiral);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("/profile"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("/frame/lines"), std::string::npos) << warnings[1];
}

}  // namespace
}  // namespace spmscan::api
