// gpio_dac_sink.cpp: the gpio_dac driver's I/O thread: pace, encode, bit-bang, poll the interlock.
#include "drivers/gpio_dac_sink.hpp"

#include "scan/raster.hpp"

namespace spmscan {

GpioDacSink::GpioDacSink(GpioLines* lines, const SpiWiring& wiring, const FrameConfig& frame,
                         double rate_hz, bool pace, std::atomic<std::uint64_t>* fault)
    : lines_(lines),
      spi_(lines, wiring, frame.mode),
      frame_(frame),
      pacer_(rate_hz, pace),
      fault_(fault) {}

bool GpioDacSink::write(std::span<const Record> records) {
  for (const Record& r : records) {
    pacer_.wait_for(r.sample);
    encode_sample(frame_, {r.x_V, r.y_V, r.z_V}, &buffer_);
    spi_.sample(buffer_, r.flags, r.pixel != kNoPixel);
    const bool tripped = lines_->interlock_tripped();
    if (tripped && !tripped_) fault_->store(r.sample + 1, std::memory_order_release);
    tripped_ = tripped;
  }
  return true;
}

void write_start_outputs(GpioSpi* spi, const FrameConfig& frame,
                         const std::array<double, kChannels>& volts) {
  SampleFrame f;
  encode_sample(frame, volts, &f);
  spi->idle();
  spi->sample(f, 0, false);
  if (frame.type != DacType::kAd5791) return;
  for (int chip = 0; chip < kChannels; ++chip)
    spi->word(kAd5791ControlWord, dac_spec(frame.type).frame_bits, chip);
}

}  // namespace spmscan
