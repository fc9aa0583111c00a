// state_methods.cpp: drift.*, correction.*, thermal.*, limits.*, state.reset, fault.reset and
// emergency_stop.
#include "api/handlers.hpp"
#include "codec/settings_json.hpp"
#include "codec/thermal_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

json pair_json(const AxisNm& a) {
  return {{"x", a.x}, {"y", a.y}};
}

json drift_reply(const Context& c) {
  json j = drift_json(c.engine.settings().drift);
  j["sensor"] = sensor_drift_json(c.engine.settings().drift_sensor);
  const DriftStatus d = c.engine.status().drift;
  j["components"] = {{"user", pair_json(d.components.user)},
                     {"thermal", pair_json(d.components.thermal)},
                     {"image", pair_json(d.components.image)},
                     {"sensor", pair_json(d.components.sensor)}};
  j["sensor_estimate"] = sensor_estimate_json(d.sensor);
  j["requested"] = pair_json(d.requested);
  j["applied"] = pair_json(d.applied);
  j["saturated"] = {{"x", d.saturated_x}, {"y", d.saturated_y}};
  return j;
}

json drift_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  read_drift(params.is_null() ? json::object() : params, "", next.drift, &next.drift_sensor);
  json drift = drift_json(next.drift);
  drift["sensor"] = sensor_drift_json(next.drift_sensor);
  json reply = commit(c, next, {{"drift", drift}});
  reply["drift"] = drift;
  return reply;
}

// The correction's settings and what it did: between-frame corrections, the last estimate.
json correction_reply(const Context& c) {
  const engine::Status s = c.engine.status();
  return {{"correction", correction_json(c.engine.settings())},
          {"between_frames", s.frame_corrections},
          {"last_sample", s.frame_correction_sample},
          {"estimate_nm", s.correction_estimate_nm},
          {"feedback_hold", false}};
}

json correction_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  read_correction(params.is_null() ? json::object() : params, "", next);
  json reply = commit(c, next, {{"correction", correction_json(next)}});
  reply.update(correction_reply(c));
  reply["correction"] = correction_json(next);
  return reply;
}

// The self-heating constants and what the estimate gives now.
json thermal_reply(const Context& c) {
  const engine::Status s = c.engine.status();
  return {{"thermal", thermal_json(c.engine.settings().thermal)},
          {"offset_nm", pair_json(s.drift.components.thermal)}};
}

json thermal_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  read_thermal(params.is_null() ? json::object() : params, "", next.thermal);
  json reply = commit(c, next, {{"thermal", thermal_json(next.thermal)}});
  reply.update(thermal_reply(c));
  reply["thermal"] = thermal_json(next.thermal);
  return reply;
}

json limits_reply(const Context& c) {
  return {{"limits", limits_json(c.engine.settings().limits)},
          {"hard", limits_json(c.config.hard_limits)}};
}

json limits_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  read_limits(params.is_null() ? json::object() : params, "", next.limits);
  check_within(next.limits, c.config.hard_limits, "");
  json reply = commit(c, next, {{"limits", limits_json(next.limits)}});
  reply.update(limits_reply(c));
  return reply;
}

// Back to the config's defaults: the engine first (it may refuse, e.g. a different model while
// scanning), then the file goes.
json state_reset(const json& params, Context& c) {
  params_of(params).finish();
  engine::Settings next = c.config.defaults;
  next.limits = c.config.hard_limits;
  json reply = commit(c, next, json::object());
  auto removed = c.persistence.reset();
  if (!removed) report_save_error(c, reply, removed.error());
  return reply;
}

}  // namespace

void register_state(rpc::Server& server, Context& ctx) {
  add(server, ctx, "drift.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return drift_reply(c);
  });
  add(server, ctx, "drift.set", drift_set);
  add(server, ctx, "correction.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return correction_reply(c);
  });
  add(server, ctx, "correction.set", correction_set);
  add(server, ctx, "thermal.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return thermal_reply(c);
  });
  add(server, ctx, "thermal.set", thermal_set);
  add(server, ctx, "limits.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return limits_reply(c);
  });
  add(server, ctx, "limits.set", limits_set);
  add(server, ctx, "state.reset", state_reset);
  // The control path: at once on the API thread, never behind a setter or a fit.
  add(
      server, ctx, "fault.reset",
      [](const json& params, Context& c) {
        params_of(params).finish();
        auto r = c.engine.fault_reset();
        // No fault latched is a state conflict like any other (the engine's kBusy, not kFault).
        if (!r) throw rpc::to_rpc_error(r.error());
        return json(true);
      },
      rpc::MethodClass::kControl);
  add(
      server, ctx, "emergency_stop",
      [](const json& params, Context& c) {
        params_of(params).finish();
        c.engine.emergency_stop();
        return json(true);
      },
      rpc::MethodClass::kControl);
}

}  // namespace spmscan::api
