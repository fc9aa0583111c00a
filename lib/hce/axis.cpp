// axis.cpp: the affine map of the memory's branch onto the major loop, per sample and per block.
#include "hce/axis.hpp"

#include "model/param_check.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace spmscan {

HceAxis::HceAxis(const HceInverse& inv, TurningPointMemory mem, const HceOptions& opt)
    : detail::HceAxisState{inv, mem, opt} {
  // The lower saturation point ends the descending branch; in closed form both branches meet
  // there (and the ascending one has always been asked).
  x_unit_lo_ = inverse_.drive_unit(-1.0, inverse_.tabulated() ? -1.0 : 1.0);
  x_unit_hi_ = inverse_.drive_unit(1.0, 1.0);
  // The extreme drives of the limit cycle: sample both branches densely (configure time only).
  drive_min_ = drive_max_ = x_unit_lo_;
  for (int i = 0; i <= 4096; ++i) {
    const double s = -1.0 + 2.0 * i / 4096;
    for (double dir : {1.0, -1.0}) {
      const double x = inverse_.drive_unit(s, dir);
      drive_min_ = std::min(drive_min_, x);
      drive_max_ = std::max(drive_max_, x);
    }
  }
  drive_min_ += inverse_.x0();
  drive_max_ += inverse_.x0();
  refresh_map();
  map_prev_ = map_;
}

Result<bool> HceAxis::invertible(const Loop& loop) {
  auto inv = HceInverse::make(loop);
  if (!inv) return inv.error();
  const LoopParams& p = loop.params();
  if (p.n % 2 == 0) {
    return ParamError{"n", std::to_string(p.n), "an odd n (Leaf or Classical) for the HCE",
                      "a Crescent loop's branches are not one-to-one in x: no drive is unique"};
  }
  return true;
}

Result<HceAxis> HceAxis::make(const Loop& loop, const HceOptions& options) {
  if (auto ok = check_options(options); !ok) return ok.error();
  if (auto ok = invertible(loop); !ok) return ok.error();
  auto inv = HceInverse::make(loop);
  if (!inv) return inv.error();
  const HceInverse& h = inv.value();
  const TurningPoint lower{h.saturation_drive(-1.0), h.y0() - h.by()};
  const TurningPoint upper{h.saturation_drive(1.0), h.y0() + h.by()};
  return HceAxis(h, TurningPointMemory(lower, upper), options);
}

Result<HceAxis> HceAxis::make(const FamilyCurve& c, const HceOptions& options) {
  if (auto ok = check_options(options); !ok) return ok.error();
  if (const int k = c.sub_loops(); k > 1) {
    const bool two = k == 2;
    return ParamError{"family", c.info().name, "a single loop (one sub-loop per period)",
                      std::string(c.info().name) + " is a " + (two ? "double" : "triple") +
                          " loop (" + (two ? "2020:62" : "2020:73") + "): x(α) turns " +
                          std::to_string(2 * k) +
                          " times per period; the HCE needs one ascending and one descending "
                          "branch"};
  }
  if (const Loop* loop = c.smooth_loop()) return make(*loop, options);
  auto table = BranchTable::make(c);
  if (!table) return table.error();
  auto owned = std::make_shared<const BranchTable>(table.value());
  const HceInverse h = HceInverse::from_table(*owned);
  const TurningPoint lower{h.saturation_drive(-1.0), h.y0() - h.by()};
  const TurningPoint upper{h.saturation_drive(1.0), h.y0() + h.by()};
  HceAxis axis(h, TurningPointMemory(lower, upper), options);
  axis.table_ = std::move(owned);
  return axis;
}

void HceAxis::copy_rt(const HceAxis& src, BranchTable* table_storage) {
  static_cast<detail::HceAxisState&>(*this) = src;
  if (!inverse_.tabulated()) return;
  *table_storage = src.inverse_.table();
  inverse_.view_table(table_storage);
}

void HceAxis::reset(double at) {
  memory_.reset(at);
  refresh_map();
  map_prev_ = map_;
  s_prev_ = at > 0.0 ? 1.0 : -1.0;
}

void HceAxis::refresh_map() {
  map_ =
      detail::minor_branch_map(memory_.branch(), options_, {x_unit_lo_, x_unit_hi_, inverse_.by()});
  map_version_ = memory_.version();
}

const HceAxis::Map& HceAxis::step(double y, double* s_out) {
  // At a reversal the memory needs the drive of the previous sample: recompute it from the map
  // it was rendered with (the same arithmetic as the block pass, so the same bits).
  memory_.follow(y, [this] {
    return map_prev_.x_off +
           map_prev_.kx * inverse_.drive_unit(s_prev_, map_prev_.dir, map_prev_.w);
  });
  if (memory_.version() != map_version_) refresh_map();
  *s_out = map_.s_off + map_.s_gain * y;
  s_prev_ = *s_out;
  map_prev_ = map_;
  return map_;
}

double HceAxis::drive(double y, HceStatus* status) {
  double s;
  const Map& m = step(y, &s);
  if (status)
    *status =
        s < -1.0 ? HceStatus::kClampedLow : (s > 1.0 ? HceStatus::kClampedHigh : HceStatus::kOk);
  return m.x_off + m.kx * inverse_.drive_unit(s, m.dir, m.w);
}

HceBlockReport HceAxis::drive_block(std::span<const double> y, std::span<double> x) {
  constexpr std::size_t kChunk = 256;
  alignas(64) double s[kChunk], dir[kChunk], kx[kChunk], xoff[kChunk], w[kChunk], xu[kChunk];
  HceBlockReport r;
  const std::size_t total = std::min(y.size(), x.size());
  for (std::size_t base = 0; base < total; base += kChunk) {
    const std::size_t len = std::min(kChunk, total - base);
    for (std::size_t i = 0; i < len; ++i) {  // scalar pass: memory and branch map
      const std::uint64_t v = memory_.version();
      const Map& m = step(y[base + i], &s[i]);
      r.reversals += memory_.version() != v;
      r.clamped_low += s[i] < -1.0;
      r.clamped_high += s[i] > 1.0;
      dir[i] = m.dir;
      kx[i] = m.kx;
      xoff[i] = m.x_off;
      w[i] = m.w;
    }
    inverse_.drive_unit_block({s, len}, {dir, len}, {xu, len}, {w, len});
    for (std::size_t i = 0; i < len; ++i)
      x[base + i] = xoff[i] + kx[i] * xu[i];
  }
  return r;
}

}  // namespace spmscan
