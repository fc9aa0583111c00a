// fit_input.cpp: fuzz target of the fit input reader of `spmscan loop fit` — a measured-points
// table (CSV, ';' or whitespace) parsed by cli::parse_table, its x and y columns chosen as the
// command chooses them by default, and the points checked as every fitter checks them.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fit/data_check.hpp"
#include "loop_args.hpp"
#include "table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace spmscan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {  // UsageError is the command's answer (main prints it); anything else escapes
    const cli::Table t = cli::parse_table(text, "fuzz.csv");
    int x = t.named("x");
    if (x == 0) x = t.last_numeric(t.width() + 1);
    t.check_column(x, "--x-col");
    int y = t.named("y");
    if (y == 0 || y == x) y = t.last_numeric(x);
    if (y == 0) return 0;
    t.check_column(y, "--y-col");
    std::vector<std::size_t> rows;
    for (std::size_t r = 0; r < t.rows(); ++r)
      rows.push_back(r);
    const std::vector<double> xs = t.values(x, rows);
    const std::vector<double> ys = t.values(y, rows);
    (void)check_fit_data(xs, ys);
    for (std::size_t r = 0; r < t.rows(); ++r)
      (void)t.where(r);
  } catch (const cli::UsageError&) {
  }
  return 0;
}
