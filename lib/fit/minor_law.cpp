// minor_law.cpp: forward replay of the records under each law, p and table fits, the choice.
#include "fit/minor_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hce/forward.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

Result<bool> check_records(std::span<const MinorRecord> records) {
  if (records.empty()) return check::bad("records", 0, "at least one record");
  const auto near = std::count_if(records.begin(), records.end(),
                                  [](const MinorRecord& r) { return r.near_full; });
  if (near > kMaxNearFullRecords) {
    return check::bad("records", static_cast<double>(near), "at most 8 near_full records");
  }
  for (std::size_t r = 0; r < records.size(); ++r) {
    const std::string at = "records[" + std::to_string(r) + "].";
    const MinorRecord& rec = records[r];
    if (rec.y.size() != rec.x.size()) {
      return check::bad(at + "y", static_cast<double>(rec.y.size()), "as many points as x");
    }
    if (rec.x.size() < rec.warmup + 10) {
      return check::bad(at + "x", static_cast<double>(rec.x.size()),
                        "at least 10 points after the warm-up");
    }
    if (rec.start_at != -1.0 && rec.start_at != 1.0) {
      return check::bad(at + "start_at", rec.start_at, "-1 (lower) or +1 (upper saturation)");
    }
    for (std::size_t i = 0; i < rec.x.size(); ++i) {
      if (!std::isfinite(rec.x[i])) return check::bad(at + "x", rec.x[i], "finite numbers");
      if (!std::isfinite(rec.y[i])) return check::bad(at + "y", rec.y[i], "finite numbers");
    }
  }
  return true;
}

MinorLawError replay(const HceForward& model, std::span<const MinorRecord> records) {
  double s2 = 0.0, s2_near = 0.0, s2_rel = 0.0;
  std::size_t n = 0, near = 0, n_rel = 0;
  MinorLawError e;
  std::size_t k = 0;
  for (const MinorRecord& rec : records) {
    HceForward f = model;
    f.reset(rec.start_at);
    double s2_rec = 0.0;
    for (std::size_t i = 0; i < rec.x.size(); ++i) {
      const double d = f.step(rec.x[i]) - rec.y[i];
      if (i < rec.warmup) continue;
      s2 += d * d;
      ++n;
      if (rec.near_full) {
        s2_near += d * d;
        s2_rec += d * d;
        ++near;
      } else {
        const double r = std::max(f.branch_amplitude(), 0.05);
        s2_rel += d * d / (r * r);
        ++n_rel;
      }
    }
    if (rec.near_full) {
      e.near_each[k++] = std::sqrt(s2_rec / static_cast<double>(rec.x.size() - rec.warmup));
    }
  }
  const double nd = static_cast<double>(n);
  e.rms = std::sqrt(s2 / nd);
  e.rms_relative = n_rel ? std::sqrt(s2_rel / static_cast<double>(n_rel)) : 0.0;
  e.rms_near = near ? std::sqrt(s2_near / static_cast<double>(near)) : 0.0;
  e.near = near;
  return e;
}

// How far e exceeds p = 1's error on its worst near-full record (0 when it does not).
double near_excess(const MinorLawError& e, const MinorLawError& p1) {
  double over = 0.0;
  for (std::size_t k = 0; k < e.near_each.size(); ++k)
    over = std::max(over, e.near_each[k] - p1.near_each[k] * (1.0 + 1e-9));
  return over;
}

// Golden-section search of f on [lo, hi]; returns the argument of the least value found.
template <class F>
double golden(const F& f, double lo, double hi, int iterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < iterations; ++it) {
    if (fc < fd) {
      hi = d, d = c, fd = fc, c = hi - g * (hi - lo), fc = f(c);
    } else {
      lo = c, c = d, fc = fd, d = lo + g * (hi - lo), fd = f(d);
    }
  }
  return 0.5 * (lo + hi);
}

