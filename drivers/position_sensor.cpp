// position_sensor.cpp: the sim sensor's options and its filter coefficient.
#include "drivers/position_sensor.hpp"

#include <cmath>
#include <numbers>

namespace spmscan {

driver_options::Check read_sensor(const nlohmann::json& options, SensorOptions* out) {
  static constexpr const char* kKeys[] = {"noise_nm_rms", "bandwidth_hz", "offset_nm", "seed"};
  if (!options.is_object() || !options.contains("sensor")) return std::nullopt;
  const nlohmann::json& j = options["sensor"];
  const std::string path = std::string(driver_options::kRoot) + ".sensor";
  if (auto e = driver_options::check_object(j, path, kKeys)) return e;
  SensorOptions o;
  using driver_options::read_number;
  if (auto e = read_number(j, "noise_nm_rms", path, 0.0, kMaxSensorNoiseNm, &o.noise_nm_rms))
    return e;
  if (auto e = read_number(j, "bandwidth_hz", path, kMinSensorBandwidthHz, kMaxSensorBandwidthHz,
                           &o.bandwidth_hz))
    return e;
  if (auto e =
          read_number(j, "offset_nm", path, -kMaxSensorOffsetNm, kMaxSensorOffsetNm, &o.offset_nm))
    return e;
  if (auto e = driver_options::read_uint(j, "seed", path, 0, 1ull << 53, &o.seed)) return e;
  *out = o;
  return std::nullopt;
}

PositionSensor::PositionSensor(const SensorOptions& o, int axis, double sample_rate_hz)
    : normal_(o.seed * 2 + static_cast<std::uint64_t>(axis)),
      a_(1.0 - std::exp(-2.0 * std::numbers::pi * o.bandwidth_hz / sample_rate_hz)),
      offset_(o.offset_nm),
      sigma_(o.noise_nm_rms) {}

}  // namespace spmscan
