// gpio_dac_sink.hpp: the I/O-thread end of the gpio_dac driver — each queued sample encoded,
// bit-banged with its LDAC pulse and sync outputs at its time, the interlock polled.
#pragma once

#include <atomic>
#include <cstdint>

#include "drivers/dac_frame.hpp"
#include "drivers/dac_frame_pacer.hpp"
#include "drivers/gpio_spi.hpp"
#include "drivers/record_sink.hpp"

namespace spmscan {

/// A RecordSink (run by IoQueue's thread) that outputs every record as one DAC sample. After
/// each sample it polls the interlock: when it trips (it was not tripped at the previous poll)
/// the sample's index + 1 is stored into *fault for the RT side's poll_fault.
class GpioDacSink final : public RecordSink {
 public:
  GpioDacSink(GpioLines* lines, const SpiWiring& wiring, const FrameConfig& frame, double rate_hz,
              bool pace, std::atomic<std::uint64_t>* fault);
  bool write(std::span<const Record> records) override;
  bool close() override { return true; }  // the DAC holds its outputs
  std::string error() const override { return {}; }

 private:
  GpioLines* lines_;
  GpioSpi spi_;
  FrameConfig frame_;
  FramePacer pacer_;
  std::atomic<std::uint64_t>* fault_;
  bool tripped_ = false;
  SampleFrame buffer_{};
};

/// What activate() writes before the queue starts: the start volts as one sample (words and
/// LDAC), then for the AD5791 the control register of each chip (offset binary, output on).
void write_start_outputs(GpioSpi* spi, const FrameConfig& frame,
                         const std::array<double, kChannels>& volts);

}  // namespace spmscan
