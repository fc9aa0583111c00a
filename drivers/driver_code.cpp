// driver_code.cpp: the fixed texts of the driver result codes.
#include "drivers/driver.hpp"

namespace spmscan {

const char* driver_code_text(DriverCode c) {
  switch (c) {
    case DriverCode::kOk:
      return "ok";
    case DriverCode::kNotActive:
      return "driver not active";
    case DriverCode::kQueueFull:
      return "driver queue full";
    case DriverCode::kUnderrun:
      return "output underrun";
    case DriverCode::kDeviceError:
      return "device error";
    case DriverCode::kRateTooHigh:
      return "sample rate above the driver's maximum";
  }
  return "unknown driver code";
}

}  // namespace spmscan
