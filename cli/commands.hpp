// commands.hpp: registration of the `spmscan loop` subcommands on the CLI11 command tree.
#pragma once

#include <CLI/CLI.hpp>

#include "loop_args.hpp"

namespace spmscan::cli {

/// `spmscan loop sample`: points of a loop as CSV or JSON.
void add_loop_sample(CLI::App& loop, const LoopArgs& args);
/// `spmscan loop props`: the properties of a loop as one JSON object.
void add_loop_props(CLI::App& loop, const LoopArgs& args);
/// `spmscan loop plot`: a picture of one or more loops, SVG, PNG or PDF.
void add_loop_plot(CLI::App& loop, const LoopArgs& args);
/// `spmscan loop fit`: a loop identified from measured points, as one JSON object (and a plot).
void add_loop_fit(CLI::App& loop, const LoopArgs& args);
/// `spmscan loop compensate`: drive voltages for a trajectory through the HCE, as CSV.
void add_loop_compensate(CLI::App& loop, const LoopArgs& args);

}  // namespace spmscan::cli
