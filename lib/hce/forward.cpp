// forward.cpp: the mirrored memory, the branch map and a bracketed root solve per sample.
#include "hce/forward.hpp"

#include "model/brent.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

// The memory's branch read back in (drive, displacement): the forward memory holds it swapped.
MemoryBranch unswapped(const MemoryBranch& b) {
  return {b.dir, {b.from.y, b.from.x}, {b.to.y, b.to.x}, b.major, b.to_saturation};
}

}  // namespace

HceForward::HceForward(const HceInverse& inv, TurningPointMemory mem, const HceOptions& opt)
    : inverse_(inv), memory_(mem), options_(opt) {
  ends_ = {inverse_.drive_unit(-1.0, 1.0), inverse_.drive_unit(1.0, 1.0), inverse_.by()};
  reset(-1.0);
}

Result<HceForward> HceForward::make(const Loop& loop, const HceOptions& options,
                                    const std::optional<CreepParams>& creep) {
  if (auto ok = check_options(options); !ok) return ok.error();
  if (loop.params().n % 2 == 0) {
    return check::bad("n", loop.params().n, "an odd n (Leaf or Classical)",
                      "a Crescent loop's branches are not one-to-one in x");
  }
  auto inv = HceInverse::make(loop);
  if (!inv) return inv.error();
  const HceInverse& h = inv.value();
  // Mirrored saturation points: "y" is the drive the memory follows, "x" the displacement.
  const TurningPoint lower{h.y0() - h.by(), h.saturation_drive(-1.0)};
  const TurningPoint upper{h.y0() + h.by(), h.saturation_drive(1.0)};
  HceForward f(h, TurningPointMemory(lower, upper), options);
  f.drive_span_ = upper.y - lower.y;
  if (creep) {
    auto c = CreepModel::make(*creep);
    if (!c) return c.error();
    f.creep_ = c.value();
  }
  f.reset(-1.0);
  return f;
}

void HceForward::reset(double at) {
  memory_.reset(at);
  refresh_map();
  h_prev_ = inverse_.y0() + (at > 0.0 ? 1.0 : -1.0) * inverse_.by();
  if (creep_) creep_->reset(h_prev_);
}

void HceForward::refresh_map() {
  map_ = detail::minor_branch_map(unswapped(memory_.branch()), options_, ends_);
  u_lo_ = inverse_.drive_unit(-1.0, map_.dir, map_.w);
  u_hi_ = inverse_.drive_unit(1.0, map_.dir, map_.w);
  map_version_ = memory_.version();
}

double HceForward::hysteretic(double x) {
  memory_.follow(x, [this] { return h_prev_; });
  if (memory_.version() != map_version_) refresh_map();
  const detail::HceBranchMap& m = map_;
  if (m.s_gain == 0.0 || m.kx == 0.0) return memory_.branch().from.x;  // a branch of no span
  // x = x_off + kx·X(s): X rises with s on both branches, so s is bracketed by [−1, 1].
  const double u = (x - m.x_off) / m.kx;
  double s;
  if (u <= u_lo_) {
    s = -1.0;
  } else if (u >= u_hi_) {
    s = 1.0;
  } else {
    auto g = [&](double t) { return inverse_.drive_unit(t, m.dir, m.w) - u; };
    s = brent_root(g, -1.0, 1.0, u_lo_ - u, u_hi_ - u, 1e-13);
  }
  return (s - m.s_off) / m.s_gain;
}

double HceForward::step(double x) {
  const double h = hysteretic(x);
  h_prev_ = h;
  if (!creep_) return h;
  const double y = h + creep_->creep();  // the mirror of CreepModel::compensate
  creep_->step(h);
  return y;
}

std::size_t HceForward::run(std::span<const double> x, std::span<double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i)
    y[i] = step(x[i]);
  return n;
}

}  // namespace spmscan
