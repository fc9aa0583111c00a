// client_commands.cpp: the client command tree (info, status, resets, estop, call) and its setup.
#include <unistd.h>

#include <iostream>
#include <memory>

#include "client_command.hpp"
#include "client_print.hpp"
#include "commands.hpp"
#include "loop_args.hpp"
#include "schema/json_guard.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

// How often the watch looks for SIGINT between notifications.
constexpr std::chrono::milliseconds kPoll{250};

struct Watch {
  bool on = false;
  double rate_hz = 2;
  std::uint64_t count = 0;
};

// status --watch: subscribes, then shows each update — on a terminal the whole status
// redrawn, else (or with --json) the changed fields of each update. Ends on SIGINT/SIGTERM
// or after --count updates; closing the connection ends the subscription.
void watch_status(ClientSession& s, const Watch& w) {
  Connection& c = s.connection();
  c.catch_interrupts();
  c.call("status.subscribe", {{"rate_hz", w.rate_hz}});
  const bool redraw = !s.options().json && isatty(STDOUT_FILENO) == 1;
  json status = json::object();
  for (std::uint64_t shown = 0; w.count == 0 || shown < w.count;) {
    std::optional<json> n = c.next_notification(kPoll);
    if (c.interrupted()) break;
    if (!n || n->value("method", "") != "status.update" || !(*n)["params"].is_object()) continue;
    const json& changed = (*n)["params"];
    status.update(changed, true);
    if (s.options().json) {
      std::cout << changed.dump() << std::endl;
    } else if (redraw) {
      std::cout << "\x1b[H\x1b[2J" << aligned_lines(status) << std::flush;  // home, clear
    } else {
      std::cout << aligned_lines(changed) << "\n" << std::flush;  // a blank line between
    }
    ++shown;
  }
}

void add_status(CLI::App& app, ClientRun& run) {
  auto w = std::make_shared<Watch>();
  CLI::App* cmd =
      add_client_command(app, "status", "the engine's state, position, counters (spmscand)", run,
                         [w](ClientSession& s) {
                           if (w->on) return watch_status(s, *w);
                           call_and_print(s, "status.get");
                         });
  cmd->add_flag("--watch", w->on,
                "subscribe and show every update until Ctrl-C (with --json: one JSON object of "
                "the changed fields per line)");
  cmd->add_option("--rate-hz", w->rate_hz, "with --watch: updates per second")
      ->check(CLI::Range(0.1, 50.0))
      ->capture_default_str();
  cmd->add_option("--count", w->count, "with --watch: stop after this many updates (0: never)")
      ->capture_default_str();
}

void add_call(CLI::App& app, ClientRun& run) {
  struct Call {
    std::string method, params;
  };
  auto c = std::make_shared<Call>();
  CLI::App* cmd = add_client_command(
      app, "call", "call any method of spmscand's JSON-RPC API (docs/api.md)", run,
      [c](ClientSession& s) {
        json params;
        if (c->params == "-") {
          params = read_json_file("-", "PARAMS_JSON");
        } else if (!c->params.empty()) {
          auto parsed = schema::parse_json(c->params);
          if (!parsed) {
            throw UsageError("invalid PARAMS_JSON " + c->params + ": " + parsed.error().message);
          }
          params = std::move(parsed.value());
        }
        if (!params.is_null() && !params.is_object() && !params.is_array()) {
          throw UsageError("invalid PARAMS_JSON " + c->params +
                           ": allowed an object or an array (JSON-RPC params)");
        }
        call_and_print(s, c->method, params);
      });
  cmd->add_option("METHOD", c->method, "the method, e.g. status.get")->required();
  cmd->add_option("PARAMS_JSON", c->params,
                  "its params as JSON, e.g. '{\"rate_hz\": 5}'; '-' reads stdin");
}

}  // namespace

void add_client_commands(CLI::App& app, ClientRun& run) {
  add_call_command(app, "info", "spmscand's version, driver, uptime (server.info)", run,
                   "server.info");
  add_status(app, run);
  add_scan_commands(app, run);
  add_model_commands(app, run);
  add_settings_commands(app, run);
  add_calibrate_command(app, run);

  CLI::App* state = app.add_subcommand("state", "the engine's state (spmscand)");
  state->require_subcommand(1);
  add_call_command(*state, "reset",
                   "every tunable back to the config's defaults (forgets what the API set)", run,
                   "state.reset");
  CLI::App* fault = app.add_subcommand("fault", "a latched fault (spmscand)");
  fault->require_subcommand(1);
  add_call_command(*fault, "reset", "clear a latched fault once its cause is gone", run,
                   "fault.reset");
  add_call_command(app, "estop", "emergency stop: latch a fault and ramp to park at once", run,
                   "emergency_stop");
  add_call(app, run);
}

}  // namespace spmscan::cli
