// emulated_dac.cpp: configure/activate/write/deactivate of the software drivers.
#include "drivers/emulated_dac.hpp"

#include <utility>

namespace spmscan {

EmulatedDac::EmulatedDac(std::string name, std::vector<const char*> own_keys,
                         bool has_true_position)
    : name_(std::move(name)), keys_(std::move(own_keys)), has_true_position_(has_true_position) {
  keys_.insert(keys_.end(), {"channels", "max_update_rate_hz", "fifo_samples"});
}

Result<DriverInfo> EmulatedDac::configure(const nlohmann::json& options, double sample_rate_hz) {
  if (active())
    return ParamError{"driver", name_ + " (active)", "an inactive driver", "deactivate first"};
  if (auto e = driver_options::check_object(options, driver_options::kRoot, keys_)) return *e;
  driver_options::OutputOptions shared;
  if (auto e = driver_options::read_output(options, sample_rate_hz, &shared)) return *e;
  if (auto e = configure_device(options, shared, sample_rate_hz)) return *e;
  options_ = shared;
  clock_.configure(sample_rate_hz, shared.fifo_samples);
  configured_ = true;
  DriverInfo info = driver_options::info(name_, shared, has_true_position_);
  declare(&info);
  return info;
}

DriverCode EmulatedDac::activate() {
  if (!configured_) {
    error_ = name_ + ": activate() before configure()";
    return DriverCode::kDeviceError;
  }
  if (active()) return DriverCode::kOk;
  error_.clear();
  rt_error_.store(nullptr, std::memory_order_relaxed);
  if (const DriverCode c = open(&error_); c != DriverCode::kOk) return c;
  clock_.start();
  active_.store(true, std::memory_order_release);
  return DriverCode::kOk;
}

DriverCode EmulatedDac::write(const OutputBlock& block) noexcept {
  if (!active_.load(std::memory_order_acquire)) return DriverCode::kNotActive;
  if (block.sample_rate_hz > options_.max_update_rate_hz) return DriverCode::kRateTooHigh;
  const std::size_t n = block.volts[0].size();
  if (block.volts[1].size() != n || block.volts[2].size() != n || block.target_x_nm.size() != n ||
      block.target_y_nm.size() != n || block.tags.size() != n) {
    rt_error_.store("write(): the spans of a block differ in length", std::memory_order_relaxed);
    return DriverCode::kDeviceError;
  }
  if (n == 0) return DriverCode::kOk;
  const std::int64_t t = clock_.now();
  if (!clock_.fits(n, t)) return DriverCode::kQueueFull;
  if (const DriverCode c = output(block, n); c != DriverCode::kOk) return c;
  return clock_.commit(n, t) ? DriverCode::kUnderrun : DriverCode::kOk;
}

bool EmulatedDac::true_position(double*, double*) const noexcept {
  return false;
}

DriverCode EmulatedDac::deactivate() {
  if (!active()) return DriverCode::kOk;
  active_.store(false, std::memory_order_release);
  std::string why;
  const DriverCode c = close(&why);
  if (c != DriverCode::kOk) error_ = why;
  return c;
}

std::string EmulatedDac::last_error() const {
  if (const char* rt = rt_error_.load(std::memory_order_relaxed)) return name_ + ": " + rt;
  if (!error_.empty()) return error_;
  return device_error();
}

}  // namespace spmscan
