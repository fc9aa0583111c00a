// driver_fault.cpp: the fixed texts of the driver fault kinds.
#include "drivers/driver_fault.hpp"

#include <cstring>

namespace spmscan {
namespace {

constexpr DriverFaultKind kKinds[] = {
    DriverFaultKind::kNone,        DriverFaultKind::kLinkLost,
    DriverFaultKind::kDeviceFault, DriverFaultKind::kOverTemperature,
    DriverFaultKind::kInterlock,   DriverFaultKind::kPowerLoss};

}  // namespace

const char* driver_fault_text(DriverFaultKind k) {
  switch (k) {
    case DriverFaultKind::kNone:
      return "none";
    case DriverFaultKind::kLinkLost:
      return "link lost";
    case DriverFaultKind::kDeviceFault:
      return "device fault";
    case DriverFaultKind::kOverTemperature:
      return "over temperature";
    case DriverFaultKind::kInterlock:
      return "interlock";
    case DriverFaultKind::kPowerLoss:
      return "power loss";
  }
  return "unknown";
}

}  // namespace spmscan

namespace spmscan {

const char* driver_fault_name(DriverFaultKind k) {
  switch (k) {
    case DriverFaultKind::kNone:
      return "none";
    case DriverFaultKind::kLinkLost:
      return "link_lost";
    case DriverFaultKind::kDeviceFault:
      return "device_fault";
    case DriverFaultKind::kOverTemperature:
      return "over_temperature";
    case DriverFaultKind::kInterlock:
      return "interlock";
    case DriverFaultKind::kPowerLoss:
      return "power_loss";
  }
  return "unknown";
}

bool driver_fault_from_name(const char* name, DriverFaultKind* out) {
  for (DriverFaultKind k : kKinds) {
    if (std::strcmp(name, driver_fault_name(k)) == 0) {
      *out = k;
      return true;
    }
  }
  return false;
}

const char* driver_fault_names() {
  return "device_fault, interlock, link_lost, none, over_temperature, power_loss";
}

}  // namespace spmscan
