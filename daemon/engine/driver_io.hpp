// driver_io.hpp: the engine's RT reads of its driver beyond write() — fault events, input rows,
// the displacement sensor and the true position — into the status; and the read-back at start.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/driver.hpp"
#include "engine/renderer.hpp"
#include "engine/status.hpp"

namespace spmscan::engine {

/// Buffers for the driver's input rows, allocated at construction (non-RT); poll() is RT-safe.
class DriverIo {
 public:
  /// Room for `rows` input rows per poll (the largest block the engine writes).
  DriverIo(const DriverInfo& info, std::size_t rows);

  /// After each write(): every pending fault event — the first latches Fault::kDriverFault;
  /// its unreachable channels stay unreachable, and keep `parked` false (they are not known to
  /// be at park) — then the input rows (the latest into the status), the sensor and the true
  /// position. Never allocates, blocks or throws.
  void poll(Driver& d, Renderer& r, Status& st) noexcept;

  /// The driver's read-back of its outputs after activate(), when it has one (non-RT).
  static std::optional<std::array<double, kChannels>> read_back(Driver& d, const DriverInfo& info);

 private:
  std::size_t inputs_;
  int sensor_x_ = -1, sensor_y_ = -1;  // the position sensor's input columns (−1: none)
  std::vector<std::uint64_t> sample_;
  std::vector<double> values_;
  ChannelMask unreachable_ = 0;
};

}  // namespace spmscan::engine
