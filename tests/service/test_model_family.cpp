// test_model_family.cpp: family loops and per-axis minor-loop laws through model.set, profiles,
// persistence, the config and model.fit (issue 11 §2), and the fit's CSV from the data directory.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "api/fit_csv.hpp"
#include "codec/model_json.hpp"
#include "schema/loop_json.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

// A backlash with gain (2020:47) in volts and nm, inside the default frame's range.
json backlash_gain() {
  return {{"family", "backlash_gain"}, {"a", 40.0},        {"bx", 300.0}, {"by", 955.0},
          {"beta_deg", 80.0},          {"gamma_deg", 60.0}};
}

// A valid loop of the family `name` with its default parameters and parts.
json default_loop(const char* name) {
  return to_json(default_family_spec(*family_by_name(name)));
}

TEST(ModelFamily, ModelSetTakesAFamilyLoopAndReadsItBack) {
  Rig rig;
  const json r = rig.call("model.set", {{"x", backlash_gain()}});
  ASSERT_TRUE(r.contains("model")) << r.dump();
  const json x = rig.call("model.get")["x"];
  EXPECT_EQ(x["family"], "backlash_gain");
  EXPECT_EQ(x["a"], 40.0);
  EXPECT_EQ(x["beta_deg"], 80.0);
  EXPECT_TRUE(rig.engine->settings().families[0].has_value());
  EXPECT_FALSE(rig.engine->settings().families[1].has_value());
  // Persisted in the family form.
  EXPECT_EQ(rig.persistence.tunables()["model"]["x"]["family"], "backlash_gain");
}

TEST(ModelFamily, RelaysAndDoubleLoopsAreRefusedWithTheHcesReasonAndChangeNothing) {
  Rig rig;
  const json before = rig.call("model.get");
  json e = rig.error("model.set", {{"y", default_loop("double_saturation")}});
  EXPECT_EQ(e["code"], -32602);
  EXPECT_EQ(e["data"]["field"], "/y/family") << e.dump();
  EXPECT_NE(e["message"].get<std::string>().find("double loop"), std::string::npos) << e.dump();
  e = rig.error("model.set", {{"x", default_loop("relay")}});
  EXPECT_EQ(e["code"], -32602);
  EXPECT_EQ(e["data"]["field"].get<std::string>().rfind("/x", 0), 0u) << e.dump();
  EXPECT_NE(e["message"].get<std::string>().find("HCE"), std::string::npos) << e.dump();
  // A bad key inside the family object is named by its path.
  e = rig.error("model.set", {{"x", {{"family", "backlash_gain"}, {"beta_deg", 120}}}});
  EXPECT_EQ(e["data"]["field"], "/x/beta_deg") << e.dump();
  EXPECT_EQ(rig.call("model.get"), before);
}

TEST(ModelFamily, MinorLoopLawIsPerAxis) {
  Rig rig;
  const json m = rig.call("model.get");
  EXPECT_EQ(m["minor_loops"]["x"], (json{{"law", "scaled"}, {"p", 1.0}}));
  rig.call("model.set", {{"minor_loops", {{"y", {{"law", "congruent"}}}, {"x", {{"p", 1.5}}}}}});
  const auto& hce = rig.engine->settings().hce;
  EXPECT_EQ(hce[0].minor_loops, MinorLoopLaw::kScaled);
  EXPECT_EQ(hce[0].minor_split_exponent, 1.5);
  EXPECT_EQ(hce[1].minor_loops, MinorLoopLaw::kCongruent);
  EXPECT_EQ(hce[1].minor_split_exponent, 1.0);
  EXPECT_EQ(rig.call("model.get")["minor_loops"]["y"]["law"], "congruent");
  const json e = rig.error("model.set", {{"minor_loops", {{"x", {{"law", "masing"}}}}}});
  EXPECT_EQ(e["data"]["field"], "/minor_loops/x/law") << e.dump();
  EXPECT_EQ(rig.error("model.set", {{"minor_loops", {{"z", {}}}}})["data"]["field"],
            "/minor_loops/z");
  // The legacy key sets p of both axes.
  rig.call("model.set", {{"minor_split_exponent", 2.0}});
  EXPECT_EQ(rig.engine->settings().hce[1].minor_split_exponent, 2.0);
  EXPECT_EQ(rig.engine->settings().hce[1].minor_loops, MinorLoopLaw::kCongruent);
}

