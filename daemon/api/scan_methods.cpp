// scan_methods.cpp: scan.start/stop/pause/resume, scan.frame.*, scan.mode.*, move.to.
#include <numbers>

#include "api/handlers.hpp"
#include "codec/settings_json.hpp"
#include "model/units.hpp"
#include "scan/point_move.hpp"
#include "scan/window.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

// A state command of the engine: no params, true when accepted.
void add_command(rpc::Server& server, Context& ctx, const std::string& name,
                 Result<bool> (engine::Engine::*command)(),
                 rpc::MethodClass method_class = rpc::MethodClass::kWork) {
  add(
      server, ctx, name,
      [command](const json& params, Context& c) {
        params_of(params).finish();
        auto r = (c.engine.*command)();
        if (!r) throw rpc::to_rpc_error(r.error());
        return json(true);
      },
      method_class);
}

json frame_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);  // an object or nothing
  read_frame(params.is_null() ? json::object() : params, "", c.engine.setup().sample_rate_hz, next);
  const json frame = frame_json(next);
  json reply = commit(c, next, {{"frame", frame}});
  reply["frame"] = frame;
  return reply;
}

json mode_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  read_mode(params.is_null() ? json::object() : params, "", next.trajectory);
  const json mode = mode_json(next.trajectory);
  json reply = commit(c, next, {{"mode", mode}});
  reply["mode"] = mode;
  return reply;
}

json move_to(const json& params, Context& c) {
  config::Fields f = params_of(params);
  engine::MoveRequest m;
  config::required(f, "x_nm", "a number (sample x, nm)");
  config::required(f, "y_nm", "a number (sample y, nm)");
  f.number("x_nm", m.x_nm, -kMaxNm, kMaxNm, "nm");
  f.number("y_nm", m.y_nm, -kMaxNm, kMaxNm, "nm");
  f.positive("speed_nm_s", m.speed_nm_s, PointMoveConfig::kMaxSpeedNmS, "nm/s");
  double approach_deg = 0;
  f.number("approach_deg", approach_deg, -kMaxAngleDeg, kMaxAngleDeg, "°");
  m.approach_rad = approach_deg * kRadPerDeg;
  f.number("approach_nm", m.approach_nm, 0, kMaxNm, "nm");
  f.number("settle_s", m.settle_s, 0, PointMoveConfig::kMaxSettleS, "s");
  f.finish();
  auto r = c.engine.move_to(m);
  if (!r) {
    ParamError e = r.error();
    // The engine names x_nm when the path leaves the compensable range of the loops.
    if (e.kind == ErrorKind::kRange) e.field = "/x_nm";
    throw rpc::to_rpc_error(e);
  }
  return json(true);
}

}  // namespace

void register_scan(rpc::Server& server, Context& ctx) {
  add_command(server, ctx, "scan.start", &engine::Engine::scan_start);
  // scan.stop is the control path: it runs at once, even ahead of queued work.
  add_command(server, ctx, "scan.stop", &engine::Engine::scan_stop, rpc::MethodClass::kControl);
  add_command(server, ctx, "scan.pause", &engine::Engine::scan_pause);
  add_command(server, ctx, "scan.resume", &engine::Engine::scan_resume);
  add(server, ctx, "scan.frame.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return frame_json(c.engine.settings());
  });
  add(server, ctx, "scan.frame.set", frame_set);
  add(server, ctx, "scan.mode.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return mode_json(c.engine.settings().trajectory);
  });
  add(server, ctx, "scan.mode.set", mode_set);
  add(server, ctx, "move.to", move_to);
}

}  // namespace spmscan::api
