// test_model_creep.cpp: the profile's creep law per axis through model.set/get, validation by
// path, profiles, persistence (tunables.json) and the config (issue 12 §2).
#include "codec/model_json.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

json log_law(double gamma) {
  return {{"law", "log"}, {"gamma_per_decade", gamma}, {"t0_s", 0.05}, {"horizon_s", 1000.0}};
}

TEST(ModelCreep, ModelSetTakesALogLawPerAxisAndReadsItBack) {
  Rig rig;
  const json r = rig.call("model.set", {{"creep", {{"x", log_law(0.02)}}}});
  ASSERT_TRUE(r.contains("model")) << r.dump();
  const json c = rig.call("model.get")["creep"];
  EXPECT_EQ(c["x"], log_law(0.02)) << c.dump();
  EXPECT_TRUE(c["y"].is_null());
  const auto& s = rig.engine->settings();
  ASSERT_TRUE(s.creep[0].has_value());
  EXPECT_EQ(s.creep[0]->gamma_per_decade, 0.02);
  EXPECT_EQ(s.creep[0]->t0_s, 0.05);
  EXPECT_FALSE(s.creep[1].has_value());
  // A partial member keeps the others; null turns one axis off, null for creep both.
  rig.call("model.set", {{"creep", {{"x", {{"gamma_per_decade", 0.01}}}, {"y", log_law(0.03)}}}});
  EXPECT_EQ(rig.engine->settings().creep[0]->t0_s, 0.05);
  EXPECT_EQ(rig.engine->settings().creep[0]->gamma_per_decade, 0.01);
  rig.call("model.set", {{"creep", {{"x", nullptr}}}});
  EXPECT_FALSE(rig.engine->settings().creep[0].has_value());
  EXPECT_TRUE(rig.engine->settings().creep[1].has_value());
  rig.call("model.set", {{"creep", nullptr}});
  EXPECT_FALSE(rig.engine->settings().creep[1].has_value());
}

TEST(ModelCreep, BadValuesAreRefusedNamingTheFieldAndChangeNothing) {
  Rig rig;
  rig.call("model.set", {{"creep", {{"x", log_law(0.02)}}}});
  const auto before = rig.engine->settings().creep;
  const struct {
    json creep;
    const char* field;
  } cases[] = {
      {{{"x", {{"gamma_per_decade", 0.5}}}}, "/creep/x/gamma_per_decade"},
      {{{"x", {{"t0_s", 0.0}}}}, "/creep/x/t0_s"},
      {{{"y", {{"horizon_s", 1e7}}}}, "/creep/y/horizon_s"},
      {{{"x", {{"t0_s", 1.0}, {"horizon_s", 5.0}}}}, "/creep/x/horizon_s"},  // < 10·t0_s
      {{{"x", {{"law", "power"}}}}, "/creep/x/law"},
      {{{"x", {{"tau_s", {1.0}}}}}, "/creep/x/tau_s"},
      {{{"z", log_law(0.01)}}, "/creep/z"},
      {{{"x", 3}}, "/creep/x"},
      {json(1.0), "/creep"},
  };
  for (const auto& c : cases) {
    const json e = rig.error("model.set", {{"creep", c.creep}});
    EXPECT_EQ(e["data"]["field"], c.field) << e.dump();
    EXPECT_EQ(rig.engine->settings().creep, before) << c.field;
  }
}

TEST(ModelCreep, ProfilesPersistenceAndTheConfigCarryTheLaw) {
  Rig rig;
  rig.call("model.set", {{"creep", {{"y", log_law(0.025)}}}});
  rig.call("model.profiles", {{"action", "save"}, {"name", "creepy"}});
  rig.call("model.profiles", {{"action", "select"}, {"name", "default"}});
  EXPECT_FALSE(rig.engine->settings().creep[1].has_value());
  rig.call("model.profiles", {{"action", "select"}, {"name", "creepy"}});
  ASSERT_TRUE(rig.engine->settings().creep[1].has_value());
  EXPECT_EQ(rig.engine->settings().creep[1]->gamma_per_decade, 0.025);
  api::Persistence again(rig.cfg.state_dir);
  std::vector<std::string> warnings;
  const engine::Settings s = api::initial_settings(rig.cfg, again, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(s.creep[1].has_value());
  EXPECT_EQ(s.creep[1]->horizon_s, 1000.0);

  json j = json::parse(config::embedded_default());
  j["profiles"]["c"] = {{"creep", {{"x", log_law(0.01)}}}};
  auto cfg = config::parse(j.dump(), "test.json");
  ASSERT_TRUE(cfg.ok()) << cfg.error().message();
  ASSERT_TRUE(cfg.value().profiles.at("c").creep[0].has_value());
  j["profiles"]["c"] = {{"creep", {{"x", {{"gamma_per_decade", -1}}}}}};
  cfg = config::parse(j.dump(), "test.json");
  ASSERT_FALSE(cfg.ok());
  EXPECT_EQ(cfg.error().field, "/profiles/c/creep/x/gamma_per_decade");
}

}  // namespace
}  // namespace spmscan::service_test
