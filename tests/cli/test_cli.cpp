// test_cli.cpp: the real `spmscan` binary, run as a user would — output formats, errors, exit
// codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "cli_fixture.hpp"
#include "model/loop.hpp"
#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing_cli::Outcome;
using Cli = testing_cli::CliFixture;

std::vector<std::vector<double>> parse_csv(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');)
      row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

TEST_F(Cli, HelpExplainsEveryOption) {
  const Outcome top = run({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* opt : {"--a ",
                          "--bx",
                          "--by",
                          "--m ",
                          "--n ",
                          "--dalpha1-rad",
                          "--dalpha2-rad",
                          "--dalpha3-rad",
                          "--rotation-theta-rad",
                          "--skew-theta-rad",
                          "--skew-kappa-rad",
                          "--x0",
                          "--y0",
                          "--y-power",
                          "--y-abs",
                          "--phase-tilt-deg",
                          "--params",
                          "--count",
                          "--step-rad",
                          "--branch",
                          "--format",
                          "--out",
                          "--compact",
                          "--x-label",
                          "--y-label",
                          "--title",
                          "--width",
                          "--height",
                          "--scale",
                          "--samples",
                          "--no-marks",
                          "--no-arrows"}) {
    EXPECT_NE(top.out.find(opt), std::string::npos) << opt;
  }
  const Outcome loop = run({"loop", "--help"});
  EXPECT_EQ(loop.exit_code, 0);
  EXPECT_NE(loop.out.find("--phase-tilt-deg"), std::string::npos);
  EXPECT_NE(loop.out.find("--step-rad"), std::string::npos);
  // A subcommand's help lists its own options and the loop parameters it accepts.
  const Outcome sample = run({"loop", "sample", "--help"});
  EXPECT_EQ(sample.exit_code, 0);
  EXPECT_NE(sample.out.find("--count"), std::string::npos);
  EXPECT_NE(sample.out.find("--skew-kappa-rad"), std::string::npos);
  EXPECT_EQ(sample.out.find("--x-label"), std::string::npos);  // plot's, not sample's
}

TEST_F(Cli, PropsIsOneJsonObjectWithTheKeys) {
  const Outcome r =
      run({"loop", "props", "--a", "0.2", "--bx", "0.6", "--by", "0.8", "--m", "3", "--n", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);  // throws, and fails the test, if it is not one JSON value
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"coercivity",
                        "remanence",
                        "Hy_percent",
                        "spontaneous_polarization",
                        "area",
                        "area_contour",
                        "area_formula",
                        "q_by",
                        "qhat_by",
                        "q_bx",
                        "qhat_bx",
                        "amplitude",
                        "phase_deg",
                        "corrected",
                        "fourier",
                        "type",
                        "split_points",
                        "saturation_points",
                        "remanence_closed",
                        "params",
                        "methods"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["type"], "classical");
  EXPECT_NEAR(j["coercivity"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(j["corrected"]["a"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["corrected"]["bx"].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(j["phase_deg"].get<double>(), -18.4, 0.05);  // the 1995 paper's check value
  EXPECT_EQ(j["area_formula"], "2020:82");
  // Lists from k = 0: order + 1 coefficients each, A1 = 3a/4 for cos³.
  const int order = j["fourier"]["order"];
  EXPECT_EQ(j["fourier"]["A"].size(), static_cast<std::size_t>(order + 1));
  EXPECT_EQ(j["fourier"]["B"].size(), static_cast<std::size_t>(order + 1));
  EXPECT_NEAR(j["fourier"]["A"][1].get<double>(), 0.15, 1e-12);
  EXPECT_EQ(j["split_points"][1], json::array({0.2, 0.0}));
  auto echoed = loop_params_from_json(j["params"]);
  ASSERT_TRUE(echoed.ok()) << echoed.error().message();
  EXPECT_EQ(echoed.value(), LoopParams{});
}

TEST_F(Cli, PropsOfLeafLoopHasNoClosedRemanenceAndAnArea) {
  const Outcome r = run({"loop", "props", "--a", "32.6", "--bx", "300", "--by", "955", "--m", "3",
                         "--n", "1", "--compact"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);  // --compact: one line
  const json j = json::parse(r.out);
  EXPECT_EQ(j["type"], "leaf");
  EXPECT_FALSE(j.contains("remanence_closed"));           // (1995:11) needs m = n
  EXPECT_NEAR(j["beta_deg"].get<double>(), 72.6, 0.05);   // 1995 Table II
  EXPECT_NEAR(j["Hy_percent"].get<double>(), 11.0, 0.5);  // 1995 Table II: H_y ≈ 11 %
}

TEST_F(Cli, PropsOfCompositeLoopIsNumericOnly) {
  const Outcome r =
      run({"loop", "props", "--params", "-"},
          R"({"terms": [{"loop": {}}, {"loop": {"n": 1, "a": 0.1}, "x_weight": 0.3}]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"coercivity", "remanence", "Hy_percent", "area", "area_contour", "q_by",
                        "phase_deg", "fourier"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_FALSE(j.contains("type"));
  EXPECT_FALSE(j.contains("corrected"));
  EXPECT_TRUE(j["params"].contains("terms"));
  // x̄ is the sum of the terms' x: the coercivity is 0.2 + 0.3·0.1.
  EXPECT_NEAR(j["coercivity"].get<double>(), 0.23, 1e-6);
}

TEST_F(Cli, FlagsOverrideTheFileAndPhaseTiltSetsDalpha1) {
  const fs::path p = write("p.json", R"({"m": 5, "a": 0.1, "n": 2})");
  Outcome r = run({"loop", "props", "--params", p.string(), "--a", "0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["params"]["m"], 5);
  EXPECT_EQ(j["params"]["n"], 2);
  EXPECT_EQ(j["params"]["a"], 0.3);

  r = run({"loop", "props", "--phase-tilt-deg", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(r.out);
  const LoopParams d;
  EXPECT_DOUBLE_EQ(j["params"]["dalpha1_rad"].get<double>(),
                   dalpha1_for_tilt(d.a, d.by, d.m, 20.0 * std::numbers::pi / 180.0));
}

TEST_F(Cli, InvalidParameterFromFlagIsExit2AndOneLine) {
  const Outcome r = run({"loop", "props", "--m", "2"});
  expect_usage_error(r, {"invalid loop parameter /m = 2", "allowed an odd integer 1 … 99"});
  EXPECT_TRUE(r.out.empty());
}

TEST_F(Cli, InvalidParametersNameTheirJsonPath) {
  expect_usage_error(run({"loop", "sample", "--m", "3.5"}), {"/m = 3.5", "odd integer"});
  expect_usage_error(run({"loop", "sample", "--bx", "0"}), {"/bx = 0", "bx > 0"});
  expect_usage_error(
      run({"loop", "plot", "--out", file("x.svg").string(), "--skew-theta-rad", "2"}),
      {"/skew_theta_rad = 2", "π/2"});
  expect_usage_error(run({"loop", "props", "--params", "-"}, R"({"q": 1})"),
                     {"/q = 1", "one of the keys"});
  const fs::path c = write("c.json", R"({"terms": [{"loop": {}}, {"loop": {"m": 4}}]})");
  expect_usage_error(run({"loop", "props", "--params", c.string()}),
                     {"/terms/1/loop/m = 4", "c.json", "odd integer 1 … 99"});
  expect_usage_error(run({"loop", "props", "--params", "-"}, "[{}, {\"n\": 0}]"),
                     {"/1/n = 0", "an integer 1 … 99"});
}

TEST_F(Cli, OtherInvalidInputIsExit2AndOneLine) {
  expect_usage_error(run({"loop", "sample", "--count", "0"}), {"--count"});
  expect_usage_error(run({"loop", "sample", "--m", "abc"}), {"--m", "abc"});
  expect_usage_error(run({"loop", "sample", "--branch", "up"}), {"--branch"});
  expect_usage_error(run({"loop", "props", "--params", "-"}, "{x"), {"not valid JSON"});
  expect_usage_error(run({"loop", "props", "--params", file("none.json").string()}),
                     {"cannot read"});
  expect_usage_error(run({"loop", "props", "--a", "0", "--phase-tilt-deg", "10"}),
                     {"--phase-tilt-deg", "a > 0"});
  expect_usage_error(run({"loop", "plot", "--out", file("x.txt").string()}), {".svg, .png"});
  expect_usage_error(run({"loop"}), {"subcommand"});
}

TEST_F(Cli, SampleCsvHasTheCountAndThePointsLieOnTheLoop) {
  const Outcome r = run({"loop", "sample", "--count", "50", "--a", "0.25", "--m", "5", "--n", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  EXPECT_EQ(header, "alpha_rad,x,y");
  ASSERT_EQ(rows.size(), 50u);
  const double a = 0.25, bx = 0.6, by = 0.8;  // bx, by: the defaults
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 3u);
    // (1995:1) written out here, independent of the library's Loop.
    const double al = row[0];
    EXPECT_NEAR(row[1], a * std::pow(std::cos(al), 5) + bx * std::pow(std::sin(al), 3), 1e-12);
    EXPECT_NEAR(row[2], by * std::sin(al), 1e-12);
  }
  // The whole loop: evenly spaced over 2π from the start of the ascending branch, not closed.
  EXPECT_NEAR(rows.front()[0], -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(rows[1][0] - rows[0][0], 2 * std::numbers::pi / 50, 1e-12);
  EXPECT_NEAR(rows.back()[0] - rows.front()[0], 2 * std::numbers::pi * 49 / 50, 1e-12);
}

TEST_F(Cli, SampleOneBranchWithShiftsLiesOnTheLoop) {
  LoopParams p;
  p.dalpha1_rad = 0.1;
  p.dalpha3_rad = 0.2;
  p.skew_theta_rad = 0.3;
  p.x0 = 1.0;
  const fs::path f = write("p.json", to_json(p).dump());
  const Outcome r =
      run({"loop", "sample", "--params", f.string(), "--count", "11", "--branch", "descending"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, &header);
  ASSERT_EQ(rows.size(), 11u);
  const Loop loop = Loop::make(p).value();
  for (const auto& row : rows) {
    const CurvePoint<double> q = loop.at(row[0]);
    EXPECT_NEAR(row[1], q.x, 1e-12);
    EXPECT_NEAR(row[2], q.y, 1e-12);
  }
  EXPECT_NEAR(rows.front()[2], p.by, 1e-12);  // the descending branch runs from +by …
  EXPECT_NEAR(rows.back()[2], -p.by, 1e-12);  // … to −by, both ends included
}

TEST_F(Cli, SampleByStepAndAsJson) {
  Outcome r = run({"loop", "sample", "--step-rad", "0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  EXPECT_EQ(parse_csv(r.out, &header).size(), 63u);  // ⌈2π / 0.1⌉

  r = run({"loop", "sample", "--count", "7", "--format", "json", "--branch", "ascending"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["count"], 7);
  ASSERT_EQ(j["points"].size(), 7u);
  EXPECT_NEAR(j["points"][0]["y"].get<double>(), -0.8, 1e-12);
  EXPECT_NEAR(j["points"][6]["y"].get<double>(), 0.8, 1e-12);
}

TEST_F(Cli, PlotWritesSvgPngAndPdf) {
  const fs::path svg = file("loop.svg"), png = file("loop.png"), pdf = file("loop.pdf");
  Outcome r = run({"loop", "plot", "--out", svg.string(), "--title", "Test"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = read(svg);
  EXPECT_EQ(s.rfind("<?xml", 0), 0u);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);

  const fs::path p2 = write("two.json", R"([{"n": 1}, {"n": 3, "a": 0.1}])");
  r = run({"loop", "plot", "--params", p2.string(), "--out", png.string(), "--width", "800",
           "--height", "500"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_png(read(png), 800u, 500u);

  r = run({"loop", "plot", "--out", "-", "--format", "pdf"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("%PDF", 0), 0u);
}

}  // namespace
}  // namespace spmscan
