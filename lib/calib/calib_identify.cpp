// calib_identify.cpp: creep from the holds → deconvolution → major loop → minor-loop law →
// the correction's error per open span.
#include "calib/calib_identify.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

// The error of a stage, its field prefixed by the stage's name.
ParamError staged(const char* stage, ParamError e) {
  e.field = std::string(stage) + "." + e.field;
  return e;
}

// The samples of every segment of one kind, every `thin`-th.
void gather(const CalibSequence& s, CalibSegmentKind k, std::span<const double> h, std::size_t thin,
            std::vector<double>& x, std::vector<double>& y) {
  for (const auto& seg : s.of_kind(k)) {
    for (std::size_t i = seg.begin; i < seg.end; i += thin) {
      x.push_back(s.drive[i]);
      y.push_back(h[i]);
    }
  }
}

// The records of the minor-loop law (the triangle, the reversal curves and the centred loops):
// every segment that starts at a saturation point, its
// drive as commanded and its displacement with creep removed; major cycles as near-full checks.
std::vector<MinorRecord> minor_records(const CalibSequence& s, std::span<const double> h) {
  std::vector<MinorRecord> out;
  int near_full = 0;
  for (CalibSegmentKind k : {CalibSegmentKind::kMinorLoop, CalibSegmentKind::kReversalCurve,
                             CalibSegmentKind::kCentredLoop, CalibSegmentKind::kMajorLoop}) {
    for (const auto& seg : s.of_kind(k)) {
      const bool full = k == CalibSegmentKind::kMajorLoop;
      if (seg.start_at == 0 || (full && near_full >= kMaxNearFullRecords)) continue;
      near_full += full ? 1 : 0;
      const std::size_t n = seg.end - seg.begin;
      out.push_back({std::span<const double>(s.drive).subspan(seg.begin, n),
                     h.subspan(seg.begin, n), static_cast<double>(seg.start_at), full});
    }
  }
  return out;
}

double predicted_residual(const CalibIdentification& r) {
  const LoopParams& p = r.loop.params;
  const double slope = p.bx > 0.0 ? p.by / p.bx : 0.0;
  const double m = slope * r.minor.rms_drive;
  const double s2 = r.loop.errors.rms * r.loop.errors.rms +
                    (r.creep.law == CreepModelLaw::kModes ? r.creep.modes.rms * r.creep.modes.rms
                                                          : r.creep.log.rms * r.creep.log.rms) +
                    m * m;
  return p.by > 0.0 ? 100.0 * std::sqrt(s2) / (2.0 * p.by) : 0.0;
}

}  // namespace

Result<CalibIdentification> calib_identify(const CalibSequence& s, std::span<const double> sensor,
                                           const CalibIdentifyOptions& o) {
  if (sensor.size() != s.drive.size()) {
    return check::bad(
        "sensor", static_cast<double>(sensor.size()),
        "one reading per sample of the sequence (" + std::to_string(s.drive.size()) + ")");
  }
  if (!(o.loop_points >= 100)) return check::bad("loop_points", o.loop_points, "at least 100");
  auto stop = [&] { return o.should_stop && o.should_stop(); };
  CalibIdentification r;
  // (1) Creep from the holds.
  std::vector<CreepHold> holds;
  for (const auto& seg : s.of_kind(CalibSegmentKind::kHold))
    holds.push_back({seg.begin, seg.end});
  CreepFitOptions co = o.creep;
  co.should_stop = o.should_stop;
  auto creep = fit_creep(s.drive, sensor, s.sample_rate_hz, holds, co);
  if (!creep) return staged("creep", creep.error());
  r.creep = creep.value();
  if (r.creep.stopped || stop()) return r.cancelled = true, r;
  // (2) The hysteretic part of the whole record.
  auto h = deconvolve_creep(r.creep.params, sensor);
  if (!h) return staged("creep", h.error());
  // (3) The limit cycle on the recorded major cycles.
  std::size_t n = 0;
  for (const auto& seg : s.of_kind(CalibSegmentKind::kMajorLoop))
    n += seg.end - seg.begin;
  const std::size_t thin = std::max<std::size_t>(1, (n + o.loop_points - 1) / o.loop_points);
  std::vector<double> lx, ly;
  gather(s, CalibSegmentKind::kMajorLoop, h.value(), thin, lx, ly);
  FitOptions lo = o.loop;
  lo.should_stop = o.should_stop;
  auto loop = fit_loop(lx, ly, lo);
  if (!loop) return staged("loop", loop.error());
  r.loop = loop.value();
  r.mean_rel_percent = r.loop.errors.mean_rel_percent;
  if (stop()) return r.cancelled = true, r;
  // (4) The minor-loop law on the decaying triangle, which starts at the lower saturation point.
  std::vector<double> mx, my;
  gather(s, CalibSegmentKind::kMinorLoop, h.value(), 1, mx, my);
  // p of the scaled law alone, for the predicted residual's drive term.
  auto minor = fit_minor_split_exponent(r.loop.params, mx, my, -1.0);
  if (!minor) return staged("minor", minor.error());
  r.minor = minor.value();
  if (stop()) return r.cancelled = true, r;
  // The law the data chooses (scaled p, congruent, table) from the decaying triangle and the
  // reversal curves, the recorded major cycles holding it to p = 1's near full range.
  const std::vector<MinorRecord> records = minor_records(s, h.value());
  auto law = fit_minor_law(r.loop.params, records);
  if (!law) return staged("minor", law.error());
  r.law = law.value();
  r.hce = r.law.chosen;
  // (5) The error the chosen law leaves per unit of open span, for the compulsory correction.
  auto corr = fit_error_per_open_span(r.loop.params, r.hce, records);
  if (!corr) return staged("correction", corr.error());
  r.correction = corr.value();
  r.predicted_residual_percent = predicted_residual(r);
  return r;
}

}  // namespace spmscan