// The table law fitted by coordinate descent over the reversal curves' p and the closed loops'
// ratios; each near-full record's error held at p = 1's (p1).
HceOptions fit_table(const Loop& loop, double p, const MinorLawError& p1,
                     std::span<const MinorRecord> records) {
  // From the 1995 rule (q = r, p = 1), which meets the near-full bound by definition.
  HceOptions o{.minor_split_exponent = 1.0, .minor_loops = MinorLoopLaw::kTable};
  MinorSplitTable& t = o.split_table;
  t.knots = kMinorTableKnots;
  for (int k = 0; k < kMinorTableKnots; ++k) {
    const auto i = static_cast<std::size_t>(k);
    t.amplitude[i] = kMinorTableAmplitudes[k];
    t.ratio[i] = t.amplitude[i];
  }
  auto err = [&](const HceOptions& trial) {
    const MinorLawError e = replay(HceForward::make(loop, trial).value(), records);
    const double over = near_excess(e, p1);
    return e.rms_relative + 1e6 * over;  // a bound, not a trade
  };
  // Tries the coordinate *v over [lo, hi]; keeps the best value found if it improves.
  auto descend = [&](double* v, double lo, double hi) {
    if (!(hi > lo)) return;
    const double before = err(o), kept = *v;
    const double best = golden(
        [&](double q) {
          *v = q;
          return err(o);
        },
        lo, hi, 14);
    *v = best;
    if (!(err(o) < before)) *v = kept;
  };
  for (int sweep = 0; sweep < 3; ++sweep) {
    descend(&o.minor_split_exponent, kMinSplitExponent,
            std::min(kMaxSplitExponent, std::max(2.0 * p, 2.0)));
    for (int k = kMinorTableKnots - 1; k >= 0; --k) {
      const auto i = static_cast<std::size_t>(k);
      const double r = t.amplitude[i];
      if (r >= kNearFullAmplitude) continue;  // held at q = r
      descend(
          &t.ratio[i], std::max(MinorSplitTable::min_ratio(r), k > 0 ? t.ratio[i - 1] : 0.0),
          std::min(MinorSplitTable::max_ratio(r), k + 1 < kMinorTableKnots ? t.ratio[i + 1] : 1.0));
    }
  }
  return o;
}

}  // namespace

Result<MinorLawError> minor_law_error(const LoopParams& params, const HceOptions& options,
                                      std::span<const MinorRecord> records) {
  if (auto ok = check_records(records); !ok) return ok.error();
  auto loop = Loop::make(params);
  if (!loop) return loop.error();
  auto model = HceForward::make(loop.value(), options);
  if (!model) return model.error();
  return replay(model.value(), records);
}

Result<MinorLawFit> fit_minor_law(const LoopParams& params, std::span<const MinorRecord> records) {
  if (auto ok = check_records(records); !ok) return ok.error();
  auto made = Loop::make(params);
  if (!made) return made.error();
  const Loop& loop = made.value();
  if (auto f = HceForward::make(loop); !f) return f.error();  // e.g. a Crescent
  auto scaled = [&](double p) {
    return replay(HceForward::make(loop, {.minor_split_exponent = p}).value(), records);
  };
  MinorLawFit r;
  r.exponent = golden([&](double p) { return scaled(p).rms_relative; }, kMinSplitExponent,
                      kMaxSplitExponent, 24);
  r.scaled_p1 = scaled(1.0);
  r.scaled = scaled(r.exponent);
  r.congruent =
      replay(HceForward::make(loop, {.minor_loops = MinorLoopLaw::kCongruent}).value(), records);
  const HceOptions table_law = fit_table(loop, r.exponent, r.scaled_p1, records);
  r.table = table_law.split_table;
  r.table_exponent = table_law.minor_split_exponent;
  r.tabled = replay(HceForward::make(loop, table_law).value(), records);
  // The choice: least RMS among the laws that keep near-full loops at p = 1's error or better.
  r.chosen = {};
  double best = r.scaled_p1.rms_relative;
  auto consider = [&](const MinorLawError& e, const HceOptions& o) {
    if (e.rms_relative < best && near_excess(e, r.scaled_p1) == 0.0) {
      best = e.rms_relative;
      r.chosen = o;
    }
  };
  consider(r.scaled, {.minor_split_exponent = r.exponent});
  consider(r.congruent, {.minor_loops = MinorLoopLaw::kCongruent});
  consider(r.tabled, table_law);
  return r;
}

}  // namespace spmscan
