// blocks.hpp: output blocks and temporary directories for the driver tests.
#pragma once

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/driver.hpp"

namespace spmscan::test {

/// The storage behind an OutputBlock of n samples: a triangle on X (±amp_V), a slower one on
/// Y, a small Z, targets and raster tags that differ per sample.
struct BlockData {
  std::array<std::vector<double>, kChannels> volts;
  std::vector<double> target_x, target_y;
  std::vector<RasterTag> tags;
  OutputBlock block;

  BlockData(std::uint64_t first, std::size_t n, double rate_hz, double amp_V = 200.0) {
    for (auto& v : volts)
      v.resize(n);
    target_x.resize(n);
    target_y.resize(n);
    tags.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double k = static_cast<double>(first + i);
      const double phase = k / 400.0 - static_cast<double>(static_cast<std::uint64_t>(k / 400.0));
      volts[0][i] = amp_V * (phase < 0.5 ? 4 * phase - 1 : 3 - 4 * phase);
      volts[1][i] = 0.37 * volts[0][i] + k * 1e-3;
      volts[2][i] = 0.1 + 1e-4 * k;
      target_x[i] = 3.1 * volts[0][i] + 0.25;
      target_y[i] = -1.7 * volts[1][i];
      tags[i] = {static_cast<std::uint32_t>((first + i) / 100),
                 (first + i) % 7 == 0 ? kNoPixel : static_cast<std::uint32_t>((first + i) % 100),
                 static_cast<std::uint16_t>((first + i) % 64)};
    }
    block.first_sample = first;
    block.sample_rate_hz = rate_hz;
    for (int c = 0; c < kChannels; ++c)
      block.volts[c] = volts[c];
    block.target_x_nm = target_x;
    block.target_y_nm = target_y;
    block.tags = tags;
    block.amplifier_enable = (first / n) % 2 == 0;
  }
  BlockData(const BlockData&) = delete;  // block points into the vectors
  BlockData& operator=(const BlockData&) = delete;
};

/// A fresh directory under /tmp (mkdtemp), removed with its files at the end of the test.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/spmscan-drivers-XXXXXX";
    const char* d = mkdtemp(tmpl);
    EXPECT_NE(d, nullptr);
    path_ = d != nullptr ? d : "/tmp";
  }
  ~TempDir() {
    std::error_code ec;
    if (path_ != "/tmp") std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace spmscan::test