TEST(ModelFamily, CreepTakesNullAndRefusesAnUnknownMemberByPath) {
  Rig rig;  // the creep law itself: test_model_creep.cpp
  EXPECT_TRUE(rig.call("model.set", {{"creep", nullptr}}).contains("model"));
  const json e = rig.error("model.set", {{"creep", {{"gamma", 0.01}}}});
  EXPECT_EQ(e["data"]["field"], "/creep/gamma") << e.dump();
}

TEST(ModelFamily, ProfilesSaveSelectAndPersistAFamilyLoopWithItsLaw) {
  Rig rig;
  rig.call("model.set", {{"x", backlash_gain()}, {"minor_loops", {{"x", {{"law", "congruent"}}}}}});
  rig.call("model.profiles", {{"action", "save"}, {"name", "play"}});
  rig.call("model.profiles", {{"action", "select"}, {"name", "default"}});
  EXPECT_FALSE(rig.engine->settings().families[0].has_value());
  const json list = rig.call("model.profiles", {{"action", "list"}});
  bool found = false;
  for (const json& p : list["profiles"]) {
    if (p["name"] != "play") continue;
    found = true;
    EXPECT_EQ(p["x"]["family"], "backlash_gain");
    EXPECT_EQ(p["minor_loops"]["x"]["law"], "congruent");
  }
  EXPECT_TRUE(found) << list.dump();
  const json sel = rig.call("model.profiles", {{"action", "select"}, {"name", "play"}});
  EXPECT_EQ(sel["model"]["profile_modified"], false) << sel.dump();
  EXPECT_TRUE(rig.engine->settings().families[0].has_value());
  EXPECT_EQ(rig.engine->settings().hce[0].minor_loops, MinorLoopLaw::kCongruent);
  // A restart reads the selection back from tunables.json.
  api::Persistence again(rig.cfg.state_dir);
  std::vector<std::string> warnings;
  const engine::Settings s = api::initial_settings(rig.cfg, again, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(s.families[0].has_value());
  EXPECT_EQ(s.families[0]->family, "backlash_gain");
  EXPECT_EQ(s.hce[0].minor_loops, MinorLoopLaw::kCongruent);
  EXPECT_EQ(s.profile, "play");
}

TEST(ModelFamily, ConfigProfilesTakeFamilyLoopsAndRefuseDoubleOnesByPath) {
  json j = json::parse(config::embedded_default());
  j["profiles"]["play"] = {{"x", backlash_gain()},
                           {"minor_loops", {{"x", {{"law", "congruent"}}}}},
                           {"description", "play-dominated"}};
  auto c = config::parse(j.dump(), "test.json");
  ASSERT_TRUE(c.ok()) << c.error().message();
  const config::ModelProfile& p = c.value().profiles.at("play");
  ASSERT_TRUE(p.families[0].has_value());
  EXPECT_EQ(p.hce[0].minor_loops, MinorLoopLaw::kCongruent);
  // The linear equivalent spans the branch table's range (move.to, the HCE-off gain).
  EXPECT_NEAR(p.loops[0].bx, 300.0, 1e-9);
  EXPECT_GT(p.loops[0].by, 900.0);
  j["profiles"]["play"]["y"] = default_loop("triple_saturation");
  c = config::parse(j.dump(), "test.json");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().field, "/profiles/play/y/family") << c.error().message();
}

