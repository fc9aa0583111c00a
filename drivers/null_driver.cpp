// null_driver.cpp: the null driver has no device: every step succeeds and only the clock paces it
// (unless "inject" makes one write fail or stall).
#include "drivers/null_driver.hpp"

#include <errno.h>
#include <time.h>

namespace spmscan {

NullDriver::NullDriver() : EmulatedDac("null", {"inject"}, false) {}

driver_options::Check NullDriver::configure_device(const nlohmann::json& options,
                                                   const driver_options::OutputOptions&, double) {
  driver_options::InjectOptions inject;
  if (auto e = driver_options::read_inject(options, &inject)) return e;
  inject_ = inject;
  return std::nullopt;
}

DriverCode NullDriver::open(std::string*) {
  writes_ = 0;
  failed_.store(0, std::memory_order_relaxed);
  return DriverCode::kOk;
}

DriverCode NullDriver::output(const OutputBlock&, std::size_t) noexcept {
  ++writes_;
  if (writes_ == inject_.stall_write_at) {  // a starved RT thread: deliberately late
    const auto ns = static_cast<long long>(inject_.stall_s * 1e9);
    timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
  }
  if (writes_ == inject_.fail_write_at) {
    failed_.store(writes_, std::memory_order_relaxed);
    return DriverCode::kDeviceError;
  }
  return DriverCode::kOk;
}

DriverCode NullDriver::close(std::string*) {
  return DriverCode::kOk;
}

std::string NullDriver::device_error() const {
  const std::uint64_t n = failed_.load(std::memory_order_relaxed);
  if (n == 0) return {};
  return "null: write " + std::to_string(n) +
         " failed by injection (driver.options.inject.fail_write_at)";
}

}  // namespace spmscan
