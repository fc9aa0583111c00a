// fit_methods.cpp: model.fit (smooth loops and the families lib/fit fits) and model.fit.cancel.
#include <cmath>
#include <string>
#include <vector>

#include "api/fit_csv.hpp"
#include "api/handlers.hpp"
#include "codec/model_json.hpp"
#include "fit/family_fit.hpp"
#include "fit/fit.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

std::vector<double> read_points(config::Fields& f, const std::string& key) {
  const json& v = config::required(f, key, "an array of numbers");
  const std::string at = f.path(key);
  if (!v.is_array()) config::refuse(at, v, "an array of numbers", "wrong type");
  if (v.size() > kMaxFitPoints) {
    config::refuse(at, json(v.size()),
                   "at most " + std::to_string(kMaxFitPoints) + " points (model.fit's cap)",
                   "array length");
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& e = v[i];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      config::refuse(at + "/" + std::to_string(i), e, "a finite number");
    }
    out.push_back(e.get<double>());
  }
  return out;
}

// The points: "csv" (a file of the data directory) or the arrays drive_V and displacement_nm.
FitPoints read_fit_points(config::Fields& f, const Context& c) {
  FitPoints pts;
  if (f.has("csv")) {
    std::string path;
    f.string("csv", path);
    for (const char* k : {"drive_V", "displacement_nm"}) {
      if (f.has(k)) config::refuse(f.path(k), *f.get(k), "absent when csv is given");
    }
    return read_fit_csv(DataDir(c.config.data_dir), path, f.path("csv"), kMaxFitPoints);
  }
  pts.drive_V = read_points(f, "drive_V");
  pts.displacement_nm = read_points(f, "displacement_nm");
  if (pts.drive_V.size() != pts.displacement_nm.size()) {
    config::refuse(f.path("displacement_nm"), json(pts.displacement_nm.size()),
                   std::to_string(pts.drive_V.size()) + " points (as many as /drive_V)",
                   "array length");
  }
  return pts;
}

// fit_loop and fit_family name their inputs x (the drive) and y (the response).
[[noreturn]] void fit_refused(ParamError e, bool csv) {
  if (e.field == "x")
    e.field = csv ? "/csv" : "/drive_V";
  else if (e.field == "y")
    e.field = csv ? "/csv" : "/displacement_nm";
  else
    e.field = "/" + e.field;
  throw rpc::to_rpc_error(e);
}

[[noreturn]] void fit_cancelled() {
  throw rpc::RpcError{rpc::code::kBusy,
                      "model.fit was cancelled (model.fit.cancel)",
                      {{"field", "/"}, {"value", "cancelled"}}};
}

json errors_json(const ApproximationErrors& e) {
  return {{"max_abs_nm", e.max_abs},
          {"max_rel_percent", e.max_rel_percent},
          {"mean_rel_percent", e.mean_rel_percent},
          {"rms_nm", e.rms},
          {"points", e.points}};
}

FitOptions read_fit_options(config::Fields& f) {
  FitOptions options;
  std::string model = "improved";
  f.string("model", model, {"1995", "improved"});
  options.model = model == "1995" ? FitModel::k1995 : FitModel::kImproved;
  f.integer("m", options.m, 0, kMaxPower);
  if (options.m != 0 && options.m % 2 == 0) {
    config::refuse(f.path("m"), options.m, "0 (automatic) or an odd integer 1 … 99");
  }
  f.integer("n", options.n, 0, kMaxPower);
  return options;
}

void claim(FitJob& job, std::size_t points, const char* model) {
  if (!job.begin(points, model)) {
    throw rpc::RpcError{rpc::code::kBusy,
                        "a model.fit is running: one at a time",
                        {{"field", "/"}, {"value", "busy"}}};
  }
}

json smooth_fit(FitOptions options, const FitPoints& pts, bool csv, FitJob& job) {
  options.should_stop = job.stop_check();
  claim(job, pts.drive_V.size(), options.model == FitModel::k1995 ? "1995" : "improved");
  FitSlot slot(job);
  auto r = fit_loop(pts.drive_V, pts.displacement_nm, options);
  if (job.cancelled()) fit_cancelled();
  if (!r) fit_refused(r.error(), csv);
  const FitResult& fr = r.value();
  return {{"loop", to_json(fr.params)},
          {"m", fr.m},
          {"n", fr.n},
          {"converged", fr.converged},
          {"status", fit_status_name(fr.status)},
          {"iterations", fr.iterations},
          {"residual_std_nm", fr.residual_std},
          {"bic", fr.bic},
          {"errors", errors_json(fr.errors)}};
}

json family_fit(const std::string& family, const FitPoints& pts, bool csv, FitJob& job) {
  FamilyFitOptions options;
  options.family = family;
  options.should_stop = job.stop_check();
  const FamilyInfo* info = family_by_name(family);
  claim(job, pts.drive_V.size(), info != nullptr ? info->name : "family");
  FitSlot slot(job);
  auto r = fit_family(pts.drive_V, pts.displacement_nm, options);
  if (job.cancelled()) fit_cancelled();
  if (!r) {
    fit_refused(r.error(), csv);
  }
  const FamilyFitResult& fr = r.value();
  json se = json::object();
  for (std::size_t k = 0; k < fr.keys.size(); ++k) {
    const double v = fr.standard_errors[k];
    se[fr.keys[k]] = std::isfinite(v) ? json(v) : json(nullptr);
  }
  return {{"loop", to_json(fr.spec)},    {"converged", fr.converged},
          {"iterations", fr.iterations}, {"residual_std_nm", fr.residual_std},
          {"standard_errors", se},       {"errors", errors_json(fr.errors)}};
}

json fit(const json& params, Context& c) {
  config::Fields f = params_of(params);
  std::string axis;
  config::required(f, "axis", "x or y");
  f.string("axis", axis, {"x", "y"});
  const bool csv = f.has("csv");
  const FitPoints pts = read_fit_points(f, c);
  // A family fit (fit_family: backlash_gain and the Fig. 20 loops; it names what it supports)
  // or a smooth one (fit_loop: model, m, n).
  std::string family;
  FitOptions options;
  if (f.has("family")) {
    f.string("family", family);
    for (const char* k : {"model", "m", "n"}) {
      if (f.has(k)) config::refuse(f.path(k), *f.get(k), "absent when family is given");
    }
  } else {
    options = read_fit_options(f);
  }
  bool apply = false;
  f.boolean("apply", apply);
  f.finish();
  json reply =
      family.empty() ? smooth_fit(options, pts, csv, *c.fit) : family_fit(family, pts, csv, *c.fit);
  reply["axis"] = axis;
  reply["applied"] = false;
  if (apply) {
    engine::Settings next = c.engine.settings();
    const AxisLoop a = read_loop(reply["loop"], "/loop");
    const int i = axis == "x" ? 0 : 1;
    next.loops[i] = a.loop;
    next.families[i] = a.family;
    reply.update(commit(c, next, {{"model", model_patch(next)}}));
    reply["applied"] = true;
  }
  return reply;
}

}  // namespace

void register_fit(rpc::Server& server, Context& ctx) {
  add(server, ctx, "model.fit", fit);
  // The control path: only the FitJob's atomics, never the worker's state.
  add(
      server, ctx, "model.fit.cancel",
      [](const json& params, Context& c) {
        params_of(params).finish();
        return json{{"cancelled", c.fit->cancel()}};
      },
      rpc::MethodClass::kControl);
}

}  // namespace spmscan::api
