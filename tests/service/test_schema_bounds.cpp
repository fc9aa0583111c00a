// test_schema_bounds.cpp: every bound the schemas document equals the C++ constant that owns it,
// and the rules those constants own are the ones the config and the API apply.
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/fit_csv.hpp"
#include "codec/model_json.hpp"
#include "codec/settings_json.hpp"
#include "config/config.hpp"
#include "fit/data_check.hpp"
#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "hce/minor_law.hpp"
#include "model/composite.hpp"
#include "model/loop_params.hpp"
#include "rpc/server.hpp"
#include "scan/cycloid.hpp"
#include "scan/drift.hpp"
#include "scan/point_move.hpp"
#include "scan/raster.hpp"
#include "scan/raster_idle.hpp"
#include "scan/spiral.hpp"
#include "scan/thermal.hpp"
#include "scan/window.hpp"
#include "schema/family_json.hpp"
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
constexpr const char* kLoop = "loop-params.schema.json";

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
      // The engine's setup, the API's caps, the frame, modes, drift, correction, move.to and
      // model.fit bounds; "> 0" rows document a positive() read (the exclusive minimum 0).
      {kConfig, "/properties/engine/properties/sample_rate_hz/minimum",
       engine::EngineSetup::kMinSampleRateHz},
      {kConfig, "/properties/engine/properties/sample_rate_hz/maximum",
       engine::EngineSetup::kMaxSampleRateHz},
      {kConfig, "/properties/engine/properties/period_s/minimum", engine::EngineSetup::kMinPeriodS},
      {kConfig, "/properties/engine/properties/period_s/maximum", engine::EngineSetup::kMaxPeriodS},
      {kConfig, "/properties/engine/properties/lead_periods/minimum", 1},
      {kConfig, "/properties/engine/properties/lead_periods/maximum",
       engine::EngineSetup::kMaxLeadPeriods},
      {kConfig, "/properties/engine/properties/rt_priority/minimum", 0},
      {kConfig, "/properties/engine/properties/rt_priority/maximum",
       engine::EngineSetup::kMaxRtPriority},
      {kConfig, "/properties/engine/properties/cpu/minimum", -1},
      {kConfig, "/properties/engine/properties/cpu/maximum", engine::EngineSetup::kMaxCpu},
      {kConfig, "/properties/engine/properties/stack_bytes/minimum",
       engine::EngineSetup::kMinStackBytes},
      {kConfig, "/properties/engine/properties/stack_bytes/maximum",
       engine::EngineSetup::kMaxStackBytes},
      {kConfig, "/properties/engine/properties/heartbeat_timeout_s/minimum",
       engine::EngineSetup::kMinHeartbeatS},
      {kConfig, "/properties/engine/properties/heartbeat_timeout_s/maximum",
       engine::EngineSetup::kMaxHeartbeatS},
      {kConfig, "/properties/engine/properties/underrun_fault_s/minimum",
       engine::EngineSetup::kMinUnderrunFaultS},
      {kConfig, "/properties/engine/properties/underrun_fault_s/maximum",
       engine::EngineSetup::kMaxUnderrunFaultS},
      {kConfig, "/properties/limits/properties/x/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/limits/properties/y/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/limits/properties/z/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/limits/properties/centre_slew_nm_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kConfig, "/properties/limits/properties/size_slew_nm_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kConfig, "/properties/limits/properties/rotation_slew_deg_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/defaults/properties/frame/properties/size_x_nm/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/defaults/properties/frame/properties/size_y_nm/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/defaults/properties/frame/properties/angle_deg/minimum",
       -api::kMaxAngleDeg},
      {kConfig, "/properties/defaults/properties/frame/properties/angle_deg/maximum",
       api::kMaxAngleDeg},
      {kConfig, "/properties/defaults/properties/frame/properties/pixels_per_line/minimum", 1},
      {kConfig, "/properties/defaults/properties/frame/properties/pixels_per_line/maximum",
       RasterConfig::kMaxCount},
      {kConfig, "/properties/defaults/properties/frame/properties/lines/minimum", 1},
      {kConfig, "/properties/defaults/properties/frame/properties/lines/maximum",
       RasterConfig::kMaxCount},
      {kConfig, "/properties/defaults/properties/frame/properties/line_rate_hz/minimum", 0},
      {kConfig, "/properties/defaults/properties/frame/properties/line_rate_hz/maximum",
       RasterConfig::kMaxLineRateHz},
      {kConfig, "/properties/defaults/properties/frame/properties/tip_speed_nm_s/minimum", 0},
      {kConfig, "/properties/defaults/properties/frame/properties/backward_speed_ratio/minimum",
       RasterConfig::kMinBackwardSpeedRatio},
      {kConfig, "/properties/defaults/properties/frame/properties/backward_speed_ratio/maximum",
       RasterConfig::kMaxBackwardSpeedRatio},
      {kConfig, "/properties/defaults/properties/frame/properties/overscan/minimum", 0},
      {kConfig, "/properties/defaults/properties/frame/properties/overscan/maximum",
       RasterConfig::kMaxOverscan},
      {kConfig, "/properties/defaults/properties/mode/properties/idle_speed_ratio/minimum",
       RasterIdle::kMinIdleSpeedRatio},
      {kConfig, "/properties/defaults/properties/mode/properties/idle_speed_ratio/maximum",
       RasterIdle::kMaxIdleSpeedRatio},
      {kConfig, "/properties/defaults/properties/mode/properties/spiral_turns/minimum", 1},
      {kConfig, "/properties/defaults/properties/mode/properties/spiral_turns/maximum",
       Spiral::kMaxTurns},
      {kConfig, "/properties/defaults/properties/mode/properties/cycloid_radius/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/defaults/properties/mode/properties/cycloid_radius/maximum",
       Cycloid::kMaxRadius},
      {kConfig, "/properties/defaults/properties/window/properties/calibration/minItems", 4},
      {kConfig, "/properties/defaults/properties/window/properties/calibration/maxItems", 4},
      {kConfig, "/properties/defaults/properties/window/properties/z_volts_per_nm/minimum",
       -engine::Settings::kMaxZVoltsPerNm},
      {kConfig, "/properties/defaults/properties/window/properties/z_volts_per_nm/maximum",
       engine::Settings::kMaxZVoltsPerNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/velocity_nm_s/properties/x/minimum",
       -UserDriftConfig::kMaxVelocityNmS},
      {kConfig,
       "/properties/defaults/properties/drift/properties/velocity_nm_s/properties/x/maximum",
       UserDriftConfig::kMaxVelocityNmS},
      {kConfig,
       "/properties/defaults/properties/drift/properties/velocity_nm_s/properties/y/minimum",
       -UserDriftConfig::kMaxVelocityNmS},
      {kConfig,
       "/properties/defaults/properties/drift/properties/velocity_nm_s/properties/y/maximum",
       UserDriftConfig::kMaxVelocityNmS},
      {kConfig, "/properties/defaults/properties/drift/properties/table/maxItems",
       UserDriftConfig::kMaxKnots},
      {kConfig,
       "/properties/defaults/properties/drift/properties/sensor/properties/max_step_nm/minimum", 0},
      {kConfig,
       "/properties/defaults/properties/drift/properties/sensor/properties/max_step_nm/maximum",
       SensorDriftConfig::kMaxStepNm},
      {kConfig,
       "/properties/defaults/properties/drift/properties/sensor/properties/max_velocity_nm_s/"
       "minimum",
       0},
      {kConfig,
       "/properties/defaults/properties/drift/properties/sensor/properties/max_velocity_nm_s/"
       "maximum",
       SensorDriftConfig::kMaxVelocityNmS},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/t_s/minimum", 0},
      {kConfig,
       "/properties/defaults/properties/drift/properties/table/items/properties/t_s/maximum",
       UserDriftConfig::kMaxTimeS},
      {kConfig,
       "/properties/defaults/properties/correction/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kConfig, "/properties/defaults/properties/correction/properties/settle_s/minimum", 0},
      {kConfig, "/properties/defaults/properties/correction/properties/settle_s/maximum",
       CorrectionParams::kMaxSettleS},
      {kConfig, "/properties/defaults/properties/correction/properties/error_per_open_span/minimum",
       0},
      {kConfig, "/properties/defaults/properties/correction/properties/error_per_open_span/maximum",
       CorrectionParams::kMaxErrorPerOpenSpan},
      {kConfig, "/properties/api/properties/tcp/properties/port/minimum", 1},
      {kConfig, "/properties/api/properties/tcp/properties/port/maximum",
       rpc::ServerConfig::kMaxPort},
      {kConfig, "/properties/api/properties/max_batch/minimum", 1},
      {kConfig, "/properties/api/properties/max_batch/maximum", rpc::ServerConfig::kMaxBatch},
      {kConfig, "/properties/api/properties/max_line_bytes/minimum",
       rpc::ServerConfig::kMinLineBytes},
      {kConfig, "/properties/api/properties/max_line_bytes/maximum",
       rpc::ServerConfig::kMaxLineBytes},
      {kConfig, "/properties/api/properties/send_queue_messages/minimum", 1},
      {kConfig, "/properties/api/properties/send_queue_messages/maximum",
       rpc::ServerConfig::kMaxSendQueue},
      {kConfig, "/properties/api/properties/max_clients/minimum", 1},
      {kConfig, "/properties/api/properties/max_clients/maximum", rpc::ServerConfig::kMaxClients},
      {kConfig, "/properties/api/properties/max_status_rate_hz/minimum",
       rpc::ServerConfig::kMinMaxStatusRateHz},
      {kConfig, "/properties/api/properties/max_status_rate_hz/maximum",
       rpc::ServerConfig::kMaxMaxStatusRateHz},
      {kApi, "/$defs/scan.frame.set/properties/size_x_nm/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/scan.frame.set/properties/size_y_nm/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/scan.frame.set/properties/angle_deg/minimum", -api::kMaxAngleDeg},
      {kApi, "/$defs/scan.frame.set/properties/angle_deg/maximum", api::kMaxAngleDeg},
      {kApi, "/$defs/scan.frame.set/properties/pixels_per_line/minimum", 1},
      {kApi, "/$defs/scan.frame.set/properties/pixels_per_line/maximum", RasterConfig::kMaxCount},
      {kApi, "/$defs/scan.frame.set/properties/lines/minimum", 1},
      {kApi, "/$defs/scan.frame.set/properties/lines/maximum", RasterConfig::kMaxCount},
      {kApi, "/$defs/scan.frame.set/properties/line_rate_hz/minimum", 0},
      {kApi, "/$defs/scan.frame.set/properties/line_rate_hz/maximum", RasterConfig::kMaxLineRateHz},
      {kApi, "/$defs/scan.frame.set/properties/tip_speed_nm_s/minimum", 0},
      {kApi, "/$defs/scan.frame.set/properties/backward_speed_ratio/minimum",
       RasterConfig::kMinBackwardSpeedRatio},
      {kApi, "/$defs/scan.frame.set/properties/backward_speed_ratio/maximum",
       RasterConfig::kMaxBackwardSpeedRatio},
      {kApi, "/$defs/scan.frame.set/properties/overscan/minimum", 0},
      {kApi, "/$defs/scan.frame.set/properties/overscan/maximum", RasterConfig::kMaxOverscan},
      {kApi, "/$defs/scan.mode.set/properties/idle_speed_ratio/minimum",
       RasterIdle::kMinIdleSpeedRatio},
      {kApi, "/$defs/scan.mode.set/properties/idle_speed_ratio/maximum",
       RasterIdle::kMaxIdleSpeedRatio},
      {kApi, "/$defs/scan.mode.set/properties/spiral_turns/minimum", 1},
      {kApi, "/$defs/scan.mode.set/properties/spiral_turns/maximum", Spiral::kMaxTurns},
      {kApi, "/$defs/scan.mode.set/properties/cycloid_radius/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/scan.mode.set/properties/cycloid_radius/maximum", Cycloid::kMaxRadius},
      {kApi, "/$defs/move.to/properties/speed_nm_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/move.to/properties/speed_nm_s/maximum", PointMoveConfig::kMaxSpeedNmS},
      {kApi, "/$defs/move.to/properties/approach_deg/minimum", -api::kMaxAngleDeg},
      {kApi, "/$defs/move.to/properties/approach_deg/maximum", api::kMaxAngleDeg},
      {kApi, "/$defs/move.to/properties/approach_nm/minimum", 0},
      {kApi, "/$defs/move.to/properties/settle_s/minimum", 0},
      {kApi, "/$defs/move.to/properties/settle_s/maximum", PointMoveConfig::kMaxSettleS},
      {kApi, "/$defs/model.fit/properties/drive_V/minItems", kMinFitPoints},
      {kApi, "/$defs/model.fit/properties/drive_V/maxItems", api::kMaxFitPoints},
      {kApi, "/$defs/model.fit/properties/displacement_nm/minItems", kMinFitPoints},
      {kApi, "/$defs/model.fit/properties/displacement_nm/maxItems", api::kMaxFitPoints},
      {kApi, "/$defs/model.fit/properties/m/minimum", 0},
      {kApi, "/$defs/model.fit/properties/m/maximum", kMaxPower},
      {kApi, "/$defs/model.fit/properties/n/minimum", 0},
      {kApi, "/$defs/model.fit/properties/n/maximum", kMaxPower},
      {kApi, "/$defs/drift.set/properties/velocity_nm_s/properties/x/minimum",
       -UserDriftConfig::kMaxVelocityNmS},
      {kApi, "/$defs/drift.set/properties/velocity_nm_s/properties/x/maximum",
       UserDriftConfig::kMaxVelocityNmS},
      {kApi, "/$defs/drift.set/properties/velocity_nm_s/properties/y/minimum",
       -UserDriftConfig::kMaxVelocityNmS},
      {kApi, "/$defs/drift.set/properties/velocity_nm_s/properties/y/maximum",
       UserDriftConfig::kMaxVelocityNmS},
      {kApi, "/$defs/drift.set/properties/table/maxItems", UserDriftConfig::kMaxKnots},
      {kApi, "/$defs/drift.set/properties/sensor/properties/max_step_nm/minimum", 0},
      {kApi, "/$defs/drift.set/properties/sensor/properties/max_step_nm/maximum",
       SensorDriftConfig::kMaxStepNm},
      {kApi, "/$defs/drift.set/properties/sensor/properties/max_velocity_nm_s/minimum", 0},
      {kApi, "/$defs/drift.set/properties/sensor/properties/max_velocity_nm_s/maximum",
       SensorDriftConfig::kMaxVelocityNmS},
      {kApi, "/$defs/drift.set/properties/table/items/properties/t_s/minimum", 0},
      {kApi, "/$defs/drift.set/properties/table/items/properties/t_s/maximum",
       UserDriftConfig::kMaxTimeS},
      {kApi, "/$defs/limits.set/properties/x/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kApi, "/$defs/limits.set/properties/y/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kApi, "/$defs/limits.set/properties/z/properties/slew_V_per_s/exclusiveMinimum",
       0.0 /* > 0 */},
      {kApi, "/$defs/limits.set/properties/centre_slew_nm_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/limits.set/properties/size_slew_nm_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/limits.set/properties/rotation_slew_deg_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/status.subscribe/properties/rate_hz/minimum", rpc::kMinStatusRateHz},
      {kLoop, "/$defs/power/minimum", 1},
      {kLoop, "/$defs/power/maximum", kMaxPower},
      {kLoop, "/$defs/tiltAngle/minimum", -kMaxTiltRad},
      {kLoop, "/$defs/tiltAngle/maximum", kMaxTiltRad},
      {kLoop, "/$defs/loop/properties/a/minimum", 0},
      {kLoop, "/$defs/loop/properties/bx/exclusiveMinimum", 0.0 /* > 0 */},
      {kLoop, "/$defs/loop/properties/by/exclusiveMinimum", 0.0 /* > 0 */},
      {kLoop, "/$defs/composite/properties/terms/minItems", 1},
      {kLoop, "/$defs/composite/properties/terms/maxItems", CompositeLoop::kMaxTerms},
      // #12: the correction threshold, the thermal model, the profile's creep and split table.
      {kApi, "/$defs/correction.set/properties/error_per_open_span/maximum",
       CorrectionParams::kMaxErrorPerOpenSpan},
      {kApi, "/$defs/correction.set/properties/error_per_open_span/minimum", 0},
      {kApi, "/$defs/correction.set/properties/max_error_nm/maximum",
       engine::kMaxCorrectionErrorNm},
      {kApi, "/$defs/correction.set/properties/max_error_nm/minimum", 0},
      {kApi, "/$defs/correction.set/properties/settle_s/maximum", CorrectionParams::kMaxSettleS},
      {kApi, "/$defs/correction.set/properties/settle_s/minimum", 0},
      {kApi, "/$defs/correction.set/properties/slew_V_per_s/exclusiveMinimum", 0.0 /* > 0 */},
      {kApi, "/$defs/correction.set/properties/slew_V_per_s/maximum", api::kMaxSlewV},
      {kApi, "/$defs/thermal.set/properties/ambient_k/maximum", ThermalConfig::kMaxAmbientK},
      {kApi, "/$defs/thermal.set/properties/ambient_k/minimum", ThermalConfig::kMinAmbientK},
      {kApi, "/$defs/thermal.set/properties/x/properties/beta_per_k/maximum",
       ThermalAxisConfig::kMaxBetaPerK},
      {kApi, "/$defs/thermal.set/properties/x/properties/beta_per_k/minimum",
       -ThermalAxisConfig::kMaxBetaPerK},
      {kApi, "/$defs/thermal.set/properties/x/properties/joule_per_v_nm/maximum",
       ThermalAxisConfig::kMaxJoulePerVNm},
      {kApi, "/$defs/thermal.set/properties/x/properties/joule_per_v_nm/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/x/properties/length_m/maximum",
       ThermalAxisConfig::kMaxLengthM},
      {kApi, "/$defs/thermal.set/properties/x/properties/length_m/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/x/properties/resistance_k_per_w/maximum",
       ThermalAxisConfig::kMaxResistanceKPerW},
      {kApi, "/$defs/thermal.set/properties/x/properties/resistance_k_per_w/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/x/properties/time_constant_s/maximum",
       ThermalAxisConfig::kMaxTimeConstantS},
      {kApi, "/$defs/thermal.set/properties/x/properties/time_constant_s/minimum",
       ThermalAxisConfig::kMinTimeConstantS},
      {kApi, "/$defs/thermal.set/properties/y/properties/beta_per_k/maximum",
       ThermalAxisConfig::kMaxBetaPerK},
      {kApi, "/$defs/thermal.set/properties/y/properties/beta_per_k/minimum",
       -ThermalAxisConfig::kMaxBetaPerK},
      {kApi, "/$defs/thermal.set/properties/y/properties/joule_per_v_nm/maximum",
       ThermalAxisConfig::kMaxJoulePerVNm},
      {kApi, "/$defs/thermal.set/properties/y/properties/joule_per_v_nm/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/y/properties/length_m/maximum",
       ThermalAxisConfig::kMaxLengthM},
      {kApi, "/$defs/thermal.set/properties/y/properties/length_m/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/y/properties/resistance_k_per_w/maximum",
       ThermalAxisConfig::kMaxResistanceKPerW},
      {kApi, "/$defs/thermal.set/properties/y/properties/resistance_k_per_w/minimum", 0},
      {kApi, "/$defs/thermal.set/properties/y/properties/time_constant_s/maximum",
       ThermalAxisConfig::kMaxTimeConstantS},
      {kApi, "/$defs/thermal.set/properties/y/properties/time_constant_s/minimum",
       ThermalAxisConfig::kMinTimeConstantS},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/gamma_per_decade/maximum",
       api::kMaxCreepGamma},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/gamma_per_decade/minimum",
       api::kMinCreepGamma},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/horizon_s/maximum", api::kMaxCreepHorizon},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/horizon_s/minimum", api::kMinCreepHorizon},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/t0_s/maximum", api::kMaxCreepT0},
      {kProfile, "/$defs/creepAxis/oneOf/1/properties/t0_s/minimum", api::kMinCreepT0},
      {kProfile, "/$defs/minorLoop/properties/table/properties/amplitude/items/maximum", 1},
      {kProfile, "/$defs/minorLoop/properties/table/properties/amplitude/items/minimum",
       MinorSplitTable::kMinAmplitude},
      {kProfile, "/$defs/minorLoop/properties/table/properties/amplitude/maxItems",
       MinorSplitTable::kMaxKnots},
      {kProfile, "/$defs/minorLoop/properties/table/properties/amplitude/minItems", 1},
      {kProfile, "/$defs/minorLoop/properties/table/properties/ratio/items/maximum", 1},
      {kProfile, "/$defs/minorLoop/properties/table/properties/ratio/items/minimum", 0},
      {kProfile, "/$defs/minorLoop/properties/table/properties/ratio/maxItems",
       MinorSplitTable::kMaxKnots},
      {kProfile, "/$defs/minorLoop/properties/table/properties/ratio/minItems", 1},
      {kConfig, "/properties/defaults/properties/correction/properties/max_error_nm/maximum",
       engine::kMaxCorrectionErrorNm},
      {kConfig, "/properties/defaults/properties/correction/properties/max_error_nm/minimum", 0},
      {kConfig, "/properties/defaults/properties/thermal/properties/ambient_k/maximum",
       ThermalConfig::kMaxAmbientK},
      {kConfig, "/properties/defaults/properties/thermal/properties/ambient_k/minimum",
       ThermalConfig::kMinAmbientK},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/beta_per_k/maximum",
       ThermalAxisConfig::kMaxBetaPerK},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/beta_per_k/minimum",
       -ThermalAxisConfig::kMaxBetaPerK},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/joule_per_v_nm/maximum",
       ThermalAxisConfig::kMaxJoulePerVNm},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/joule_per_v_nm/minimum", 0},
      {kConfig, "/properties/defaults/properties/thermal/properties/x/properties/length_m/maximum",
       ThermalAxisConfig::kMaxLengthM},
      {kConfig, "/properties/defaults/properties/thermal/properties/x/properties/length_m/minimum",
       0},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/resistance_k_per_w/maximum",
       ThermalAxisConfig::kMaxResistanceKPerW},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/resistance_k_per_w/minimum",
       0},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/time_constant_s/maximum",
       ThermalAxisConfig::kMaxTimeConstantS},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/x/properties/time_constant_s/minimum",
       ThermalAxisConfig::kMinTimeConstantS},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/beta_per_k/maximum",
       ThermalAxisConfig::kMaxBetaPerK},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/beta_per_k/minimum",
       -ThermalAxisConfig::kMaxBetaPerK},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/joule_per_v_nm/maximum",
       ThermalAxisConfig::kMaxJoulePerVNm},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/joule_per_v_nm/minimum", 0},
      {kConfig, "/properties/defaults/properties/thermal/properties/y/properties/length_m/maximum",
       ThermalAxisConfig::kMaxLengthM},
      {kConfig, "/properties/defaults/properties/thermal/properties/y/properties/length_m/minimum",
       0},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/resistance_k_per_w/maximum",
       ThermalAxisConfig::kMaxResistanceKPerW},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/resistance_k_per_w/minimum",
       0},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/time_constant_s/maximum",
       ThermalAxisConfig::kMaxTimeConstantS},
      {kConfig,
       "/properties/defaults/properties/thermal/properties/y/properties/time_constant_s/minimum",
       ThermalAxisConfig::kMinTimeConstantS},
  };
  return table;
}

