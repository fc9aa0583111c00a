// file_driver.cpp: the file driver's options and its hand-off of blocks to the I/O queue.
#include "drivers/file_driver.hpp"

namespace spmscan {

FileDriver::FileDriver() : EmulatedDac("file", {"path", "format", "queue_samples"}, false) {}

driver_options::Check FileDriver::configure_device(const nlohmann::json& options,
                                                   const driver_options::OutputOptions& shared,
                                                   double sample_rate_hz) {
  using driver_options::kRoot;
  std::string path;
  if (auto e = driver_options::read_string(options, "path", kRoot, &path)) return e;
  if (auto e = driver_options::check_file_path(std::string(kRoot) + ".path", path)) return e;
  std::string format = "csv";
  if (auto e = driver_options::read_string(options, "format", kRoot, &format)) return e;
  if (format != "csv" && format != "binary")
    return ParamError{std::string(kRoot) + ".format", format, "\"csv\" or \"binary\"", {}};
  std::size_t queue = 0;
  if (auto e = driver_options::read_queue_samples(options, shared.fifo_samples, &queue)) return e;
  // Everything is valid: only now does the driver change.
  path_ = path;
  format_ = format == "csv" ? RecordFormat::kCsv : RecordFormat::kBinary;
  sample_rate_hz_ = sample_rate_hz;
  queue_ = std::make_unique<IoQueue>(queue);
  return std::nullopt;
}

DriverCode FileDriver::open(std::string* error) {
  auto sink = open_record_file(path_, format_, {sample_rate_hz_, 0}, error);
  if (!sink) return DriverCode::kDeviceError;
  queue_->start(std::move(sink));
  return DriverCode::kOk;
}

DriverCode FileDriver::output(const OutputBlock& block, std::size_t) noexcept {
  return queue_->try_submit(block);
}

DriverCode FileDriver::close(std::string* error) {
  const DriverCode c = queue_->stop();
  if (c != DriverCode::kOk) *error = queue_->last_error();
  return c;
}

std::string FileDriver::device_error() const {
  return queue_ ? queue_->last_error() : std::string();
}

}  // namespace spmscan
