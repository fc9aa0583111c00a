// test_family_json.cpp: the "family" form as JSON — round trips, kinds, errors named by path.
#include "schema/family_json.hpp"

#include <gtest/gtest.h>

#include "family/smooth.hpp"
#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

ParamError error_of(const json& j, const std::string& path = "") {
  auto r = family_spec_from_json(j, path);
  EXPECT_FALSE(r.ok()) << "accepted: " << j.dump();
  return r.ok() ? ParamError{} : r.error();
}

TEST(FamilyJson, EveryFamilysDefaultSpecRoundTrips) {
  for (const FamilyInfo& f : families()) {
    SCOPED_TRACE(f.name);
    const FamilySpec spec = default_family_spec(f);
    const json j = to_json(spec);
    EXPECT_EQ(j.at("family"), f.name);
    for (const FamilyParam& p : f.params)
      EXPECT_TRUE(j.contains(p.key)) << p.key;
    auto back = family_spec_from_json(json::parse(j.dump()));
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back.value(), validate_family(spec).value());
    EXPECT_EQ(to_json(back.value()), j);
  }
}

TEST(FamilyJson, BooleansAndIntegersKeepTheirJsonTypes) {
  LoopParams p;
  p.y_abs = true;
  const json j = to_json(smooth_spec(p));
  EXPECT_TRUE(j.at("y_abs").is_boolean());
  EXPECT_TRUE(j.at("m").is_number_integer());
  EXPECT_TRUE(j.at("a").is_number_float());
  auto r = family_spec_from_json(json::parse(R"({"family": "smooth", "m": 5.0})"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->get("m"), 5.0);
  EXPECT_EQ(error_of(json::parse(R"({"family": "smooth", "m": 5.5})")).reason, "not an integer");
  EXPECT_EQ(error_of(json::parse(R"({"family": "smooth", "y_abs": 1})")).reason, "not a boolean");
  EXPECT_EQ(error_of(json::parse(R"({"family": "smooth", "a": "1"})")).reason, "not a number");
}

TEST(FamilyJson, ErrorsNameTheJsonPath) {
  ParamError e = error_of(json::parse(R"({"family": "sum", "parts": [{}, {"m": 4}]})"));
  EXPECT_EQ(e.field, "/parts/1/m");
  EXPECT_EQ(e.value, "4");
  EXPECT_EQ(e.allowed, "an odd integer 1 … 99");
  e = error_of(json::parse(R"({"family": "sum", "parts": [{"q": 1}, {}]})"));
  EXPECT_EQ(e.field, "/parts/0/q");
  EXPECT_EQ(e.reason, "unknown key");
  e = error_of(json::parse(R"({"family": "no_such_loop"})"), "/loop");
  EXPECT_EQ(e.field, "/loop/family");
  EXPECT_NE(e.allowed.find("smooth"), std::string::npos);
  e = error_of(json::parse(R"({"family": "sum", "parts": [{}]})"));
  EXPECT_EQ(e.field, "/parts");
  // A range error of every real key of every family, inside a part of a sum.
  for (const FamilyInfo& f : families()) {
    for (const FamilyParam& p : f.params) {
      if (p.kind != ParamKind::kReal || !(p.max < 1e12)) continue;
      SCOPED_TRACE(std::string(f.name) + "/" + p.key);
      json bad = to_json(default_family_spec(f));
      bad[p.key] = p.max + 1.0 + std::abs(p.max);
      const json sum = {{"family", "sum"}, {"parts", {json::object(), bad}}};
      e = error_of(sum);
      EXPECT_EQ(e.field, "/parts/1/" + std::string(p.key));
      EXPECT_EQ(e.allowed, family_param_range(p));
    }
  }
}

TEST(FamilyJson, LoopSpecHasTheFamilyForm) {
  auto r = loop_spec_from_json(json::parse(R"({"family": "sum", "parts": [{}, {"n": 1}]})"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_TRUE(std::holds_alternative<FamilySpec>(r.value()));
  EXPECT_EQ(std::get<FamilySpec>(r.value()).parts.at(1).get("n"), 1.0);
  EXPECT_EQ(to_json(r.value()).at("family"), "sum");
  // Plain-only callers (the daemon) refuse it, naming "family".
  auto p = loop_params_from_json(json::parse(R"({"family": "smooth"})"), "/x");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().field, "/x/family");
  auto t = loop_spec_from_json(json::parse(R"({"terms": [{"loop": {"family": "smooth"}}]})"));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().field, "/terms/0/loop/family");
}

TEST(FamilyJson, SchemaListsEveryFamily) {
  const auto s = family_json_schema();
  EXPECT_EQ(s["properties"]["family"]["enum"].size(), families().size());
  EXPECT_EQ(s["oneOf"].size(), families().size());
  const auto j = families_json();
  ASSERT_EQ(j.size(), families().size());
  EXPECT_EQ(j[0]["name"], "smooth");
  EXPECT_EQ(j[0]["keys"][3]["range"], "an odd integer 1 … 99");
}

}  // namespace
}  // namespace spmscan
