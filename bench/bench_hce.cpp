// bench_hce.cpp: HCE block throughput against a straightforward asin / cos / pow inverse.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hce/axis.hpp"
#include "hce/inverse.hpp"

namespace {

constexpr int kBlock = 4096;

// The improved-model loop of a PZT scanner axis: 1995 Fig. 4(a) with small phase shifts.
const spmscan::LoopParams kLoop{.a = 32.6,
                                .bx = 300,
                                .by = 955,
                                .m = 3,
                                .n = 1,
                                .dalpha1_rad = 0.05,
                                .dalpha2_rad = -0.03,
                                .dalpha3_rad = 0.02};

struct Targets {
  std::vector<double> s, dir, y;
  Targets() : s(kBlock), dir(kBlock), y(kBlock) {
    for (int i = 0; i < kBlock; ++i) {  // one triangle line pair: up, then down
      const double u = 2.0 * i / kBlock;
      s[i] = u < 1.0 ? -0.95 + 1.9 * u : 0.95 - 1.9 * (u - 1.0);
      dir[i] = u < 1.0 ? 1.0 : -1.0;
      y[i] = 955.0 * s[i];
    }
  }
};

// Baseline: α from asin, then cos/sin and pow per sample — the inverse as the formula reads.
void BM_HceNaive(benchmark::State& state) {
  const Targets t;
  const auto c = spmscan::corrected_params(kLoop).value();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    for (int i = 0; i < kBlock; ++i) {
      const double psi = t.dir[i] > 0 ? std::asin(t.s[i]) : std::numbers::pi - std::asin(t.s[i]);
      const double alpha = psi - kLoop.dalpha3_rad;
      x[i] = c.a_hat * std::pow(std::cos(alpha + kLoop.dalpha1_rad), kLoop.m) +
             c.bx_hat * std::pow(std::sin(alpha + kLoop.dalpha2_rad), kLoop.n);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_HceNaive);

void BM_HceInverseBlock(benchmark::State& state) {
  const Targets t;
  const auto loop = spmscan::Loop::make(kLoop).value();
  const auto inv = spmscan::HceInverse::make(loop).value();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    inv.drive_unit_block(t.s, t.dir, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_HceInverseBlock);

void BM_HceInverseSingle(benchmark::State& state) {
  const Targets t;
  const auto loop = spmscan::Loop::make(kLoop).value();
  const auto inv = spmscan::HceInverse::make(loop).value();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    for (int i = 0; i < kBlock; ++i)
      x[i] = inv.drive_unit(t.s[i], t.dir[i]);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_HceInverseSingle);

// With the minor-loop memory: targets in, drives out, turning points followed.
void BM_HceAxisBlock(benchmark::State& state) {
  const Targets t;
  auto axis = spmscan::HceAxis::make(spmscan::Loop::make(kLoop).value()).value();
  axis.reset(-1.0);
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    axis.drive_block(t.y, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_HceAxisBlock);

}  // namespace
