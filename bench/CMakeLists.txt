# Benchmarks (Google Benchmark): built by bench/run.sh in Release, never part of ctest.
find_package(benchmark REQUIRED)
add_executable(bench_model bench_model.cpp bench_hce.cpp bench_report.cpp)
target_link_libraries(bench_model PRIVATE spmscan_hce benchmark::benchmark nlohmann_json::nlohmann_json)

add_executable(bench_accuracy bench_accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE spmscan_fit spmscan_sim spmscan_scan nlohmann_json::nlohmann_json)
