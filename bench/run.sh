#!/usr/bin/env bash
# run.sh: build the benchmarks in Release and print one JSON object per figure (medians of
# repeats, each with the baseline measured in the same run). Timings are never asserted.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh >&2
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DSPMSCAN_TESTS=OFF -DSPMSCAN_BENCH=ON >/dev/null
cmake --build build-bench -j"$(nproc)" --target bench_model bench_hce_family bench_accuracy bench_identify >&2
./build-bench/bench/bench_model --benchmark_min_time=0.05
./build-bench/bench/bench_hce_family --benchmark_min_time=0.05
./build-bench/bench/bench_accuracy ../shared/data/piezo-150V-1Hz.csv
./build-bench/bench/bench_identify ../shared/data/pnzt
cmake --build build-bench -j"$(nproc)" --target bench_predict >&2
./build-bench/bench/bench_predict ../shared/data/pnzt
# The daemon: its pipeline offline, then the running spmscand on the null driver (≈ 3 minutes).
cmake --build build-bench -j"$(nproc)" --target spmscand bench_engine bench_daemon >&2
./build-bench/bench/bench_engine --benchmark_min_time=0.05
bash bench/daemon_bench.sh build-bench
# Underruns with the default config while stress-ng loads every core: 5 × 60 s per lead (≥ 12 min).
bash bench/underrun.sh build-bench
# Load: 64 clients flooding status.get and a stalled subscriber at 100 kHz on the sim driver (≈ 1 min).
cmake --build build-bench -j"$(nproc)" --target load_client >&2
bash bench/load.sh build-bench
# Modbus: set-point rate and round trip against pymodbus on loopback, beside a bare libmodbus loop.
cmake --build build-bench -j"$(nproc)" --target bench_modbus >&2
./build-bench/bench/bench_modbus tests/drivers/modbus_server.py
# Serial DACs: the bit-banged frame rate on gpio_dac's recording back end beside the encoder alone.
cmake --build build-bench -j"$(nproc)" --target bench_gpio >&2
./build-bench/bench/bench_gpio
