// null_driver.cpp: the null driver has no device: every step succeeds and only the clock paces it.
#include "drivers/null_driver.hpp"

namespace spmscan {

NullDriver::NullDriver() : EmulatedDac("null", {}, false) {}

driver_options::Check NullDriver::configure_device(const nlohmann::json&,
                                                   const driver_options::OutputOptions&, double) {
  return std::nullopt;
}

DriverCode NullDriver::open(std::string*) {
  return DriverCode::kOk;
}

DriverCode NullDriver::output(const OutputBlock&, std::size_t) noexcept {
  return DriverCode::kOk;
}

DriverCode NullDriver::close(std::string*) {
  return DriverCode::kOk;
}

}  // namespace spmscan
