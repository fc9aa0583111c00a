// test_loop_json.cpp: the loop parameter object as JSON — round trips and every error's JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

// The error of parsing `text`, or a failure when it parsed.
ParamError error_of(const json& j, const std::string& path = "") {
  auto r = loop_spec_from_json(j, path);
  EXPECT_FALSE(r.ok()) << "accepted: " << j.dump();
  return r.ok() ? ParamError{} : r.error();
}

LoopParams every_field_set() {
  LoopParams p;
  p.a = 32.6;
  p.bx = 300.0;
  p.by = 955.0;
  p.m = 5;
  p.n = 2;
  p.dalpha1_rad = 0.1;
  p.dalpha2_rad = -0.05;
  p.dalpha3_rad = 0.3;
  p.skew_theta_rad = 0.2;
  p.skew_kappa_rad = -0.1;
  p.x0 = 1.5;
  p.y0 = -2.25;
  p.y_power = 3;
  p.y_abs = false;
  return p;
}

TEST(LoopJson, EmptyObjectGivesTheDefaults) {
  auto r = loop_params_from_json(json::object());
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value(), LoopParams{});
}

TEST(LoopJson, ParsesEveryKey) {
  const json j = json::parse(R"({"a": 32.6, "bx": 300, "by": 955, "m": 5, "n": 2,
      "dalpha1_rad": 0.1, "dalpha2_rad": -0.05, "dalpha3_rad": 0.3, "rotation_theta_rad": 0,
      "skew_theta_rad": 0.2, "skew_kappa_rad": -0.1, "x0": 1.5, "y0": -2.25, "y_power": 3,
      "y_abs": false})");
  auto r = loop_params_from_json(j);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value(), every_field_set());
}

TEST(LoopJson, PrintsEveryKeyAndRoundTrips) {
  const LoopParams p = every_field_set();
  const json j = to_json(p);
  EXPECT_EQ(j.size(), 15u);
  for (const char* k :
       {"a", "bx", "by", "m", "n", "dalpha1_rad", "dalpha2_rad", "dalpha3_rad",
        "rotation_theta_rad", "skew_theta_rad", "skew_kappa_rad", "x0", "y0", "y_power", "y_abs"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_TRUE(j.at("m").is_number_integer());
  EXPECT_TRUE(j.at("y_abs").is_boolean());
  // Through text as well, so the printed precision is enough to recover every bit.
  auto r = loop_params_from_json(json::parse(j.dump()));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value(), p);
}

TEST(LoopJson, RoundTripsAwkwardDoubles) {
  LoopParams p;
  p.a = 0.1 + 0.2;  // not the shortest decimal
  p.bx = std::nextafter(0.6, 1.0);
  p.x0 = -1e-300;
  auto r = loop_params_from_json(json::parse(to_json(p).dump()));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value(), p);
}

TEST(LoopJson, CompositeRoundTrips) {
  LoopParams leaf;
  leaf.n = 1;
  std::vector<CompositeTerm> terms = {{leaf, 0.5, 1, 1.0, 1}, {LoopParams{}, 1.0, 3, -0.25, 1}};
  const json j = to_json(terms);
  ASSERT_TRUE(j.at("terms").is_array());
  EXPECT_EQ(j.at("terms").size(), 2u);
  auto r = loop_spec_from_json(json::parse(j.dump()));
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_TRUE(std::holds_alternative<std::vector<CompositeTerm>>(r.value()));
  EXPECT_EQ(std::get<std::vector<CompositeTerm>>(r.value()), terms);
  EXPECT_EQ(to_json(r.value()), j);
}

