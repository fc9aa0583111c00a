// info_methods.cpp: server.info and status.get — what the daemon is and what the engine does.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>

#include "api/calibrate_job.hpp"
#include "api/handlers.hpp"
#include "codec/settings_json.hpp"
#include "rpc/dispatch.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

json pair_json(const AxisNm& a) {
  return {{"x", a.x}, {"y", a.y}};
}

// The driver beyond its outputs: its fault event, unreachable channels, sensor and latest inputs.
json driver_status_json(const engine::Status& s, const DriverInfo& info) {
  static constexpr const char* kNames[kChannels] = {"x", "y", "z"};
  json fault = nullptr, sensor = nullptr, inputs = nullptr, unreachable = json::array();
  if (s.driver_fault != DriverFaultKind::kNone) {
    fault = {{"kind", driver_fault_name(s.driver_fault)},
             {"text", driver_fault_text(s.driver_fault)},
             {"sample", s.driver_fault_sample}};
  }
  for (int c = 0; c < kChannels; ++c)
    if (s.unreachable_channels & channel_bit(static_cast<Channel>(c)))
      unreachable.push_back(kNames[c]);
  if (s.has_position_sensor) sensor = {{"x_nm", s.sensor_x_nm}, {"y_nm", s.sensor_y_nm}};
  if (s.input_count > 0 && s.input_rows > 0) {
    json values = json::object();
    for (std::size_t k = 0; k < s.input_count && k < info.inputs.size(); ++k)
      values[info.inputs[k].name] = s.inputs[k];
    inputs = {{"sample", s.input_sample}, {"rows", s.input_rows}, {"values", values}};
  }
  return {{"fault", fault},
          {"unreachable_channels", unreachable},
          {"sensor", sensor},
          {"inputs", inputs}};
}

// The last drive played (Engine::play_start, the calibration run): null before the first.
json play_json(const engine::Status& s) {
  if (s.play_total == 0) return nullptr;
  return {{"played", s.play_played},
          {"total", s.play_total},
          {"captured", s.play_captured},
          {"outcome", engine::play_outcome_name(s.play_outcome)}};
}

json stage_json(const engine::StageTimes& t) {
  return {{"trajectory_ns", t.trajectory_ns},
          {"window_ns", t.window_ns},
          {"hce_ns", t.hce_ns},
          {"limits_ns", t.limits_ns},
          {"driver_ns", t.driver_ns}};
}

// The RT thread's wake-up latency in 1 µs bins (docs/api.md): the non-zero bins as
// [late_us, count] pairs, the overflow beyond range_us, and the quantiles read from them.
json latency_json(const engine::Engine& e) {
  const rt::LatencyCounts c = e.wake_latency();
  json bins = json::array();
  for (std::size_t k = 0; k < c.bins.size(); ++k)
    if (c.bins[k] != 0) bins.push_back({k, c.bins[k]});
  auto q = [&c](double p) -> json {
    const double v = c.quantile_us(p);
    return std::isnan(v) ? json(nullptr) : json(v);
  };
  return {{"bin_us", 1},        {"range_us", rt::kLatencyRangeUs},
          {"bins", bins},       {"overflow", c.overflow},
          {"count", c.total()}, {"max_us", c.max_us},
          {"p50_us", q(0.5)},   {"p99_us", q(0.99)},
          {"p999_us", q(0.999)}};
}

