// trajectory.cpp: validation and dispatch of the scan modes, and the modes' names.
#include "scan/trajectory.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <string>

namespace spmscan {
namespace {

constexpr const char* kModeNames[] = {"raster", "raster_idle", "circle", "spiral", "cycloid"};

}  // namespace

const char* scan_mode_name(ScanMode m) {
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(kModeNames) ? kModeNames[i] : "unknown";
}

bool scan_mode_from_name(const char* name, ScanMode* out) {
  if (name == nullptr) return false;
  for (std::size_t i = 0; i < std::size(kModeNames); ++i) {
    if (std::strcmp(name, kModeNames[i]) == 0) {
      *out = static_cast<ScanMode>(i);
      return true;
    }
  }
  return false;
}

Result<Trajectory> Trajectory::make(const TrajectoryConfig& c) {
  auto built = [&c](auto r) -> Result<Trajectory> {
    if (!r) return r.error();
    return Trajectory(c, Generator(std::move(r.value())));
  };
  switch (c.mode) {
    case ScanMode::kRaster:
      return built(RasterMode::make(c.frame));
    case ScanMode::kRasterIdle:
      return built(RasterIdle::make(c.frame, c.idle_speed_ratio));
    case ScanMode::kCircle:
      return built(Circle::make(c.frame));
    case ScanMode::kSpiral:
      return built(Spiral::make(c.frame, c.spiral_turns, c.spiral_constant_linear_speed));
    case ScanMode::kCycloid:
      return built(Cycloid::make(c.frame, c.cycloid_radius));
  }
  return ParamError{"mode",
                    std::to_string(static_cast<int>(c.mode)),
                    "raster, raster_idle, circle, spiral or cycloid",
                    {}};
}

std::size_t Trajectory::fill(TrajectoryState& s, std::span<double> u, std::span<double> v,
                             std::span<RasterTag> tag) const {
  return std::visit([&](const auto& m) { return m.fill(s, u, v, tag); }, gen_);
}

void Trajectory::start_point(double* u, double* v) const {
  // The generator's own first sample, so that the start matches fill() bit for bit.
  TrajectoryState s;
  RasterTag t;
  fill(s, {u, 1}, {v, 1}, {&t, 1});
}

std::uint64_t Trajectory::frame_samples() const {
  return std::visit([](const auto& m) { return m.frame_samples(); }, gen_);
}

double Trajectory::u_extent() const {
  return std::visit([](const auto& m) { return m.u_extent(); }, gen_);
}

double Trajectory::v_extent() const {
  return std::visit([](const auto& m) { return m.v_extent(); }, gen_);
}

double Trajectory::max_step() const {
  return std::visit([](const auto& m) { return m.max_step(); }, gen_);
}

std::uint64_t Trajectory::frame_offset(const TrajectoryState& s) const {
  return std::visit([&](const auto& m) { return m.frame_offset(s); }, gen_);
}

double Trajectory::progress(const TrajectoryState& s) const {
  const auto done = std::visit([&](const auto& m) { return m.frame_offset(s); }, gen_);
  return std::clamp(static_cast<double>(done) / static_cast<double>(frame_samples()), 0.0, 1.0);
}

}  // namespace spmscan