// A backlash-with-gain loop traced by a sine drive: 4 cycles, in volts and nm.
void backlash_points(int n, std::vector<double>& x, std::vector<double>& y) {
  auto curve = make_family(*family_spec_from_json(backlash_gain()));
  ASSERT_TRUE(curve.ok());
  // Sample the loop in α with a light noise-free trace (the fit needs the turns of x).
  for (int i = 0; i < n; ++i) {
    const double alpha = 8.0 * std::numbers::pi * i / n - std::numbers::pi / 2;
    const auto pt = curve.value()->at(alpha);
    x.push_back(pt.x);
    y.push_back(pt.y);
  }
}

TEST(ModelFamily, ModelFitFitsAFamilyAndAppliesIt) {
  Rig rig;
  std::vector<double> x, y;
  backlash_points(2000, x, y);
  const json r = rig.call("model.fit", {{"axis", "y"},
                                        {"family", "backlash_gain"},
                                        {"drive_V", x},
                                        {"displacement_nm", y},
                                        {"apply", true}});
  ASSERT_TRUE(r.contains("loop")) << r.dump();
  EXPECT_EQ(r["loop"]["family"], "backlash_gain");
  EXPECT_NEAR(r["loop"]["a"].get<double>(), 40.0, 2.0) << r.dump();
  EXPECT_EQ(r["applied"], true);
  EXPECT_EQ(rig.call("model.get")["y"]["family"], "backlash_gain");
  EXPECT_TRUE(rig.call("status.get")["fit"].is_null());
  // An unsupported family is refused by fit_family's own list.
  const json e = rig.error(
      "model.fit",
      {{"axis", "x"}, {"family", "double_saturation"}, {"drive_V", x}, {"displacement_nm", y}});
  EXPECT_EQ(e["data"]["field"], "/family") << e.dump();
  EXPECT_EQ(rig.error("model.fit", {{"axis", "x"},
                                    {"family", "backlash_gain"},
                                    {"n", 3},
                                    {"drive_V", x},
                                    {"displacement_nm", y}})["data"]["field"],
            "/n");
}

TEST(ModelFamily, ModelFitReadsACsvOfTheDataDirectoryOnly) {
  Rig rig;
  rig.cfg.data_dir = rig.dir.path() + "/data";
  std::filesystem::create_directories(rig.cfg.data_dir);
  std::vector<double> x, y;
  backlash_points(3000, x, y);
  {
    std::ofstream f(rig.cfg.data_dir + "/loop.csv");
    f << "drive_V,displacement_nm\n";
    f.precision(10);
    for (std::size_t i = 0; i < x.size(); ++i)
      f << x[i] << "," << y[i] << "\n";
  }
  const json r =
      rig.call("model.fit", {{"axis", "x"}, {"family", "backlash_gain"}, {"csv", "loop.csv"}});
  EXPECT_EQ(r["errors"]["points"], 3000) << r.dump();
  EXPECT_EQ(rig.error("model.fit", {{"axis", "x"}, {"csv", "../loop.csv"}})["data"]["field"],
            "/csv");
  EXPECT_EQ(rig.error("model.fit", {{"axis", "x"}, {"csv", "/etc/passwd"}})["data"]["field"],
            "/csv");
  EXPECT_EQ(
      rig.error("model.fit", {{"axis", "x"}, {"csv", "loop.csv"}, {"drive_V", x}})["data"]["field"],
      "/drive_V");
  {
    std::ofstream f(rig.cfg.data_dir + "/bad.csv");
    f << "1,2\n3,x\n";
  }
  EXPECT_EQ(rig.error("model.fit", {{"axis", "x"}, {"csv", "bad.csv"}})["data"]["field"], "/csv:2");
  {  // a number beyond a double (and one that is not finite) is refused at its line
    std::ofstream f(rig.cfg.data_dir + "/huge.csv");
    f << "1,2\n3,4\n1e400,5\n";
  }
  const json huge = rig.error("model.fit", {{"axis", "x"}, {"csv", "huge.csv"}});
  EXPECT_EQ(huge["data"]["field"], "/csv:3") << huge.dump();
  EXPECT_EQ(huge["data"]["value"], "1e400,5") << huge.dump();
}

}  // namespace
}  // namespace spmscan::service_test
