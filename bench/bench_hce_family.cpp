// bench_hce_family.cpp: the HCE by branch table (backlash with gain) against the closed form.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_report.hpp"
#include "family/family.hpp"
#include "hce/axis.hpp"

namespace {

constexpr int kBlock = 4096;

// The closed form's loop of bench_hce.cpp, and a backlash with gain (2020:47) of the same range.
const spmscan::LoopParams kLoop{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};

std::shared_ptr<const spmscan::FamilyCurve> backlash() {
  const spmscan::FamilySpec s{
      "backlash_gain",
      {{"a", 32.6}, {"bx", 300}, {"by", 955}, {"beta_deg", 80}, {"gamma_deg", 20}},
      {}};
  return spmscan::make_family(s).value();
}

// One triangle line pair, up then down, in s and in y of a loop of range [−by, by].
struct Targets {
  std::vector<double> s, dir, y;
  explicit Targets(double by) : s(kBlock), dir(kBlock), y(kBlock) {
    for (int i = 0; i < kBlock; ++i) {
      const double u = 2.0 * i / kBlock;
      s[i] = u < 1.0 ? -0.95 + 1.9 * u : 0.95 - 1.9 * (u - 1.0);
      dir[i] = u < 1.0 ? 1.0 : -1.0;
      y[i] = by * s[i];
    }
  }
};

void inverse_block(benchmark::State& state, const spmscan::HceInverse& inv) {
  const Targets t(inv.by());
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    inv.drive_unit_block(t.s, t.dir, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}

void axis_block(benchmark::State& state, spmscan::HceAxis axis) {
  const Targets t(0.5 * (axis.y_max() - axis.y_min()));
  axis.reset(-1.0);
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    axis.drive_block(t.y, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["items"] = kBlock;
}

void BM_ClosedInverseBlock(benchmark::State& state) {
  inverse_block(state, spmscan::HceInverse::make(spmscan::Loop::make(kLoop).value()).value());
}
BENCHMARK(BM_ClosedInverseBlock);

void BM_TableInverseBlock(benchmark::State& state) {
  inverse_block(state, spmscan::HceAxis::make(*backlash()).value().inverse());
}
BENCHMARK(BM_TableInverseBlock);

void BM_ClosedAxisBlock(benchmark::State& state) {
  axis_block(state, spmscan::HceAxis::make(spmscan::Loop::make(kLoop).value()).value());
}
BENCHMARK(BM_ClosedAxisBlock);

void BM_TableAxisBlock(benchmark::State& state) {
  axis_block(state, spmscan::HceAxis::make(*backlash()).value());
}
BENCHMARK(BM_TableAxisBlock);

// Configure time: building the HCE of one axis (the table traces and checks both branches).
void BM_ClosedMake(benchmark::State& state) {
  const spmscan::Loop loop = spmscan::Loop::make(kLoop).value();
  for (auto _ : state)
    benchmark::DoNotOptimize(spmscan::HceAxis::make(loop).ok());
}
BENCHMARK(BM_ClosedMake);

void BM_TableMake(benchmark::State& state) {
  const auto c = backlash();
  for (auto _ : state)
    benchmark::DoNotOptimize(spmscan::HceAxis::make(*c).ok());
}
BENCHMARK(BM_TableMake);

}  // namespace

int main(int argc, char** argv) {
  return spmscan::bench::run_and_report(
      argc, argv,
      {{"hce_table_inverse_block", "BM_TableInverseBlock", "BM_ClosedInverseBlock", "ns/sample"},
       {"hce_table_axis_block", "BM_TableAxisBlock", "BM_ClosedAxisBlock", "ns/sample"},
       {"hce_table_make", "BM_TableMake", "BM_ClosedMake", "ns/axis"}});
}
