// test_minor_law_codec.cpp: the table minor-loop law in the profile's JSON — round trip, refusals.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "codec/fields.hpp"
#include "codec/model_json.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

HceOptions table_law() {
  HceOptions o{.minor_split_exponent = 1.45, .minor_loops = MinorLoopLaw::kTable};
  o.split_table.knots = 3;
  o.split_table.amplitude = {0.1, 0.3, 0.8};
  o.split_table.ratio = {0.05, 0.2, 0.8};
  return o;
}

// The field path a refused minor-loop law names.
std::string refused(const json& j) {
  HceOptions o;
  try {
    api::read_minor_loop(j, "/minor_loops/x", o);
  } catch (const config::FieldError& e) {
    return e.error.field;
  }
  return "(accepted)";
}

TEST(MinorLawCodec, TableLawRoundTripsThroughTheProfile) {
  config::ModelProfile p;
  p.loops[0] = p.loops[1] = {.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};
  p.hce[1] = table_law();
  const json j = api::profile_json(p);
  EXPECT_EQ(j["minor_loops"]["y"]["law"], "table");
  EXPECT_EQ(j["minor_loops"]["y"]["table"]["ratio"], (json{0.05, 0.2, 0.8}));
  EXPECT_FALSE(j["minor_loops"]["x"].contains("table"));  // written only when set
  config::ModelProfile back;
  api::read_profile(j, "", back);
  EXPECT_EQ(back.hce[1], p.hce[1]);
  EXPECT_EQ(back.hce[0], p.hce[0]);
}

TEST(MinorLawCodec, BadTablesAreRefusedByTheirPath) {
  const json good = api::minor_loop_json(table_law());
  EXPECT_EQ(refused(good), "(accepted)");
  json j = good;
  j["table"]["ratio"][1] = 0.01;  // decreasing
  EXPECT_EQ(refused(j), "/minor_loops/x/table/ratio/1");
  j = good;
  j["table"]["amplitude"][2] = 0.2;  // not increasing
  EXPECT_EQ(refused(j), "/minor_loops/x/table/amplitude/2");
  j = good;
  j["table"]["ratio"] = json{0.05, 0.2};
  EXPECT_EQ(refused(j), "/minor_loops/x/table/ratio");
  j = good;
  j["table"]["ratio"][0] = "x";
  EXPECT_EQ(refused(j), "/minor_loops/x/table/ratio/0");
  j = good;
  j["table"]["knots"] = 3;
  EXPECT_EQ(refused(j), "/minor_loops/x/table/knots");
  EXPECT_EQ(refused(json{{"law", "table"}}), "/minor_loops/x/table");
  EXPECT_EQ(refused(json{{"law", "tabled"}}), "/minor_loops/x/law");
}

}  // namespace
}  // namespace spmscan
