// main.cpp: the `spmscan` command tree, its help, and the exit codes (0 ok, 1 failure, 2 usage).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "commands.hpp"
#include "loop_args.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr std::size_t kHelpColumn = 30;
constexpr int kRpcInvalidParams = -32602;

constexpr const char* kTopFooter =
    R"(Exit codes: 0 success; 1 failure (e.g. an output file cannot be written); 2 invalid input,
with one line on stderr naming the field, its value and the allowed range, e.g.
  spmscan: invalid loop parameter /m = 2: allowed an odd integer 1 … 99)";

constexpr const char* kClientFooter =
    R"(Client commands (info, status, scan, move, model, drift, limits, state, fault, estop, call)
talk to spmscand over its socket (--socket PATH, else $SPMSCAN_SOCKET, else
$RUNTIME_DIRECTORY/spmscand.sock, else /run/spmscand/spmscand.sock) and print aligned
key/value lines, or the raw result with --json. An error reply prints
  error -32602: /size_x_nm = -5: allowed a number > 0 nm
on stderr and exits 2 for invalid params (-32602), 1 for any other error or a failed
connection; `scan start --wait` ended by Ctrl-C exits 130.

Examples:
  spmscan status --watch
  spmscan scan frame set --size-x-nm 500 --angle-deg 30
  spmscan scan start --wait --frames 2
  spmscan model fit --axis x --csv loop.csv --apply
  spmscan call scan.mode.set '{"mode": "spiral", "spiral_turns": 16}')";

constexpr const char* kLoopFooter =
    R"(The loop (2020:13):  x(α) = â·cos^m(α + Δα1) + b̂x·sin^n(α + Δα2) + x0
                     y(α) = by·sin(α + Δα3) + y0
with â, b̂x corrected (2020:23) so that the split points stay at (±a, 0) and the saturation
points at (±bx, ±by). Tilt (2020:14, 29, 30), the Bat and Astro forms (2020:26) and composite
loops (2020:27) are keys of the loop parameter object (docs/loop-schema.md). The 2020 paper's
families (piecewise-linear, hybrid, double and triple loops) are chosen by name:
--family NAME with --param KEY=VALUE, or a --params file {"family": NAME, …};
`spmscan loop families` lists them.

Loop parameters come from --params FILE ('-' reads stdin) and from the flags, which override
the file's values; unset keys take their defaults. Angles are in radians except
--phase-tilt-deg. The flags may be given before or after the subcommand name. `fit` takes
none of them: it finds the parameters of a loop from measured points.

Examples:
  spmscan loop sample --m 3 --n 3 --count 100 > loop.csv
  spmscan loop sample --branch descending --step-rad 0.01 --format json
  spmscan loop props --a 32.6 --bx 300 --by 955 --m 3 --n 1
  spmscan loop props --family sum --param parts/1/n=1
  spmscan loop families --json
  echo '{"a": 0.1, "n": 2}' | spmscan loop props --params - --m 5
  spmscan loop plot --params leaf.json --params classical.json --out loops.svg
  spmscan loop plot --phase-tilt-deg 20 --out tilted.png --title "Tilted classical loop"
  spmscan loop fit data.csv --t-col 2 --t-from 3.356 --y-scale 1000 --params-out loop.json
  spmscan loop compensate --params loop.json trajectory.txt --start lower > drive.csv)";

// CLI11 messages are one line already; a stray newline would break the one-line promise.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ')
    s.pop_back();
  return s;
}

int usage_error(const std::string& message) {
  std::cerr << "spmscan: " << one_line(message) << "\n";
  return kExitUsage;
}

// The help of `a` and of every command below it, each under its full name.
std::string help_tree(const CLI::App& a, const std::string& prev) {
  std::string s = a.help(prev);
  const std::string name = prev.empty() ? a.get_name() : prev + " " + a.get_name();
  for (const CLI::App* sub : a.get_subcommands([](const CLI::App*) { return true; })) {
    s += "\n" + std::string(78, '-') + "\n" + help_tree(*sub, name);
  }
  return s;
}

// The help of the command asked about: `spmscan --help` and `spmscan loop --help` explain every
// option below them; a subcommand's own help adds the loop-parameter options it falls through to
// (fit takes none).
std::string help_for(const CLI::App& app, const CLI::App& loop) {
  const CLI::App* at = &app;
  std::string prev;
  while (!at->get_subcommands().empty()) {
    prev = prev.empty() ? at->get_name() : prev + " " + at->get_name();
    at = at->get_subcommands().front();
  }
  if (at == &app || at == &loop) return help_tree(*at, prev);
  if (!at->get_fallthrough()) return at->help(prev);
  const auto shared =
      loop.get_options([](const CLI::Option* o) { return o->get_name() != "--help"; });
  CLI::Formatter f;
  f.column_width(kHelpColumn);
  return at->help(prev) + "\n" +
         f.make_group("Loop parameters (options of `spmscan loop`)", false, shared) + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{spmscan::cli::wrapped(
                   "spmscan — scan controller tools for scanning tunnelling microscopes, built "
                   "on R. V. Lapshin's parametric hysteresis-loop model (Rev. Sci. Instrum. 66, "
                   "4718 (1995), and the improved model of 2020).",
                   96),
               "spmscan"};
  app.require_subcommand(1);
  app.get_formatter()->column_width(kHelpColumn);
  app.footer(kTopFooter);

  CLI::App* loop =
      app.add_subcommand("loop", "sample, describe, plot, fit and compensate a hysteresis loop");
  loop->require_subcommand(1);
  spmscan::cli::LoopArgs args;
  args.add_to(*loop);
  spmscan::cli::add_loop_sample(*loop, args);
  spmscan::cli::add_loop_props(*loop, args);
  spmscan::cli::add_loop_plot(*loop, args);
  spmscan::cli::add_loop_fit(*loop, args);
  spmscan::cli::add_loop_compensate(*loop, args);
  spmscan::cli::add_loop_predict(*loop, args);
  spmscan::cli::add_loop_families(*loop);
  loop->footer(kLoopFooter);  // set after the subcommands, which would inherit it

  // The client commands inherit the client footer; the top help shows both.
  app.footer(kClientFooter);
  spmscan::cli::ClientRun client;
  spmscan::cli::add_client_commands(app, client);
  app.footer(std::string(kTopFooter) + "\n\n" + kClientFooter);

  try {
    app.parse(argc, argv);  // the chosen subcommand's callback runs here
  } catch (const CLI::CallForHelp&) {
    std::cout << help_for(app, *loop);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage_error(std::string(e.what()) + " (see spmscan --help)");
  } catch (const spmscan::cli::UsageError& e) {
    return usage_error(e.what());
  } catch (const spmscan::cli::RpcCallError& e) {
    // The daemon's own message, which names the field by its JSON path; invalid params are
    // the caller's input, like a usage error.
    std::cerr << "error " << e.code() << ": " << one_line(e.message()) << "\n";
    return e.code() == kRpcInvalidParams ? kExitUsage : kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "spmscan: " << one_line(e.what()) << "\n";
    return kExitFailure;
  }
  return client.exit_code;
}