// What the output page held before this process (docs/api.md, status.get "last_run"): null
// when there was none, the refusal of a corrupt or foreign page, or its last record.
json last_run_json(const engine::Engine& e) {
  const engine::OutputPage& page = e.output_page();
  if (!page.had_previous()) return nullptr;
  if (!page.previous()) return {{"valid", false}, {"error", page.previous().error().message}};
  const engine::PageRecord& r = page.previous().value();
  const auto& resumed = e.initial_outputs();
  return {{"valid", true},
          {"clean", r.clean},
          {"pid", r.pid},
          {"at_unix_s", static_cast<double>(r.unix_ns) * 1e-9},
          {"same_boot", r.boot == engine::this_boot_id()},
          {"heartbeat", r.heartbeat},
          {"state", engine::state_name(r.state)},
          {"fault", engine::fault_text(r.fault)},
          {"outputs",
           {{"x_V", r.volts[0]},
            {"y_V", r.volts[1]},
            {"z_V", r.volts[2]},
            {"amplifier_enable", r.amplifier_enable},
            {"parked", r.parked}}},
          {"resumed_from",
           resumed ? json{{"x_V", (*resumed)[0]}, {"y_V", (*resumed)[1]}, {"z_V", (*resumed)[2]}}
                   : json(nullptr)}};
}

json info_json(const Context& ctx) {
  const DriverInfo& d = ctx.engine.driver_info();
  json channels = json::array();
  const char* names[kChannels] = {"x", "y", "z"};
  for (int c = 0; c < kChannels; ++c) {
    const ChannelInfo& ch = d.channels[c];
    channels.push_back({{"channel", names[c]},
                        {"min_V", ch.min_V},
                        {"max_V", ch.max_V},
                        {"park_V", ch.park_V},
                        {"resolution_V", ch.resolution_V}});
  }
  json inputs = json::array();
  for (const InputInfo& in : d.inputs)
    inputs.push_back({{"name", in.name}, {"unit", in.unit}});
  const engine::RtReport& rt = ctx.engine.rt_report();
  const engine::EngineSetup& setup = ctx.engine.setup();
  const double uptime =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.started).count();
  return {{"name", "spmscand"},
          {"version", ctx.version},
          {"driver",
           {{"name", d.name},
            {"options", ctx.config.driver_options},
            {"channels", channels},
            {"max_update_rate_hz", d.max_update_rate_hz},
            {"fifo_samples", d.fifo_samples},
            {"has_true_position", d.has_true_position},
            {"has_position_sensor", d.has_position_sensor},
            {"can_read_back", d.can_read_back},
            {"inputs", inputs},
            {"input_latency_samples", d.input_latency_samples}}},
          {"rt",
           {{"sched_fifo", rt.sched_fifo},
            {"sched_reason", rt.sched_reason},
            {"memory_locked", rt.memory_locked},
            {"memory_reason", rt.memory_reason},
            {"rt_priority", setup.rt_priority},
            {"cpu", setup.cpu}}},
          {"sample_rate_hz", setup.sample_rate_hz},
          {"period_s", setup.period_s},
          {"config_source", ctx.config.source},
          {"voltage_reference", ctx.config.voltage_reference},
          {"socket_path", ctx.config.api.socket_path},
          {"state_dir", ctx.config.state_dir},
          {"uptime_s", uptime}};
}

