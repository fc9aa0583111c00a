// bench_report.hpp: runs registered benchmarks and prints one JSON object per figure.
#pragma once

#include <string>
#include <vector>

namespace spmscan::bench {

/// One reported figure: a benchmark's median time against a baseline measured in the same run.
struct Figure {
  std::string name;      ///< the figure's name in the report
  std::string measured;  ///< the Google Benchmark name of the measured case
  std::string baseline;  ///< the Google Benchmark name of its baseline
  std::string unit;      ///< unit of value and baseline, e.g. "ns/sample" or "Msamples/s"
  bool rate = false;     ///< report 1000/(ns per item), i.e. million items per second
};

/// Runs every registered benchmark `repeats` times and prints, per figure, one line
/// {"name", "value", "unit", "baseline", "baseline_name", "ratio", "repeats"} with medians.
int run_and_report(int argc, char** argv, const std::vector<Figure>& figures, int repeats = 9);

}  // namespace spmscan::bench
