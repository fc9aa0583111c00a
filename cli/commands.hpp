// commands.hpp: registration of the `spmscan loop` and client subcommands on the CLI11 tree.
#pragma once

#include <CLI/CLI.hpp>

#include "client_command.hpp"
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
/// `spmscan loop predict`: the forward model's displacement for a recorded drive, as CSV.
void add_loop_predict(CLI::App& loop, const LoopArgs& args);
/// `spmscan loop families`: the family registry as a Markdown table, JSON or JSON Schema.
void add_loop_families(CLI::App& loop);

/// The client subcommands of spmscand (info, status, scan, move, model, drift, limits, state,
/// fault, estop, call); each leaves its exit status in `run`.
void add_client_commands(CLI::App& app, ClientRun& run);
/// `spmscan scan …` and `spmscan move`.
void add_scan_commands(CLI::App& app, ClientRun& run);
/// `spmscan model …`.
void add_model_commands(CLI::App& app, ClientRun& run);
/// `spmscan calibrate PROFILE`: a calibration run followed with a progress bar.
void add_calibrate_command(CLI::App& app, ClientRun& run);
/// `spmscan drift …` and `spmscan limits …`.
void add_settings_commands(CLI::App& app, ClientRun& run);

}  // namespace spmscan::cli
