# spmscan_drivers: the DAC drivers behind one interface, and the registry that picks them by name.
file(GLOB SPMSCAN_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(spmscan_drivers STATIC ${SPMSCAN_DRIVER_SOURCES})
target_include_directories(spmscan_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spmscan_drivers PUBLIC spmscan_sim spmscan_scan spmscan_rt
                      nlohmann_json::nlohmann_json Threads::Threads)
# The Modbus driver (modbus_*.cpp): libmodbus, TCP and RTU.
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET GLOBAL libmodbus)
target_link_libraries(spmscan_drivers PRIVATE PkgConfig::MODBUS)
# gpio_dac: libgpiod v1 for the GPIO lines of bit-banged serial DACs.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
target_link_libraries(spmscan_drivers PUBLIC PkgConfig::GPIOD)