json status_of(const Context& ctx, const engine::Status& s) {
  const DriftStatus& d = s.drift;
  json true_position = nullptr;
  if (s.has_true_position) true_position = {{"x_nm", s.true_x_nm}, {"y_nm", s.true_y_nm}};
  return {
      {"state", engine::state_name(s.state)},
      {"fault",
       {{"latched", s.fault != engine::Fault::kNone}, {"text", engine::fault_text(s.fault)}}},
      {"heartbeat", s.heartbeat},
      {"samples", s.samples},
      {"overruns", s.overruns},
      {"underrun_samples", s.underrun_samples},
      {"settings_version", s.settings_version},
      {"wake_latency", latency_json(ctx.engine)},
      {"stage_times", {{"last", stage_json(s.stage_last)}, {"max", stage_json(s.stage_max)}}},
      {"sched_fifo", s.sched_fifo},
      {"memory_locked", s.memory_locked},
      {"outputs",
       {{"x_V", s.output_V[0]},
        {"y_V", s.output_V[1]},
        {"z_V", s.output_V[2]},
        {"amplifier_enable", s.amplifier_enable},
        {"parked", s.parked}}},
      {"targets", {{"x_nm", s.target_x_nm}, {"y_nm", s.target_y_nm}}},
      {"true_position", true_position},
      {"driver", driver_status_json(s, ctx.engine.driver_info())},
      {"scan", {{"frame", s.frame}, {"line", s.line}, {"progress", s.frame_progress}}},
      {"drift",
       {{"components",
         {{"user", pair_json(d.components.user)},
          {"thermal", pair_json(d.components.thermal)},
          {"image", pair_json(d.components.image)},
          {"sensor", pair_json(d.components.sensor)}}},
        {"sensor_estimate", sensor_estimate_json(d.sensor)},
        {"requested", pair_json(d.requested)},
        {"applied", pair_json(d.applied)},
        {"saturated", {{"x", d.saturated_x}, {"y", d.saturated_y}}}}},
      {"hce",
       {{"enabled", s.hce_enabled},
        {"blend", s.hce_blend},
        {"memory_valid", s.memory_valid},
        {"creep_nm", {{"x", s.creep_nm[0]}, {"y", s.creep_nm[1]}}},
        {"creep_held_samples", s.creep_held_samples}}},
      {"correction",
       {{"between_frames", s.frame_corrections},
        {"last_sample", s.frame_correction_sample},
        {"estimate_nm", s.correction_estimate_nm},
        {"feedback_hold", false}}},
      {"play", play_json(s)},
      {"clamped_samples", s.clamped_samples},
      {"slew_limited_samples", s.slew_limited_samples},
      {"last_run", last_run_json(ctx.engine)},
      {"fit", ctx.fit->status()},  // the model.fit in progress, or null
      {"calibration", ctx.calib ? ctx.calib->brief() : json(nullptr)},  // calibrate.* {state, progress}
  };
}

}  // namespace

json status_json(const Context& ctx) {
  return status_of(ctx, ctx.engine.status());
}

namespace {

// status.get's result text, serialized once per engine status and shared by every caller until
// the status changes (the engine publishes one per RT period; 16 clients ask far more often).
// Keyed by the status record's bytes: equal bytes are an equal status, so a caller never sees
// an older one than the engine gives it (a status.get after emergency_stop's reply included).
class StatusText {
 public:
  explicit StatusText(const Context& ctx) : ctx_(ctx) {}

  std::shared_ptr<const std::string> get() {
    static_assert(std::is_trivially_copyable_v<engine::Status>);
    const engine::Status now = ctx_.engine.status();
    const std::lock_guard lock(mu_);  // the API thread's, but handle_line may come from anywhere
    if (!text_ || std::memcmp(&now, &key_, sizeof now) != 0 ||
        ctx_.engine.initial_outputs() != initial_) {
      text_ = std::make_shared<const std::string>(rpc::to_line(status_of(ctx_, now)));
      std::memcpy(&key_, &now, sizeof now);
      initial_ = ctx_.engine.initial_outputs();
    }
    return text_;
  }

 private:
  const Context& ctx_;
  std::mutex mu_;
  engine::Status key_;
  std::optional<std::array<double, 3>> initial_;  // last_run's resumed_from
  std::shared_ptr<const std::string> text_;
};

}  // namespace

void register_info(rpc::Server& server, Context& ctx) {
  // server.info reads the config, which a reload (on the worker) replaces: a work method.
  add(server, ctx, "server.info", [](const json& params, Context& c) {
    params_of(params).finish();
    return info_json(c);
  });
  // status.get reads the engine's seqlocked status only: the control path.
  add(
      server, ctx, "status.get",
      [](const json& params, Context& c) {
        params_of(params).finish();
        return status_json(c);
      },
      rpc::MethodClass::kControl);
  server.add_shared_text("status.get",
                         [text = std::make_shared<StatusText>(ctx)] { return text->get(); });
  server.set_status_source([&ctx] { return status_json(ctx); });
}

}  // namespace spmscan::api
