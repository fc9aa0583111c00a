// file_driver.hpp: the "file" driver — every output sample to a CSV or binary record file.
#pragma once

#include <memory>
#include <string>

#include "drivers/emulated_dac.hpp"
#include "drivers/io_queue.hpp"
#include "drivers/record_sink.hpp"

namespace spmscan {

/// Writes each sample as a Record through an IoQueue (the RT side only copies into the ring),
/// paced by the emulated FIFO like the null driver. Options besides the shared ones:
/// "path" (required; its directory must exist), "format" "csv" (default) or "binary",
/// "queue_samples" (records the I/O queue holds, ≥ fifo_samples; default 65536). The file is
/// created (truncated) at activate() and complete after deactivate(); a write failure latches
/// kDeviceError.
class FileDriver final : public EmulatedDac {
 public:
  FileDriver();  ///< unconfigured

 private:
  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;

  std::string path_;
  RecordFormat format_ = RecordFormat::kCsv;
  double sample_rate_hz_ = 0.0;
  std::unique_ptr<IoQueue> queue_;
};

}  // namespace spmscan
