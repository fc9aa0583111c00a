// gpio_spi.cpp: the SPI bit-banger over GpioLines.
#include "drivers/gpio_spi.hpp"

#include "scan/raster.hpp"

namespace spmscan {

bool spi_idle_level(const SpiWiring& w, SpiMode m, int line) {
  if (line == w.sclk) return m.cpol;
  if (line == w.ldac) return true;
  for (int cs : w.cs)
    if (line == cs) return true;
  return false;
}

GpioSpi::GpioSpi(GpioLines* lines, SpiWiring wiring, SpiMode mode)
    : lines_(lines), w_(wiring), mode_(mode) {}

void GpioSpi::idle() noexcept {
  for (int line : {w_.sclk, w_.sdi, w_.ldac, w_.line_sync, w_.frame_sync, w_.pixel_clock, w_.cs[0],
                   w_.cs[1], w_.cs[2]})
    set(line, line >= 0 && spi_idle_level(w_, mode_, line));
}

void GpioSpi::word(std::uint32_t w, int bits, int chip) noexcept {
  const bool idle = mode_.cpol;
  set(w_.cs[chip], false);
  for (int b = bits - 1; b >= 0; --b) {
    const bool bit = ((w >> b) & 1u) != 0;
    if (mode_.cpha) {  // shift on the leading edge, sample on the trailing one
      set(w_.sclk, !idle);
      set(w_.sdi, bit);
      set(w_.sclk, idle);
    } else {  // data set before the leading edge, which samples it
      set(w_.sdi, bit);
      set(w_.sclk, !idle);
      set(w_.sclk, idle);
    }
  }
  set(w_.cs[chip], true);
}

void GpioSpi::ldac() noexcept {
  set(w_.ldac, false);
  set(w_.ldac, true);
}

void GpioSpi::sample(const SampleFrame& f, std::uint16_t flags, bool image_pixel) noexcept {
  set(w_.line_sync, false);
  set(w_.frame_sync, false);
  set(w_.pixel_clock, false);
  for (int i = 0; i < f.count; ++i)
    word(f.words[i], f.bits, f.chip[i]);
  if (f.ldac) ldac();
  if (flags & RasterFlag::kLineStart) set(w_.line_sync, true);
  if (flags & RasterFlag::kFrameStart) set(w_.frame_sync, true);
  if (image_pixel) set(w_.pixel_clock, true);
}

}  // namespace spmscan
