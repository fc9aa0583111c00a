// gpio_spi.hpp: SPI bit-banged through GpioLines — a sample's DAC words framed by chip select
// and clocked per CPOL/CPHA, the LDAC pulse, and the line-sync, frame-sync and pixel-clock
// outputs for an external ADC or lock-in amplifier.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/dac_frame.hpp"
#include "drivers/gpio_lines.hpp"

namespace spmscan {

/// Which output of a GpioLines each signal is (−1: not wired).
struct SpiWiring {
  int sclk = -1;                              ///< serial clock
  int sdi = -1;                               ///< data to the DAC (MOSI / DIN)
  std::array<int, kChannels> cs{-1, -1, -1};  ///< chip select (SYNC̄) of chip k, active low
  int ldac = -1;                              ///< LDAC̄, active low
  int line_sync = -1;                         ///< high from the update of a stroke's first sample
  int frame_sync = -1;                        ///< high from the update of a frame's first sample
  int pixel_clock = -1;                       ///< rises at the update of each image sample
};

/// The levels each wired line rests at (CS and LDAC high, SCLK at CPOL, data and syncs low).
bool spi_idle_level(const SpiWiring& w, SpiMode m, int line);

/// Clocks frames out: for each word CS low, for each bit MSB first the data line set and the
/// clock edges per mode (CPHA 0: data, leading edge, trailing edge; CPHA 1: leading edge, data,
/// trailing edge — the DAC samples on the second of the pair), CS high; then LDAC pulsed low.
class GpioSpi {
 public:
  GpioSpi(GpioLines* lines, SpiWiring wiring, SpiMode mode);

  /// Drives every wired line to its idle level.
  void idle() noexcept;
  /// One word of bits on chip select `chip`.
  void word(std::uint32_t w, int bits, int chip) noexcept;
  /// The LDAC pulse (when wired).
  void ldac() noexcept;
  /// One sample: the sync outputs drop, the frame's words, the LDAC pulse when the frame asks,
  /// then the sync outputs rise for the sample's RasterTag flags (kLineStart, kFrameStart) and
  /// the pixel clock for an image sample (pixel != kNoPixel).
  void sample(const SampleFrame& f, std::uint16_t flags, bool image_pixel) noexcept;

 private:
  void set(int line, bool level) noexcept {
    if (line >= 0) lines_->set(line, level);
  }

  GpioLines* lines_;
  SpiWiring w_;
  SpiMode mode_;
};

}  // namespace spmscan
