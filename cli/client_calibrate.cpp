// client_calibrate.cpp: `spmscan calibrate PROFILE` — start a calibration run and follow it.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "client_params.hpp"
#include "client_print.hpp"
#include "commands.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

constexpr int kBarWidth = 40;
constexpr std::chrono::milliseconds kPoll{250};

// calibrate.run's options as flags (docs/api.md; their ranges are the daemon's).
std::vector<ParamFlag> options_table() {
  return {
      {"--hold-s", "/options/hold_s", ParamKind::kNumber, "length of each creep hold, s"},
      {"--rest-s", "/options/rest_s", ParamKind::kNumber, "rest at the lower saturation point, s"},
      {"--major-hz", "/options/major_hz", ParamKind::kNumber, "major loop frequency, Hz"},
      {"--settle-cycles", "/options/settle_cycles", ParamKind::kInteger,
       "major cycles run before the recorded ones"},
      {"--recorded-cycles", "/options/recorded_cycles", ParamKind::kInteger,
       "major cycles recorded"},
      {"--minor-turns", "/options/minor_turns", ParamKind::kInteger,
       "turning points of the decaying triangle"},
      {"--minor-decay", "/options/minor_decay", ParamKind::kNumber,
       "ratio of the triangle's successive amplitudes"},
      {"--saturation-v", "/options/saturation_V", ParamKind::kNumber,
       "saturation drive, V (default: the limits in force)"},
      {"--slew-v-per-s", "/options/slew_V_per_s", ParamKind::kNumber,
       "slew of the moves, V/s (default: the limits in force)"},
  };
}

bool over(const std::string& state) {
  return state != "running" && state != "identifying";
}

// One status line: the bar, the percent, the state, axis and stage.
std::string bar_line(const json& s) {
  const double p = std::clamp(s.value("progress", 0.0), 0.0, 1.0);
  const int full = static_cast<int>(std::lround(p * kBarWidth));
  std::ostringstream o;
  o << "[" << std::string(static_cast<std::size_t>(full), '#')
    << std::string(static_cast<std::size_t>(kBarWidth - full), '.') << "] " << std::lround(100 * p)
    << " %  " << s.value("state", "") << " " << value_text(s.value("axis", json())) << " "
    << value_text(s.value("stage", json()));
  return o.str();
}

// The result as a table: per axis ⟨δ⟩, the creep law, the minor-loop law, the predicted residual.
void print_table(const json& s, std::ostream& out) {
  out << "axis  <delta> %  creep law                  minor law  predicted %\n";
  for (const char* axis : {"x", "y"}) {
    const json& r = s["result"].value(axis, json());
    if (!r.is_object()) continue;
    const json& c = r["creep"];
    const std::string chosen = c.value("chosen", "");
    std::ostringstream law;
    const json& log = c["log"];
    law << chosen;
    if (chosen == "log") {
      law << " γ=" << value_text(log["gamma_per_decade"]) << " t0=" << value_text(log["t0_s"]);
    } else {
      law << " " << c["modes"]["tau_s"].size() << " modes";
    }
    law << " (" << value_text(c[chosen]["rms_percent"]) << " %)";
    char line[256];
    std::snprintf(line, sizeof line, "%-4s  %9.3f  %-25s  %-9s  %11.3f\n", axis,
                  r.value("mean_rel_percent", 0.0), law.str().c_str(),
                  r["minor_loop"].value("chosen", "").c_str(),
                  r.value("predicted_residual_percent", 0.0));
    out << line;
  }
  const std::string name = s.value("profile", "");
  out << "saved as profile \"" << name << "\"; select it with: spmscan model profiles select "
      << name << "\n";
}

// Polls calibrate.status until the run is over; Ctrl-C sends calibrate.cancel.
int follow(Connection& c, const ClientOptions& o) {
  c.catch_interrupts();
  const bool tty = isatty(STDERR_FILENO) == 1;
  bool cancelled = false;
  int shown = -1;
  json s;
  for (;;) {
    s = c.call("calibrate.status");
    if (c.interrupted() && !cancelled) {
      c.call("calibrate.cancel");
      cancelled = true;
    }
    if (tty) {
      std::cerr << "\r\x1b[K" << bar_line(s) << std::flush;
    } else if (const int d = static_cast<int>(10 * s.value("progress", 0.0)); d > shown) {
      shown = d;
      std::cerr << bar_line(s) << "\n";
    }
    if (over(s.value("state", ""))) break;
    std::this_thread::sleep_for(kPoll);
  }
  if (tty) std::cerr << "\n";
  const std::string state = s.value("state", "");
  if (o.json) {
    print_result(s, true, std::cout);
  } else if (state == "done") {
    print_table(s, std::cout);
  }
  if (state == "done") return 0;
  if (state == "cancelled") {
    std::cerr << "spmscan: calibration cancelled; nothing saved\n";
    return cancelled ? kExitInterrupted : 1;
  }
  std::cerr << "spmscan: calibration " << state << ": " << value_text(s.value("error", json()))
            << "\n";
  return 1;
}

}  // namespace

void add_calibrate_command(CLI::App& app, ClientRun& run) {
  struct Calibrate {
    std::string profile, axes;
    bool no_wait = false;
    ParamFlags flags{options_table()};
  };
  auto a = std::make_shared<Calibrate>();
  CLI::App* cmd = add_client_command(
      app, "calibrate",
      "identify the model from the position sensor and save it as a profile (calibrate.run)", run,
      [a](ClientSession& s) {
        json p = a->flags.params();
        p["profile"] = a->profile;
        if (!a->axes.empty()) {
          json axes = json::array();
          std::stringstream in(a->axes);
          for (std::string axis; std::getline(in, axis, ',');)
            axes.push_back(axis);
          p["axes"] = axes;
        }
        const json started = s.connection().call("calibrate.run", p);
        if (a->no_wait) {
          print_result(started, s.options().json, std::cout);
          return;
        }
        s.run().exit_code = follow(s.connection(), s.options());
      });
  cmd->add_option("PROFILE", a->profile, "the name to save the identified profile under")
      ->required();
  cmd->add_option("--axes", a->axes, "the axes to calibrate, e.g. x,y (default both)");
  cmd->add_flag("--no-wait", a->no_wait, "start the run and return (follow: calibrate.status)");
  a->flags.add_to(*cmd, "Sequence");
}

}  // namespace spmscan::cli
