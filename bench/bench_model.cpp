// bench_model.cpp: the benchmark program — model evaluation figures and the report's main().
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench_report.hpp"
#include "model/loop.hpp"

namespace {

constexpr int kBlock = 4096;  // samples per iteration: one block of a 100 kHz stream ≈ 41 ms

std::vector<double> alphas() {
  std::vector<double> a(kBlock);
  for (int i = 0; i < kBlock; ++i)
    a[i] = -3.0 + 6.0 * i / kBlock;
  return a;
}

spmscan::Loop fig4a() {
  return spmscan::Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value();
}

// Baseline: the irreducible trigonometry of one sample, one sin and one cos.
void BM_SinCos(benchmark::State& state) {
  const auto a = alphas();
  std::vector<double> out(kBlock);
  for (auto _ : state) {
    for (int i = 0; i < kBlock; ++i)
      out[i] = std::cos(a[i]) + std::sin(a[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_SinCos);

void BM_LoopAt(benchmark::State& state) {
  const auto a = alphas();
  const auto loop = fig4a();
  std::vector<double> out(kBlock);
  for (auto _ : state) {
    for (int i = 0; i < kBlock; ++i)
      out[i] = loop.eval(a[i]).x;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_LoopAt);

void BM_LoopJet(benchmark::State& state) {
  const auto a = alphas();
  const auto loop = fig4a();
  std::vector<double> out(kBlock);
  for (auto _ : state) {
    for (int i = 0; i < kBlock; ++i)
      out[i] = loop.eval(spmscan::Jet::variable(a[i])).x.d;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["items"] = kBlock;
}
BENCHMARK(BM_LoopJet);

}  // namespace

int main(int argc, char** argv) {
  return spmscan::bench::run_and_report(
      argc, argv,
      {{"loop_eval", "BM_LoopAt", "BM_SinCos", "ns/sample"},
       {"loop_eval_with_derivatives", "BM_LoopJet", "BM_SinCos", "ns/sample"},
       {"hce_inverse_block_throughput", "BM_HceInverseBlock", "BM_HceNaive", "Msamples/s", true},
       {"hce_inverse_single_throughput", "BM_HceInverseSingle", "BM_HceNaive", "Msamples/s", true},
       {"hce_axis_block_throughput", "BM_HceAxisBlock", "BM_HceNaive", "Msamples/s", true}});
}
