// calibrate_profile.cpp: the saved profile of a calibration run, checked by the profile codec.
#include "api/calibrate_profile.hpp"

#include "codec/fields.hpp"
#include "codec/model_json.hpp"
#include "hce/creep.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

// The log law as the profile holds it (the fit of the log law, whichever law was chosen).
engine::CreepSettings creep_settings(const CreepFitResult& c) {
  engine::CreepSettings s;
  s.law = engine::CreepLaw::kLog;
  s.gamma_per_decade = c.log.params.gamma_per_decade;
  s.t0_s = c.log.params.t0_s;
  s.horizon_s = c.log.params.horizon_s;
  return s;
}

json creep_law_json(const CreepLawFit& f, CreepModelLaw law, double step_rms) {
  json j = {{"rms_nm", f.rms},
            {"rms_percent", step_rms > 0 ? 100.0 * f.rms / step_rms : 0.0},
            {"bic", f.bic},
            {"parameters", f.parameters}};
  if (law == CreepModelLaw::kLog) {
    j["gamma_per_decade"] = f.params.gamma_per_decade;
    j["t0_s"] = f.params.t0_s;
  } else {
    json tau = json::array(), w = json::array();
    for (int k = 0; k < f.params.modes; ++k) {
      tau.push_back(f.params.tau_s[static_cast<std::size_t>(k)]);
      w.push_back(f.params.weight[static_cast<std::size_t>(k)]);
    }
    j["tau_s"] = tau;
    j["weight"] = w;
  }
  return j;
}

}  // namespace

Result<config::ModelProfile> calib_profile(const config::ModelProfile& base,
                                           const std::array<const CalibIdentification*, 2>& ids,
                                           const std::string& description) {
  config::ModelProfile p = base;
  p.description = description;
  for (std::size_t i = 0; i < 2; ++i) {
    if (ids[i] == nullptr) continue;
    p.loops[i] = ids[i]->loop.params;
    p.families[i].reset();
    p.hce[i] = ids[i]->hce;
    p.creep[i] = creep_settings(ids[i]->creep);
  }
  // Decode what is encoded: the profile must read back, unchanged, as model.profiles reads it.
  const json j = json::parse(profile_json(p).dump());
  config::ModelProfile back;
  try {
    read_profile(j, "", back);
  } catch (const config::FieldError& e) {
    ParamError err = e.error;
    err.reason = "the identified profile does not validate" +
                 (err.reason.empty() ? std::string() : ": " + err.reason);
    return err;
  }
  if (!(back == p)) {
    return ParamError{"", j.dump(), "a profile that reads back as written",
                      "the identified profile changes in its JSON round trip"};
  }
  return back;
}

json calib_axis_json(const CalibIdentification& id) {
  const CreepFitResult& c = id.creep;
  const MinorLawFit& law = id.law;
  const json minor = minor_loop_json(id.hce);  // the codec's law names
  return {
      {"mean_rel_percent", id.mean_rel_percent},
      {"predicted_residual_percent", id.predicted_residual_percent},
      {"loop", to_json(id.loop.params)},
      {"loop_converged", id.loop.converged},
      {"creep",
       {{"chosen", creep_law_name(c.law)},
        {"saved", "log"},  // the profile schema's one law
        {"log", creep_law_json(c.log, CreepModelLaw::kLog, c.step_rms)},
        {"modes", creep_law_json(c.modes, CreepModelLaw::kModes, c.step_rms)}}},
      {"minor_loop",
       {{"chosen", minor.at("law")},
        {"law", minor},
        {"rms_nm",
         {{"scaled_p1", law.scaled_p1.rms},
          {"scaled", law.scaled.rms},
          {"congruent", law.congruent.rms},
          {"table", law.tabled.rms}}}}},
  };
}

}  // namespace spmscan::api