// The numeric bound keywords JSON Schema has.
bool is_bound_keyword(const std::string& k) {
  return k == "minimum" || k == "maximum" || k == "exclusiveMinimum" || k == "exclusiveMaximum" ||
         k == "minItems" || k == "maxItems";
}

// Every bound keyword under j, as JSON pointers.
void find_bounds(const json& j, const json::json_pointer& at, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (is_bound_keyword(k) && v.is_number())
        out.push_back((at / k).to_string());
      else
        find_bounds(v, at / k, out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      find_bounds(j[i], at / i, out);
  }
}

TEST(SchemaBounds, EachDocumentedBoundEqualsItsConstant) {
  const json config = source_schema(kConfig), api_params = source_schema(kApi),
             profile = source_schema(kProfile), loop = source_schema(kLoop);
  for (const Bound& b : bounds()) {
    const std::string file = b.schema;
    const json& schema = file == kConfig ? config
                         : file == kApi  ? api_params
                         : file == kLoop ? loop
                                         : profile;
    const json::json_pointer at(b.pointer);
    ASSERT_TRUE(schema.contains(at)) << b.schema << " has no " << b.pointer;
    ASSERT_TRUE(schema.at(at).is_number()) << b.schema << b.pointer;
    EXPECT_EQ(schema.at(at).get<double>(), b.constant) << b.schema << b.pointer;
  }
}

