// spidev_transfer.cpp: one DAC sample as a spidev message.
#include "drivers/spidev_transfer.hpp"

namespace spmscan {

std::uint8_t spidev_mode(SpiMode m) {
  return static_cast<std::uint8_t>((m.cpol ? SPI_CPOL : 0) | (m.cpha ? SPI_CPHA : 0));
}

void build_transfers(const SampleFrame& f, const SpidevSetup& setup, SpidevMessage* m) noexcept {
  const int bytes = f.bits / 8;
  m->count = f.count;
  for (int i = 0; i < f.count; ++i) {
    std::uint8_t* tx = m->tx.data() + 4 * i;
    for (int b = 0; b < bytes; ++b)
      tx[b] = static_cast<std::uint8_t>(f.words[i] >> (8 * (bytes - 1 - b)));
    spi_ioc_transfer& x = m->xfer[i];
    x = spi_ioc_transfer{};
    x.tx_buf = reinterpret_cast<std::uintptr_t>(tx);
    x.len = static_cast<std::uint32_t>(bytes);
    x.speed_hz = setup.speed_hz;
    x.delay_usecs = setup.word_delay_us;
    x.bits_per_word = 8;
    x.cs_change = i + 1 < f.count ? 1 : 0;
  }
}

}  // namespace spmscan
