// sensor_rig.hpp: constant-drive output blocks and a reader of a driver's input rows, for the
// sensor, fault and read-back tests.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/driver.hpp"

namespace spmscan::test {

/// An OutputBlock of n samples holding X and Y at constant volts (Z at 0).
struct HeldBlock {
  std::array<std::vector<double>, kChannels> volts;
  std::vector<double> target_x, target_y;
  std::vector<RasterTag> tags;
  OutputBlock block;

  HeldBlock(std::uint64_t first, std::size_t n, double rate_hz, double x_V, double y_V)
      : volts{std::vector<double>(n, x_V), std::vector<double>(n, y_V), std::vector<double>(n)},
        target_x(n),
        target_y(n),
        tags(n, RasterTag{0, kNoPixel, 0}) {
    block.first_sample = first;
    block.sample_rate_hz = rate_hz;
    for (int c = 0; c < kChannels; ++c)
      block.volts[c] = volts[c];
    block.target_x_nm = target_x;
    block.target_y_nm = target_y;
    block.tags = tags;
  }
  HeldBlock(const HeldBlock&) = delete;  // block points into the vectors
  HeldBlock& operator=(const HeldBlock&) = delete;
};

/// Preallocated rows for read_inputs() of a driver with `inputs` input channels.
class InputReader {
 public:
  InputReader(Driver& d, std::size_t rows, std::size_t inputs = 2)
      : d_(d), inputs_(inputs), sample_(rows), values_(rows * inputs) {}
  /// Takes the pending rows (as many as fit); returns their count.
  std::size_t read() { return n_ = d_.read_inputs({sample_, values_}); }
  std::uint64_t sample(std::size_t r) const { return sample_[r]; }  ///< row r's tag
  double value(std::size_t r, std::size_t k) const { return values_[r * inputs_ + k]; }

 private:
  Driver& d_;
  std::size_t inputs_;
  std::vector<std::uint64_t> sample_;
  std::vector<double> values_;
  std::size_t n_ = 0;
};

}  // namespace spmscan::test
