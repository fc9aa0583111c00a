cmake_minimum_required(VERSION 3.25)
project(spmscan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time scan controller with Lapshin hysteresis compensation for SPM/STM")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SPMSCAN_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SPMSCAN_TESTS "Build the GoogleTest suite" ON)
option(SPMSCAN_BENCH "Build the benchmarks (bench/run.sh)" OFF)
option(SPMSCAN_FUZZ "Build the libFuzzer targets of fuzz/ (clang; fuzz/run.sh sets it)" OFF)

# No FMA contraction: block and single-sample paths must round identically on every target.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(SPMSCAN_WERROR)
  add_compile_options(-Werror)
endif()
# Fuzz builds (fuzz/run.sh, clang): every library with ASan + UBSan and libFuzzer's coverage
# hooks; the fuzz targets link libFuzzer's main (fuzz/CMakeLists.txt).
if(SPMSCAN_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

include(GNUInstallDirs)

add_subdirectory(lib)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(cli)
add_subdirectory(systemd)

# cmake --install: binaries, unit, default config and the API documentation.
# systemd's ConfigurationDirectory= is always under /etc, whatever the prefix.
set(SPMSCAN_CONFIG_DIR "/etc/spmscand" CACHE PATH "Where the default config is installed")
install(FILES config/spmscand.json DESTINATION ${SPMSCAN_CONFIG_DIR})
install(FILES docs/api.md docs/loop-schema.md config/api-params.schema.json
              config/loop-params.schema.json config/profile.schema.json
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(SPMSCAN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SPMSCAN_BENCH)
  add_subdirectory(bench)
endif()

if(SPMSCAN_FUZZ)
  add_subdirectory(fuzz)
endif()
