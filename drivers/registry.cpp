// registry.cpp: the drivers by name.
#include "drivers/driver.hpp"
#include "drivers/file_driver.hpp"
#include "drivers/modbus_driver.hpp"
#include "drivers/null_driver.hpp"
#include "drivers/sim_driver.hpp"

#include "drivers/gpio_dac_driver.hpp"  // serial DACs (issue 13)
#include "drivers/spidev_driver.hpp"

namespace spmscan {

std::unique_ptr<Driver> make_driver(const std::string& name) {
  if (name == "file") return std::make_unique<FileDriver>();
  if (name == "modbus") return std::make_unique<ModbusDriver>();
  if (name == "null") return std::make_unique<NullDriver>();
  if (name == "sim") return std::make_unique<SimDriver>();
  if (name == "gpio_dac") return std::make_unique<GpioDacDriver>();
  if (name == "spidev") return std::make_unique<SpidevDriver>();
  return nullptr;
}

std::string driver_names() {
  return "file, gpio_dac, modbus, null, sim, spidev";
}

}  // namespace spmscan
