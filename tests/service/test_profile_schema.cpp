// test_profile_schema.cpp: config/profile.schema.json is the model profile the code reads and
// writes — the same members, the same bounds as the C++ constants, the same law names.
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "codec/model_json.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

// config/<name> of the source tree (SPMSCAN_SOURCE_DIR, from tests/CMakeLists.txt).
json source_json(const std::string& name) {
  std::ifstream in(std::string(SPMSCAN_SOURCE_DIR) + "/config/" + name);
  EXPECT_TRUE(in) << name;
  return json::parse(in);  // a missing or broken schema fails the test, never passes it
}

std::set<std::string> keys(const json& j) {
  std::set<std::string> out;
  for (const auto& [k, v] : j.items())
    out.insert(k);
  return out;
}

TEST(ProfileSchema, MembersAndBoundsAreTheCodes) {
  const json schema = source_json("profile.schema.json");
  ASSERT_TRUE(schema.is_object());
  const json& defs = schema["$defs"];
  // Every member profile_json writes is in the schema, and the schema has no other.
  const json written = api::profile_json(config::ModelProfile{});
  std::set<std::string> members = keys(written);
  members.insert("creep");  // reserved: accepted as null, never written
  EXPECT_EQ(keys(defs["profile"]["properties"]), members);
  HceOptions with_table{.minor_loops = MinorLoopLaw::kTable};  // the only law writing "table"
  with_table.split_table.knots = 1;
  with_table.split_table.amplitude[0] = with_table.split_table.ratio[0] = 0.5;
  EXPECT_EQ(keys(defs["minorLoop"]["properties"]), keys(api::minor_loop_json(with_table)));
  const json& p = defs["minorLoop"]["properties"]["p"];
  EXPECT_EQ(p["minimum"].get<double>(), api::kMinSplitExponent);
  EXPECT_EQ(p["maximum"].get<double>(), api::kMaxSplitExponent);
  const json& legacy = defs["profile"]["properties"]["minor_split_exponent"];
  EXPECT_EQ(legacy["minimum"].get<double>(), api::kMinSplitExponent);
  EXPECT_EQ(legacy["maximum"].get<double>(), api::kMaxSplitExponent);
  // The law names are what read_minor_loop takes and minor_loop_json writes.
  std::set<std::string> laws;
  for (MinorLoopLaw law : {MinorLoopLaw::kScaled, MinorLoopLaw::kCongruent, MinorLoopLaw::kTable}) {
    HceOptions o = with_table;
    o.minor_loops = law;
    laws.insert(api::minor_loop_json(o)["law"].get<std::string>());
    HceOptions back;
    api::read_minor_loop(api::minor_loop_json(o), "/m", back);
    EXPECT_EQ(back.minor_loops, law);
  }
  std::set<std::string> listed;
  for (const json& l : defs["minorLoop"]["properties"]["law"]["enum"])
    listed.insert(l.get<std::string>());
  EXPECT_EQ(listed, laws);
  // The config's profiles and model.set use this definition.
  EXPECT_EQ(
      source_json("spmscand.schema.json")["properties"]["profiles"]["additionalProperties"]["$ref"],
      "profile.schema.json#/$defs/profile");
  EXPECT_EQ(source_json("api-params.schema.json")["$defs"]["model.set"]["properties"]["x"]["$ref"],
            "profile.schema.json#/$defs/axisLoop");
}

}  // namespace
}  // namespace spmscan
