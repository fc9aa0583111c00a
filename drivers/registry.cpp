// registry.cpp: the drivers by name.
#include "drivers/driver.hpp"
#include "drivers/file_driver.hpp"
#include "drivers/modbus_driver.hpp"
#include "drivers/null_driver.hpp"
#include "drivers/sim_driver.hpp"

namespace spmscan {

std::unique_ptr<Driver> make_driver(const std::string& name) {
  if (name == "file") return std::make_unique<FileDriver>();
  if (name == "modbus") return std::make_unique<ModbusDriver>();
  if (name == "null") return std::make_unique<NullDriver>();
  if (name == "sim") return std::make_unique<SimDriver>();
  return nullptr;
}

std::string driver_names() {
  return "file, modbus, null, sim";
}

}  // namespace spmscan
