// gpio_dac_driver.cpp: the gpio_dac driver's options, activation and hand-off to its I/O thread.
#include "drivers/gpio_dac_driver.hpp"

#include "drivers/dac_frame_options.hpp"
#include "drivers/gpio_dac_sink.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

using driver_options::Check;
using driver_options::kRoot;

// The AD5791 has one channel: one chip (and chip select) per axis; the others take all three
// axes on one chip select.
Check check_chips(const FrameConfig& f, const GpioOptions& g) {
  const int need = f.type == DacType::kAd5791 ? kChannels : 1;
  if (g.chips == need) return std::nullopt;
  return ParamError{std::string(kRoot) + ".lines.cs", std::to_string(g.chips) + " chip select(s)",
                    std::to_string(need) + " for the " + dac_spec(f.type).name,
                    need == kChannels ? "one AD5791 per axis, each on its own chip select"
                                      : "the DAC's channels share one chip select"};
}

}  // namespace

GpioDacDriver::GpioDacDriver()
    : EmulatedDac("gpio_dac",
                  {"backend", "chip", "lines", "interlock_active", "recording", "dac",
                   "queue_samples", "pace"},
                  false) {}

driver_options::Check GpioDacDriver::configure_device(const nlohmann::json& options,
                                                      const driver_options::OutputOptions& shared,
                                                      double sample_rate_hz) {
  // The SPI mode first (the lines' idle levels depend on it), then the lines, then the frame.
  FrameConfig frame;
  GpioOptions gpio;
  const bool ldac = options.contains("lines") && options["lines"].is_object() &&
                    options["lines"].contains("ldac");
  if (auto e = read_dac_frame(options, shared, ldac, &frame)) return e;
  if (auto e = read_gpio_options(options, frame.mode, &gpio)) return e;
  if (auto e = check_chips(frame, gpio)) return e;
  double rate = kGpioDacDefaultRateHz;
  if (options.contains("max_update_rate_hz")) rate = shared.max_update_rate_hz;
  if (auto e = driver_options::check_rate("max_update_rate_hz", rate, sample_rate_hz,
                                          "gpio_dac sustains " + check::num(kGpioDacDefaultRateHz) +
                                              " samples/s on the recording back end"))
    return e;
  bool pace = true;
  if (auto e = driver_options::read_bool(options, "pace", kRoot, &pace)) return e;
  std::size_t queue = 0;
  if (auto e = driver_options::read_queue_samples(options, shared.fifo_samples, &queue)) return e;
  if (gpio.backend == GpioBackend::kLibgpiod) {
    std::string why;
    if (!probe_gpio_chip(gpio.lines, &why))
      return ParamError{std::string(kRoot) + ".chip", "\"" + gpio.lines.chip + "\"",
                        "a GPIO chip of this machine with the configured lines", why};
  }
  // Everything is valid: only now does the driver change.
  frame_ = frame;
  gpio_ = std::move(gpio);
  for (int c = 0; c < kChannels; ++c)
    park_V_[c] = shared.channels[c].park_V;
  sample_rate_hz_ = sample_rate_hz;
  rate_hz_ = rate;
  pace_ = pace;
  queue_ = std::make_unique<IoQueue>(queue);
  lines_.reset();
  return std::nullopt;
}

void GpioDacDriver::declare(DriverInfo* info) const {
  info->max_update_rate_hz = rate_hz_;
}

void GpioDacDriver::assume_outputs(const std::array<double, kChannels>& volts) {
  assumed_ = volts;
}

DriverCode GpioDacDriver::open(std::string* error) {
  lines_ = gpio_.backend == GpioBackend::kRecording
               ? std::make_unique<RecordingLines>(gpio_.lines, 1u << 16)
               : make_libgpiod_lines(gpio_.lines);
  if (!lines_->open(error)) {
    *error = "gpio_dac: " + *error;
    return DriverCode::kDeviceError;
  }
  GpioSpi spi(lines_.get(), gpio_.wiring, frame_.mode);
  write_start_outputs(&spi, frame_, assumed_.value_or(park_V_));
  assumed_.reset();
  fault_.store(0, std::memory_order_relaxed);
  queue_->start(std::make_unique<GpioDacSink>(lines_.get(), gpio_.wiring, frame_, sample_rate_hz_,
                                              pace_, &fault_));
  return DriverCode::kOk;
}

DriverCode GpioDacDriver::output(const OutputBlock& block, std::size_t) noexcept {
  return queue_->try_submit(block);
}

bool GpioDacDriver::poll_fault(DriverFault* fault) noexcept {
  const std::uint64_t at = fault_.exchange(0, std::memory_order_acq_rel);
  if (at == 0) return false;
  *fault = {DriverFaultKind::kInterlock, kAllChannels, at - 1};
  return true;
}

DriverCode GpioDacDriver::close(std::string* error) {
  const DriverCode c = queue_->stop();
  if (c != DriverCode::kOk) *error = queue_->last_error();
  if (lines_) lines_->close();
  return c;
}

std::string GpioDacDriver::device_error() const {
  return queue_ ? queue_->last_error() : std::string();
}

const RecordingLines* GpioDacDriver::recording() const {
  return active() ? nullptr : dynamic_cast<const RecordingLines*>(lines_.get());
}

}  // namespace spmscan
