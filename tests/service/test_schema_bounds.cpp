// test_schema_bounds.cpp: every bound the schemas document equals the C++ constant that owns it,
// and the rules those constants own are the ones the config and the API apply.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "codec/settings_json.hpp"
#include "config/config.hpp"
#include "hce/axis.hpp"
#include "scan/window.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

// config/<name> of the source tree (SPMSCAN_SOURCE_DIR, from tests/CMakeLists.txt).
json source_schema(const std::string& name) {
  std::ifstream in(std::string(SPMSCAN_SOURCE_DIR) + "/config/" + name);
  EXPECT_TRUE(in) << name;
  return json::parse(in);
}

constexpr const char* kConfig = "spmscand.schema.json";
constexpr const char* kApi = "api-params.schema.json";
constexpr const char* kProfile = "profile.schema.json";

struct Bound {
  const char* schema;   ///< the file under config/
  const char* pointer;  ///< JSON pointer of the minimum/maximum keyword
  double constant;      ///< the C++ constant it documents
};

// Schema pointer → the C++ constant (lib make() bounds and the codec's own), one row per keyword.
const std::vector<Bound>& bounds() {
  static const std::vector<Bound> table = {
      {kConfig, "/properties/limits/properties/x/properties/min_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/x/properties/min_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/x/properties/max_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/x/properties/max_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/x/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kConfig, "/properties/limits/properties/x/properties/park_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/x/properties/park_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/min_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/min_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/max_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/max_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kConfig, "/properties/limits/properties/y/properties/park_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/y/properties/park_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/min_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/min_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/max_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/max_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kConfig, "/properties/limits/properties/z/properties/park_V/minimum", -api::kMaxVolts},
      {kConfig, "/properties/limits/properties/z/properties/park_V/maximum", api::kMaxVolts},
      {kConfig, "/properties/limits/properties/centre_slew_nm_s/maximum", api::kMaxSlewNm},
      {kConfig, "/properties/limits/properties/size_slew_nm_s/maximum", api::kMaxSlewNm},
      {kConfig, "/properties/limits/properties/rotation_slew_deg_s/maximum", api::kMaxSlewDeg},
      {kConfig, "/properties/defaults/properties/frame/properties/centre_x_nm/minimum", -kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/centre_x_nm/maximum", kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/centre_y_nm/minimum", -kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/centre_y_nm/maximum", kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/size_x_nm/maximum", kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/size_y_nm/maximum", kMaxNm},
      {kConfig, "/properties/defaults/properties/frame/properties/tip_speed_nm_s/maximum",
       api::kMaxSlewNm},
      {kConfig, "/properties/defaults/properties/window/properties/calibration/items/minimum",
       -WindowConfig::kMaxCalibrationEntry},
      {kConfig, "/properties/defaults/properties/window/properties/calibration/items/maximum",
       WindowConfig::kMaxCalibrationEntry},
      {kConfig, "/properties/defaults/properties/window/properties/plane_gx/minimum",
       -WindowConfig::kMaxPlaneSlope},
      {kConfig, "/properties/defaults/properties/window/properties/plane_gx/maximum",
       WindowConfig::kMaxPlaneSlope},
      {kConfig, "/properties/defaults/properties/window/properties/plane_gy/minimum",
       -WindowConfig::kMaxPlaneSlope},
      {kConfig, "/properties/defaults/properties/window/properties/plane_gy/maximum",
       WindowConfig::kMaxPlaneSlope},
      {kConfig, "/properties/defaults/properties/drift/properties/offset_nm/properties/x/minimum",
       -kMaxNm},
      {kConfig, "/properties/defaults/properties/drift/properties/offset_nm/properties/x/maximum",
       kMaxNm},
      {kConfig, "/properties/defaults/properties/drift/properties/offset_nm/properties/y/minimum",
       -kMaxNm},
      {kConfig, "/properties/defaults/properties/drift/properties/offset_nm/properties/y/maximum",
       kMaxNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/x_nm/minimum",
       -kMaxNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/x_nm/maximum",
       kMaxNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/y_nm/minimum",
       -kMaxNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/y_nm/maximum",
       kMaxNm},
      {kConfig, "/properties/defaults/properties/correction/properties/slew_V_per_s/maximum",
       api::kMaxSlewV},
      {kProfile, "/$defs/profile/properties/minor_split_exponent/minimum",
       HceOptions::kMinSplitExponent},
      {kProfile, "/$defs/profile/properties/minor_split_exponent/maximum",
       HceOptions::kMaxSplitExponent},
      {kProfile, "/$defs/minorLoop/properties/p/minimum", HceOptions::kMinSplitExponent},
      {kProfile, "/$defs/minorLoop/properties/p/maximum", HceOptions::kMaxSplitExponent},
      {kApi, "/$defs/scan.frame.set/properties/centre_x_nm/minimum", -kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/centre_x_nm/maximum", kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/centre_y_nm/minimum", -kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/centre_y_nm/maximum", kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/size_x_nm/maximum", kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/size_y_nm/maximum", kMaxNm},
      {kApi, "/$defs/scan.frame.set/properties/tip_speed_nm_s/maximum", api::kMaxSlewNm},
      {kApi, "/$defs/move.to/properties/x_nm/minimum", -kMaxNm},
      {kApi, "/$defs/move.to/properties/x_nm/maximum", kMaxNm},
      {kApi, "/$defs/move.to/properties/y_nm/minimum", -kMaxNm},
      {kApi, "/$defs/move.to/properties/y_nm/maximum", kMaxNm},
      {kApi, "/$defs/move.to/properties/approach_nm/maximum", kMaxNm},
      {kApi, "/$defs/model.set/properties/minor_split_exponent/minimum",
       HceOptions::kMinSplitExponent},
      {kApi, "/$defs/model.set/properties/minor_split_exponent/maximum",
       HceOptions::kMaxSplitExponent},
      {kApi, "/$defs/drift.set/properties/offset_nm/properties/x/minimum", -kMaxNm},
      {kApi, "/$defs/drift.set/properties/offset_nm/properties/x/maximum", kMaxNm},
      {kApi, "/$defs/drift.set/properties/offset_nm/properties/y/minimum", -kMaxNm},
      {kApi, "/$defs/drift.set/properties/offset_nm/properties/y/maximum", kMaxNm},
      {kApi, "/$defs/drift.set/properties/table/items/properties/x_nm/minimum", -kMaxNm},
      {kApi, "/$defs/drift.set/properties/table/items/properties/x_nm/maximum", kMaxNm},
      {kApi, "/$defs/drift.set/properties/table/items/properties/y_nm/minimum", -kMaxNm},
      {kApi, "/$defs/drift.set/properties/table/items/properties/y_nm/maximum", kMaxNm},
      {kApi, "/$defs/limits.set/properties/x/properties/min_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/x/properties/min_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/x/properties/max_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/x/properties/max_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/x/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kApi, "/$defs/limits.set/properties/x/properties/park_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/x/properties/park_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/min_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/min_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/max_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/max_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kApi, "/$defs/limits.set/properties/y/properties/park_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/y/properties/park_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/min_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/min_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/max_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/max_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kApi, "/$defs/limits.set/properties/z/properties/park_V/minimum", -api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/z/properties/park_V/maximum", api::kMaxVolts},
      {kApi, "/$defs/limits.set/properties/centre_slew_nm_s/maximum", api::kMaxSlewNm},
      {kApi, "/$defs/limits.set/properties/size_slew_nm_s/maximum", api::kMaxSlewNm},
      {kApi, "/$defs/limits.set/properties/rotation_slew_deg_s/maximum", api::kMaxSlewDeg},
  };
  return table;
}

TEST(SchemaBounds, EachDocumentedBoundEqualsItsConstant) {
  const json config = source_schema(kConfig), api_params = source_schema(kApi),
             profile = source_schema(kProfile);
  for (const Bound& b : bounds()) {
    const std::string file = b.schema;
    const json& schema = file == kConfig ? config : file == kApi ? api_params : profile;
    const json::json_pointer at(b.pointer);
    ASSERT_TRUE(schema.contains(at)) << b.schema << " has no " << b.pointer;
    ASSERT_TRUE(schema.at(at).is_number()) << b.schema << b.pointer;
    EXPECT_EQ(schema.at(at).get<double>(), b.constant) << b.schema << b.pointer;
  }
}

// The calibration's rule is the window's (determinant 0.1 … 10, orientation kept): the config
// refuses a mirror and a near-singular matrix at its JSON path, as Window::make would.
TEST(SchemaBounds, CalibrationRuleIsTheWindowsNamedByJsonPath) {
  const auto with = [](const json& calibration) {
    json c = json::parse(config::embedded_default());
    c["defaults"]["window"]["calibration"] = calibration;
    return config::parse(c.dump(), "test");
  };
  for (const json& m : {json{-1, 0, 0, 1}, json{0.01, 0, 0, 1}, json{1e-3, 0, 0, 1e-3}}) {
    auto r = with(m);
    ASSERT_FALSE(r.ok()) << m.dump();
    EXPECT_EQ(r.error().field, "/defaults/window/calibration") << r.error().message();
    EXPECT_NE(r.error().allowed.find("0.1 … 10"), std::string::npos) << r.error().message();
  }
  auto entry = with(json{11, 0, 0, 1});
  ASSERT_FALSE(entry.ok());
  EXPECT_EQ(entry.error().field, "/defaults/window/calibration/0");
  EXPECT_EQ(entry.error().value, "11");
  EXPECT_TRUE(with(json{1.02, 0.03, -0.01, 0.98}).ok());
  // The bounds the schema states are the window's own.
  EXPECT_EQ(WindowConfig::kMinCalibrationDet, 0.1);
  EXPECT_EQ(WindowConfig::kMaxCalibrationDet, 10.0);
}

}  // namespace
}  // namespace spmscan::service_test
