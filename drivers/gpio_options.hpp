// gpio_options.hpp: reading a bit-banged DAC's GPIO options — the back end, the chip, which
// line is which signal (each line once) and the interlock — into GpioLineConfig + SpiWiring.
#pragma once

#include <nlohmann/json.hpp>

#include "drivers/driver_options.hpp"
#include "drivers/gpio_lines.hpp"
#include "drivers/gpio_spi.hpp"

namespace spmscan {

/// Which GpioLines a driver opens.
enum class GpioBackend : std::uint8_t { kLibgpiod, kRecording };

/// The GPIO options of one driver.
struct GpioOptions {
  GpioBackend backend = GpioBackend::kLibgpiod;
  GpioLineConfig lines;  ///< chip, output offsets in SpiWiring's index order, interlock
  SpiWiring wiring;      ///< indices into lines.offsets
  int chips = 1;         ///< chip selects wired (lines.cs)
};

/// The highest line offset accepted (libgpiod checks the chip's own count at configure).
inline constexpr unsigned kMaxGpioOffset = 65535;

/// Reads "backend" ("libgpiod" (default) or "recording"), "chip" (default "gpiochip0"),
/// "lines" {"sclk", "sdi", "cs" (an offset, or a list of one per chip), "ldac", "line_sync",
/// "frame_sync", "pixel_clock", "interlock"} (sclk, sdi, cs required; each offset in
/// [0, kMaxGpioOffset] and used once), "interlock_active" ("low" (default) or "high") and
/// "recording" {"interlock_at_sample": N} (recording back end only: the interlock trips at the
/// Nth sample output). The CS lines get SpiWiring indices in order; the sync outputs and LDAC
/// after them.
driver_options::Check read_gpio_options(const nlohmann::json& options, SpiMode mode,
                                        GpioOptions* out);

}  // namespace spmscan
