// spidev_transfer.hpp: the spi_ioc_transfer array of one DAC sample on /dev/spidevB.C — one
// transfer per word, the chip deselected between words (cs_change) — built without a device.
#pragma once

#include <linux/spi/spidev.h>

#include <array>
#include <cstdint>

#include "drivers/dac_frame.hpp"

namespace spmscan {

/// The bus settings every transfer carries.
struct SpidevSetup {
  std::uint32_t speed_hz = 10000000;  ///< SCLK
  std::uint16_t word_delay_us = 0;    ///< delay_usecs after each word, before CS rises
};

/// The SPI mode byte of SPI_IOC_WR_MODE for a CPOL/CPHA pair (SPI_MODE_0 … 3).
std::uint8_t spidev_mode(SpiMode m);

/// One sample's message: the words' bytes (MSB first) and a transfer per word.
struct SpidevMessage {
  std::array<std::uint8_t, kMaxSampleWords * 4> tx{};
  std::array<spi_ioc_transfer, kMaxSampleWords> xfer{};
  int count = 0;  ///< transfers used: SPI_IOC_MESSAGE(count)
};

/// Fills *m for frame f: transfer i sends word i as bits/8 bytes MSB first at setup's speed,
/// 8 bits per word, delay_usecs = word_delay_us, cs_change = 1 on every transfer but the last
/// (so SYNC rises after each word, as the DAC latches a word at its SYNC rising edge; the last
/// deselects at the message's end). The pointers point into *m: do not copy it after.
void build_transfers(const SampleFrame& f, const SpidevSetup& setup, SpidevMessage* m) noexcept;

}  // namespace spmscan
