// bench_report.cpp: a Google Benchmark reporter that keeps medians and prints JSON figures.
#include "bench_report.hpp"

#include <benchmark/benchmark.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

namespace spmscan::bench {
namespace {

// Collects the per-item median time of every benchmark (the "_median" aggregate).
class MedianReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median") continue;
      const double items = r.counters.count("items") ? r.counters.at("items").value : 1.0;
      // Time per item: real time of one iteration (ns, the default unit) over its items.
      median_ns[r.run_name.str()] = r.GetAdjustedRealTime() / items;
    }
  }
  std::map<std::string, double> median_ns;
};

}  // namespace

int run_and_report(int argc, char** argv, const std::vector<Figure>& figures, int repeats) {
  std::vector<std::string> args(argv, argv + argc);
  args.push_back("--benchmark_repetitions=" + std::to_string(repeats));
  args.push_back("--benchmark_report_aggregates_only=true");
  std::vector<char*> cargs;
  for (auto& a : args)
    cargs.push_back(a.data());
  int n = static_cast<int>(cargs.size());
  benchmark::Initialize(&n, cargs.data());
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  int missing = 0;
  for (const Figure& f : figures) {
    const auto m = reporter.median_ns.find(f.measured);
    const auto b = reporter.median_ns.find(f.baseline);
    if (m == reporter.median_ns.end() || b == reporter.median_ns.end()) {
      std::cerr << "bench: no result for " << f.measured << " or " << f.baseline << "\n";
      ++missing;
      continue;
    }
    const double value = f.rate ? 1e3 / m->second : m->second;
    const double base = f.rate ? 1e3 / b->second : b->second;
    nlohmann::json j{{"name", f.name},
                     {"value", value},
                     {"unit", f.unit},
                     {"baseline", base},
                     {"baseline_name", f.baseline},
                     {"ratio", value / base},
                     {"repeats", repeats},
                     {"statistic", "median"}};
    std::cout << j.dump() << "\n";
  }
  return missing == 0 ? 0 : 1;
}

}  // namespace spmscan::bench
