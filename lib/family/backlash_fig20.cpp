// backlash_fig20.cpp: the Fig. 20 loops — which of β, γ, bx each fixes or derives, and its form.
#include "family/backlash_fig20.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "family/backlash.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// What a Fig. 20 loop takes as keys and what it fixes.
struct Restriction {
  bool relay;        // β = 90°
  bool no_whiskers;  // tanβ = by/(bx − a), or bx = a for a relay
  bool gamma_key;    // γ is a key (else γ = 0)
  BacklashForm form;
};

Restriction restriction(Fig20 l) {
  using F = BacklashForm;
  switch (l) {
    case Fig20::kBacklashGain:
      return {false, false, true, F::kBacklashGain47};
    case Fig20::kBacklashGainNoWhiskers:
    case Fig20::kBacklashAttenuationNoWhiskers:
      return {false, true, true, F::kBacklashGain47};
    case Fig20::kBacklashAttenuation:
      return {false, false, true, F::kBacklashGain47};
    case Fig20::kBacklash:
      return {false, false, false, F::kBacklash50};
    case Fig20::kBacklashNoWhiskers:
      return {false, true, false, F::kBacklash50};
    case Fig20::kRelayGain:
    case Fig20::kRelayAttenuation:
      return {true, false, true, F::kRelayGain52};
    case Fig20::kRelayGainNoWhiskers:
    case Fig20::kRelayAttenuationNoWhiskers:
      return {true, true, true, F::kRelayGain52};
    case Fig20::kRelay:
      return {true, false, false, F::kRelay53};
    case Fig20::kRelayNoWhiskers:
      return {true, true, false, F::kRelay53};
  }
  return {false, false, true, F::kBacklashGain47};
}

const char* family_name(Fig20 l) {
  switch (l) {
    case Fig20::kBacklashGain:
      return "backlash_gain";
    case Fig20::kBacklashGainNoWhiskers:
      return "backlash_gain_no_whiskers";
    case Fig20::kBacklashAttenuation:
      return "backlash_attenuation";
    case Fig20::kBacklashAttenuationNoWhiskers:
      return "backlash_attenuation_no_whiskers";
    case Fig20::kBacklash:
      return "backlash";
    case Fig20::kBacklashNoWhiskers:
      return "backlash_no_whiskers";
    case Fig20::kRelayGain:
      return "relay_gain";
    case Fig20::kRelayGainNoWhiskers:
      return "relay_gain_no_whiskers";
    case Fig20::kRelayAttenuation:
      return "relay_attenuation";
    case Fig20::kRelayAttenuationNoWhiskers:
      return "relay_attenuation_no_whiskers";
    case Fig20::kRelay:
      return "relay";
    case Fig20::kRelayNoWhiskers:
      return "relay_no_whiskers";
  }
  return "backlash_gain";
}

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_fig20(Fig20 loop, const FamilySpec& spec) {
  const Restriction r = restriction(loop);
  BacklashShape s{spec.get("a"), 0.0, spec.get("by"), kInf, 0.0, r.form};
  std::vector<DerivedValue> extra;
  s.bx = r.relay && r.no_whiskers ? s.a : spec.get("bx");
  if (r.relay && r.no_whiskers) extra.push_back({"bx", s.bx, "bx = a: relay without whiskers"});
  if (r.gamma_key) s.tan_gamma = std::tan(spec.get("gamma_deg") * kRadPerDeg);
  const char* beta_key = "";
  if (!r.relay && r.no_whiskers) {
    if (!(s.a < s.bx)) {
      return check::bad("a", s.a, "a < bx = " + check::num(s.bx),
                        "without whiskers tanβ = by/(bx − a) (text after 2020:53)");
    }
    s.tan_beta = s.by / (s.bx - s.a);
    extra.push_back({"beta_deg", std::atan(s.tan_beta) / kRadPerDeg,
                     "β from tanβ = by/(bx − a): no whiskers (text after 2020:53)"});
  } else if (!r.relay) {
    const double beta = spec.get("beta_deg");
    s.tan_beta = beta == 90.0 ? kInf : std::tan(beta * kRadPerDeg);
    beta_key = "beta_deg";
  }
  auto checked = check_backlash_shape(s, beta_key, r.gamma_key ? "gamma_deg" : "");
  if (!checked) return checked.error();
  return BacklashFamily::of(*family_by_name(family_name(loop)), spec, checked.value(),
                            std::move(extra));
}

}  // namespace spmscan
