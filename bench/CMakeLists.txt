# Benchmarks (Google Benchmark): built by bench/run.sh in Release, never part of ctest.
find_package(benchmark REQUIRED)
add_executable(bench_model bench_model.cpp bench_hce.cpp bench_report.cpp)
target_link_libraries(bench_model PRIVATE spmscan_hce benchmark::benchmark nlohmann_json::nlohmann_json)

# The HCE by branch table against the closed form.
add_executable(bench_hce_family bench_hce_family.cpp bench_report.cpp)
target_link_libraries(bench_hce_family PRIVATE spmscan_hce benchmark::benchmark
                      nlohmann_json::nlohmann_json)

add_executable(bench_accuracy bench_accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE spmscan_calib spmscan_fit spmscan_sim spmscan_scan nlohmann_json::nlohmann_json)
add_executable(bench_identify bench_identify.cpp)
target_link_libraries(bench_identify PRIVATE spmscan_calib spmscan_sim nlohmann_json::nlohmann_json)

# The identified forward model predicting measured loops it was not fitted to (../shared/data/pnzt).
add_executable(bench_predict bench_predict.cpp)
target_link_libraries(bench_predict PRIVATE spmscan_fit nlohmann_json::nlohmann_json)

# The engine's pipeline offline (bench_engine) and the running daemon's figures (bench_daemon,
# driven by daemon_bench.sh).
add_executable(bench_engine bench_engine.cpp bench_report.cpp)
target_link_libraries(bench_engine PRIVATE spmscan_api benchmark::benchmark)
add_executable(bench_daemon bench_daemon.cpp)
target_include_directories(bench_daemon PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/daemon)
target_link_libraries(bench_daemon PRIVATE spmscan_scan nlohmann_json::nlohmann_json Threads::Threads)

# The load test's client side (bench/load.sh): a subscriber that never reads, loaded against
# unloaded latency, soak samples.
add_executable(load_client load_client.cpp)
target_include_directories(load_client PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(load_client PRIVATE nlohmann_json::nlohmann_json)

# The Modbus driver against pymodbus on loopback, beside a bare libmodbus loop (bench/run.sh).
add_executable(bench_modbus bench_modbus.cpp)
target_link_libraries(bench_modbus PRIVATE spmscan_drivers PkgConfig::MODBUS nlohmann_json::nlohmann_json)
# The bit-banged serial-DAC frame rate on the recording GPIO back end (issue 13).
add_executable(bench_gpio bench_gpio.cpp)
target_link_libraries(bench_gpio PRIVATE spmscan_drivers nlohmann_json::nlohmann_json)
