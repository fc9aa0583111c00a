// play.cpp: the names of a play's outcomes and the check of a drive before it is played.
#include "engine/play.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "engine/pipeline.hpp"
#include "engine/settings.hpp"
#include "model/param_check.hpp"

namespace spmscan::engine {
namespace {

using check::num;

// One axis: every sample finite and inside [min_V, max_V], every step within the slew rule.
Result<bool> check_axis(const std::vector<double>& v, const ChannelLimits& l, double fs,
                        const char* name) {
  const double step = slew_step_V(l, fs);
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string at = std::string("play.") + name + "[" + std::to_string(k) + "]";
    if (!std::isfinite(v[k])) return ParamError{at, num(v[k]), "a finite voltage", {}};
    if (v[k] < l.min_V || v[k] > l.max_V) {
      return ParamError{at, num(v[k]), "[" + num(l.min_V) + ", " + num(l.max_V) + "] V",
                        "the limits in force", ErrorKind::kRange};
    }
    if (k > 0 && std::abs(v[k] - v[k - 1]) > step) {
      return ParamError{at, num(v[k]),
                        "[" + num(v[k - 1] - step) + ", " + num(v[k - 1] + step) + "] V",
                        "a step of at most slew_V_per_s / sample_rate_hz = " + num(step) +
                            " V from the sample before",
                        ErrorKind::kRange};
    }
  }
  return true;
}

}  // namespace

const char* play_outcome_name(PlayOutcome o) {
  switch (o) {
    case PlayOutcome::kPending:
      return "pending";
    case PlayOutcome::kRunning:
      return "running";
    case PlayOutcome::kDone:
      return "done";
    case PlayOutcome::kStopped:
      return "stopped";
    case PlayOutcome::kFault:
      return "fault";
  }
  return "unknown";
}

Result<bool> check_play(const PlayBuffer& p, const Limits& limits, double sample_rate_hz) {
  if (p.x_V.empty()) return ParamError{"play.x_V", "empty", "at least one sample", {}};
  if (p.y_V.size() != p.x_V.size()) {
    return ParamError{"play.y_V",
                      std::to_string(p.y_V.size()) + " samples",
                      std::to_string(p.x_V.size()) + " samples (as many as play.x_V)",
                      {}};
  }
  if (auto r = check_axis(p.x_V, limits.channel[0], sample_rate_hz, "x_V"); !r) return r;
  if (auto r = check_axis(p.y_V, limits.channel[1], sample_rate_hz, "y_V"); !r) return r;
  if (p.outcome.load(std::memory_order_acquire) != PlayOutcome::kPending) {
    return ParamError{"play.outcome",
                      play_outcome_name(p.outcome.load()),
                      "pending (a buffer not played before)",
                      {}};
  }
  return true;
}

void prepare_play(PlayBuffer& p) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  p.sensor_x_nm.assign(p.size(), kNaN);
  p.sensor_y_nm.assign(p.size(), kNaN);
  p.played.store(0, std::memory_order_relaxed);
  p.captured.store(0, std::memory_order_relaxed);
}

}  // namespace spmscan::engine
