// test_cli_family.cpp: `spmscan loop …` with family loops — --family/--param, --params, families.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli_fixture.hpp"
#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
using CliFamily = testing_cli::CliFixture;

// The registered family names, as `spmscan loop families --json` lists them.
std::vector<std::string> names_of(const json& j) {
  std::vector<std::string> v;
  for (const auto& f : j)
    v.push_back(f.at("name"));
  return v;
}

TEST_F(CliFamily, SampleByFlagsEqualsSampleByParamsFile) {
  const auto a =
      run({"loop", "sample", "--family", "sum", "--param", "parts/1/n=1", "--count", "12"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto f = write("sum.json", R"({"family": "sum", "parts": [{}, {"n": 1}]})");
  const auto b = run({"loop", "sample", "--params", f.string(), "--count", "12"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  std::istringstream in(a.out);
  std::string line;
  int rows = 0;
  while (std::getline(in, line))
    ++rows;
  EXPECT_EQ(rows, 13);  // header + 12 points
}

TEST_F(CliFamily, PropsOfASumGiveItsAreasAndPoints) {
  const auto r = run({"loop", "props", "--family", "sum", "--param", "parts/1/a=0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["family"]["name"], "sum");
  EXPECT_EQ(j["params"]["parts"][1]["a"], 0.1);
  const double poly = j["area"]["polygon"]["value"], contour = j["area"]["contour"]["value"];
  EXPECT_NEAR(poly, contour, 1e-8 * std::abs(contour));
  EXPECT_GT(contour, 0.0);
  EXPECT_EQ(j["split_points"].size(), 2u);
  EXPECT_EQ(j["remanence_points"].size(), 2u);
  EXPECT_TRUE(j["saturation_points"].contains("upper"));
}

TEST_F(CliFamily, EveryFamilySamplesPropsAndPlots) {
  const auto list = run({"loop", "families", "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto names = names_of(json::parse(list.out));
  ASSERT_GE(names.size(), 2u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const auto p = run({"loop", "props", "--family", name});
    ASSERT_EQ(p.exit_code, 0) << p.err;
    const json j = json::parse(p.out);
    EXPECT_EQ(j["family"]["name"], name);
    EXPECT_TRUE(j["area"]["contour"]["value"].is_number());
    const auto s = run({"loop", "sample", "--family", name, "--count", "8"});
    EXPECT_EQ(s.exit_code, 0) << s.err;
    const auto svg = file(name + ".svg");
    const auto g = run({"loop", "plot", "--family", name, "--out", svg.string()});
    ASSERT_EQ(g.exit_code, 0) << g.err;
    EXPECT_NE(read(svg).find("<svg"), std::string::npos);
  }
  // The Markdown table has one row per family.
  const auto md = run({"loop", "families"});
  ASSERT_EQ(md.exit_code, 0) << md.err;
  for (const std::string& name : names)
    EXPECT_NE(md.out.find("| `" + name + "` |"), std::string::npos) << name;
}

// Three cycles sampled from a backlash with gain, fitted back by `loop fit --family`.
TEST_F(CliFamily, FitRecoversTheBacklashWithGainItSampled) {
  const auto one = run({"loop", "sample", "--family", "backlash_gain", "--param", "a=0.15",
                        "--param", "gamma_deg=12", "--count", "300", "--format", "csv"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string header = one.out.substr(0, one.out.find('\n') + 1);
  const std::string rows = one.out.substr(header.size());
  const auto data = write("three.csv", header + rows + rows + rows);
  const auto r = run({"loop", "fit", "--family", "backlash_gain", data.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["params"]["family"], "backlash_gain");
  EXPECT_NEAR(j["params"]["a"].get<double>(), 0.15, 1e-6);
  EXPECT_NEAR(j["params"]["gamma_deg"].get<double>(), 12.0, 1e-4);
  EXPECT_NEAR(j["params"]["beta_deg"].get<double>(), 75.0, 1e-4);
  EXPECT_LT(j["errors"]["mean_rel_percent"].get<double>(), 1e-6);
  const auto bad = run({"loop", "fit", "--family", "relay", data.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("family"), std::string::npos) << bad.err;
}

TEST_F(CliFamily, BadKeyOrValueExitsTwoNamingIt) {
  auto r = run({"loop", "props", "--family", "sum", "--param", "parts/0/q=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/parts/0/q"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
  r = run({"loop", "sample", "--family", "smooth", "--param", "m=4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/m = 4 from --param m=4"), std::string::npos) << r.err;
  r = run({"loop", "sample", "--family", "no_such_loop"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/family"), std::string::npos) << r.err;
  const auto f = write("bad.json", R"({"family": "sum", "parts": [{}, {"y_abs": 1}]})");
  r = run({"loop", "props", "--params", f.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/parts/1/y_abs"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spmscan
