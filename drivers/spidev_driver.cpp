// spidev_driver.cpp: the spidev driver — options, the device, and the I/O thread's messages.
#include "drivers/spidev_driver.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "drivers/dac_frame_options.hpp"
#include "drivers/dac_frame_pacer.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

using driver_options::Check;
using driver_options::kRoot;

std::string no_device(const std::string& device, int err) {
  return "cannot open SPI device " + device + ": " + std::strerror(err) +
         " (no SPI controller with that bus and chip select on this machine)";
}

// The I/O thread's end: each record one message.
class SpidevSink final : public RecordSink {
 public:
  SpidevSink(int fd, const FrameConfig& f, const SpidevSetup& s, double rate_hz, bool pace)
      : fd_(fd), frame_(f), setup_(s), pacer_(rate_hz, pace) {}
  bool write(std::span<const Record> records) override {
    for (const Record& r : records) {
      pacer_.wait_for(r.sample);
      if (!send(frame_, setup_, fd_, {r.x_V, r.y_V, r.z_V}, &error_)) return false;
    }
    return true;
  }
  bool close() override { return true; }
  std::string error() const override { return error_; }

  static bool send(const FrameConfig& f, const SpidevSetup& s, int fd,
                   const std::array<double, kChannels>& v, std::string* error) {
    SampleFrame frame;
    encode_sample(f, v, &frame);
    SpidevMessage m;
    build_transfers(frame, s, &m);
    if (ioctl(fd, SPI_IOC_MESSAGE(m.count), m.xfer.data()) >= 0) return true;
    *error = std::string("spidev: SPI_IOC_MESSAGE failed: ") + std::strerror(errno);
    return false;
  }

 private:
  int fd_;
  FrameConfig frame_;
  SpidevSetup setup_;
  FramePacer pacer_;
  std::string error_;
};

Check read_device(const nlohmann::json& options, std::string* device) {
  const std::string field = std::string(kRoot) + ".device";
  if (!options.contains("device"))
    return ParamError{field, "absent", "a spidev device such as \"/dev/spidev0.0\"", "required"};
  if (auto e = driver_options::read_string(options, "device", kRoot, device)) return e;
  struct stat st {};
  if (::stat(device->c_str(), &st) != 0)
    return ParamError{field, "\"" + *device + "\"", "an existing /dev/spidevB.C",
                      no_device(*device, errno)};
  if (!S_ISCHR(st.st_mode))
    return ParamError{field, "\"" + *device + "\"", "an existing /dev/spidevB.C",
                      "not a character device"};
  return std::nullopt;
}

}  // namespace

SpidevDriver::SpidevDriver()
    : EmulatedDac("spidev", {"device", "speed_hz", "word_delay_us", "dac", "queue_samples", "pace"},
                  false) {}

driver_options::Check SpidevDriver::configure_device(const nlohmann::json& options,
                                                     const driver_options::OutputOptions& shared,
                                                     double sample_rate_hz) {
  FrameConfig frame;
  if (auto e = read_dac_frame(options, shared, false, &frame)) return e;
  if (frame.type == DacType::kAd5791)
    return ParamError{std::string(kRoot) + ".dac.type", "\"ad5791\"", "ad5686 or dac8568",
                      "one AD5791 per axis needs three chip selects; a spidev device has one"};
  double speed = setup_.speed_hz, delay = 0;
  if (auto e = driver_options::read_number(options, "speed_hz", kRoot, 1e3, 1e8, &speed)) return e;
  if (auto e = driver_options::read_number(options, "word_delay_us", kRoot, 0, 65535, &delay))
    return e;
  double rate = kSpidevDefaultRateHz;
  if (options.contains("max_update_rate_hz")) rate = shared.max_update_rate_hz;
  if (auto e = driver_options::check_rate("max_update_rate_hz", rate, sample_rate_hz,
                                          "spidev declares " + check::num(kSpidevDefaultRateHz) +
                                              " samples/s unless measured and set"))
    return e;
  bool pace = true;
  if (auto e = driver_options::read_bool(options, "pace", kRoot, &pace)) return e;
  std::size_t queue = 0;
  if (auto e = driver_options::read_queue_samples(options, shared.fifo_samples, &queue)) return e;
  std::string device;
  if (auto e = read_device(options, &device)) return e;
  // Everything is valid: only now does the driver change.
  device_ = device;
  setup_ = {static_cast<std::uint32_t>(speed), static_cast<std::uint16_t>(delay)};
  frame_ = frame;
  for (int c = 0; c < kChannels; ++c)
    park_V_[c] = shared.channels[c].park_V;
  sample_rate_hz_ = sample_rate_hz;
  rate_hz_ = rate;
  pace_ = pace;
  queue_ = std::make_unique<IoQueue>(queue);
  return std::nullopt;
}

DriverCode SpidevDriver::open(std::string* error) {
  fd_ = ::open(device_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    *error = "spidev: " + no_device(device_, errno);
    return DriverCode::kDeviceError;
  }
  const std::uint8_t mode = spidev_mode(frame_.mode);
  if (ioctl(fd_, SPI_IOC_WR_MODE, &mode) < 0 ||
      !SpidevSink::send(frame_, setup_, fd_, assumed_.value_or(park_V_), error)) {
    if (error->empty()) *error = std::string("spidev: SPI_IOC_WR_MODE failed: ") + strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return DriverCode::kDeviceError;
  }
  assumed_.reset();
  queue_->start(std::make_unique<SpidevSink>(fd_, frame_, setup_, sample_rate_hz_, pace_));
  return DriverCode::kOk;
}

DriverCode SpidevDriver::output(const OutputBlock& block, std::size_t) noexcept {
  return queue_->try_submit(block);
}

DriverCode SpidevDriver::close(std::string* error) {
  const DriverCode c = queue_->stop();
  if (c != DriverCode::kOk) *error = queue_->last_error();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  return c;
}

std::string SpidevDriver::device_error() const {
  return queue_ ? queue_->last_error() : std::string();
}

}  // namespace spmscan