// No bound in a schema goes untied: each is a row of bounds() — or, for the family form of
// loop-params.schema.json, generated from the family registry (the next test).
TEST(SchemaBounds, EveryBoundInEverySchemaIsTied) {
  std::set<std::pair<std::string, std::string>> tied;
  for (const Bound& b : bounds())
    tied.insert({b.schema, b.pointer});
  for (const char* file : {kConfig, kApi, kProfile, kLoop}) {
    std::vector<std::string> found;
    find_bounds(source_schema(file), json::json_pointer(), found);
    EXPECT_FALSE(found.empty()) << file;
    for (const std::string& p : found) {
      if (std::string(file) == kLoop && p.rfind("/$defs/family/", 0) == 0) continue;
      EXPECT_TRUE(tied.count({file, p})) << file << p << " documents a bound no constant owns";
    }
  }
}

// The family form is the registry's own schema (family_json_schema(), `spmscan loop families
// --schema`): every family parameter's range comes from its FamilyParam entry.
TEST(SchemaBounds, FamilyFormIsGeneratedFromTheRegistry) {
  const json file = source_schema(kLoop).at("/$defs/family"_json_pointer);
  const json generated = json::parse(family_json_schema().dump());
  EXPECT_EQ(file, generated) << "regenerate: spmscan loop families --schema";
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