TEST(LoopJson, TermDefaultsAreOne) {
  auto r = loop_spec_from_json(json::parse(R"({"terms": [{"loop": {"n": 1}}]})"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  const auto& t = std::get<std::vector<CompositeTerm>>(r.value()).at(0);
  EXPECT_EQ(t.x_weight, 1.0);
  EXPECT_EQ(t.x_power, 1);
  EXPECT_EQ(t.y_weight, 1.0);
  EXPECT_EQ(t.y_power, 1);
  EXPECT_EQ(t.loop.n, 1);
}

TEST(LoopJson, WholeFloatsAreIntegers) {
  auto r = loop_params_from_json(json::parse(R"({"m": 3.0, "n": 2.0, "y_power": 1.0})"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value().m, 3);
  EXPECT_EQ(r.value().n, 2);
}

TEST(LoopJson, PlainParserRejectsComposite) {
  auto r = loop_params_from_json(json::parse(R"({"terms": [{"loop": {}}]})"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "/terms");
}

// Every error: the JSON text, the field path expected, and a piece of the allowed range.
struct ErrorCase {
  const char* json_text;
  const char* field;
  const char* value;
  const char* allowed_part;
};

class LoopJsonErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(LoopJsonErrors, NamesTheFieldByPathWithValueAndRange) {
  const ErrorCase& c = GetParam();
  const ParamError e = error_of(json::parse(c.json_text));
  EXPECT_EQ(e.field, c.field) << c.json_text;
  EXPECT_EQ(e.value, c.value) << c.json_text;
  EXPECT_NE(e.allowed.find(c.allowed_part), std::string::npos)
      << c.json_text << " → allowed: " << e.allowed;
  EXPECT_EQ(e.message().find('\n'), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Every, LoopJsonErrors,
    ::testing::Values(
        // The root and unknown keys.
        ErrorCase{"3", "/", "3", "loop parameter object"},
        ErrorCase{"[1]", "/", "[1]", "loop parameter object"},
        ErrorCase{R"({"q": 1})", "/q", "1", "one of the keys a, bx"},
        ErrorCase{R"({"a/b": 1})", "/a~1b", "1", "one of the keys"},
        // Wrong JSON types.
        ErrorCase{R"({"a": "0.2"})", "/a", "\"0.2\"", "a number ≥ 0"},
        ErrorCase{R"({"bx": null})", "/bx", "null", "a number > 0"},
        ErrorCase{R"({"by": true})", "/by", "true", "a number > 0"},
        ErrorCase{R"({"x0": [1]})", "/x0", "[1]", "a number"},
        ErrorCase{R"({"dalpha1_rad": {}})", "/dalpha1_rad", "{}", "a number"},
        ErrorCase{R"({"y_abs": 1})", "/y_abs", "1", "true or false"},
        ErrorCase{R"({"m": "3"})", "/m", "\"3\"", "an odd integer 1 … 99"},
        // Non-integers for the powers.
        ErrorCase{R"({"m": 3.5})", "/m", "3.5", "an odd integer 1 … 99"},
        ErrorCase{R"({"n": 1.25})", "/n", "1.25", "an integer 1 … 99"},
        ErrorCase{R"({"y_power": 2.5})", "/y_power", "2.5", "an integer 1 … 99"},
        ErrorCase{R"({"n": 1e300})", "/n", "1e+300", "an integer 1 … 99"},
        // Ranges, from validate().
        ErrorCase{R"({"m": 2})", "/m", "2", "an odd integer 1 … 99"},
        ErrorCase{R"({"m": 101})", "/m", "101", "an odd integer 1 … 99"},
        ErrorCase{R"({"n": 0})", "/n", "0", "an integer 1 … 99"},
        ErrorCase{R"({"a": -0.1})", "/a", "-0.1", "a ≥ 0"},
        ErrorCase{R"({"bx": 0})", "/bx", "0", "bx > 0"},
        ErrorCase{R"({"by": -1})", "/by", "-1", "by > 0"},
        ErrorCase{R"({"skew_theta_rad": 1.6})", "/skew_theta_rad", "1.6", "π/2"},
        ErrorCase{R"({"y_power": 2, "y_abs": true})", "/y_power", "2", "1 when y_abs"},
        ErrorCase{R"({"rotation_theta_rad": 0.1, "skew_theta_rad": 0.1})", "/rotation_theta_rad",
                  "0.1", "0 when skew"},
        ErrorCase{R"({"m": 1, "n": 1, "dalpha1_rad": 1.5707963267948966,
                      "dalpha2_rad": 0, "dalpha3_rad": 0})",
                  "/dalpha1_rad, /dalpha2_rad, /dalpha3_rad", "1.5707963267948966, 0, 0",
                  "denominator"},
        // Composite loops.
        ErrorCase{R"({"terms": 1})", "/terms", "1", "an array"},
        ErrorCase{R"({"terms": []})", "/terms", "[]", "1 … 16"},
        ErrorCase{R"({"terms": [{"loop": {}}], "a": 1})", "/a", "1", "only the key terms"},
        ErrorCase{R"({"terms": [{"loop": {}}, 5]})", "/terms/1", "5", "a term object"},
        ErrorCase{R"({"terms": [{"x_weight": 1}]})", "/terms/0/loop", "(missing)",
                  "a loop parameter object"},
        ErrorCase{R"({"terms": [{"loop": {}}, {"loop": {"m": 2}}]})", "/terms/1/loop/m", "2",
                  "an odd integer 1 … 99"},
        ErrorCase{R"({"terms": [{"loop": {"zz": 0}}]})", "/terms/0/loop/zz", "0",
                  "one of the keys"},
        ErrorCase{R"({"terms": [{"loop": {"terms": []}}]})", "/terms/0/loop/terms", "[]",
                  "a plain loop object"},
        ErrorCase{R"({"terms": [{"loop": {}, "w": 1}]})", "/terms/0/w", "1",
                  "one of the keys loop"},
        ErrorCase{R"({"terms": [{"loop": {}, "x_weight": "1"}]})", "/terms/0/x_weight", "\"1\"",
                  "a number"},
        ErrorCase{R"({"terms": [{"loop": {}, "x_power": 1.5}]})", "/terms/0/x_power", "1.5",
                  "an integer 1 … 99"},
        ErrorCase{R"({"terms": [{"loop": {}}, {"loop": {}, "y_power": 0}]})", "/terms/1/y_power",
                  "0", "an integer 1 … 99"},
        ErrorCase{R"({"terms": [{"loop": {}, "x_power": 100}]})", "/terms/0/x_power", "100",
                  "an integer 1 … 99"}));

TEST(LoopJson, SeventeenTermsAreTooMany) {
  json terms = json::array();
  for (int i = 0; i < 17; ++i)
    terms.push_back({{"loop", json::object()}});
  const ParamError e = error_of({{"terms", terms}});
  EXPECT_EQ(e.field, "/terms");
  EXPECT_NE(e.allowed.find("1 … 16"), std::string::npos);
}

TEST(LoopJson, NonFiniteWeightIsNamed) {
  // JSON text cannot hold NaN, but a json value built in code can.
  json j = {{"terms", {{{"loop", json::object()}, {"y_weight", std::nan("")}}}}};
  const ParamError e = error_of(j);
  EXPECT_EQ(e.field, "/terms/0/y_weight");
}

TEST(LoopJson, PathPrefixesEveryField) {
  EXPECT_EQ(error_of(json::parse(R"({"m": 4})"), "/params/x").field, "/params/x/m");
  EXPECT_EQ(error_of(json::parse(R"({"terms": [{"loop": {"n": 0}}]})"), "/p").field,
            "/p/terms/0/loop/n");
  EXPECT_EQ(error_of(json(7), "/p").field, "/p");
}

}  // namespace
}  // namespace spmscan
