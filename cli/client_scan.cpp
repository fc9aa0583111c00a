// client_scan.cpp: `spmscan scan …` and `spmscan move` — starting, pausing and shaping a scan.
#include <memory>

#include "client_command.hpp"
#include "client_params.hpp"
#include "client_wait.hpp"
#include "commands.hpp"
#include "loop_args.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

// scan.frame.set: every member may be given alone (a partial update).
std::vector<ParamFlag> frame_table() {
  return {
      {"--centre-x-nm", "/centre_x_nm", ParamKind::kNumber, "window centre, X (nm)"},
      {"--centre-y-nm", "/centre_y_nm", ParamKind::kNumber, "window centre, Y (nm)"},
      {"--size-x-nm", "/size_x_nm", ParamKind::kNumber, "window size along the fast axis (nm)"},
      {"--size-y-nm", "/size_y_nm", ParamKind::kNumber, "window size along the slow axis (nm)"},
      {"--angle-deg", "/angle_deg", ParamKind::kNumber, "window rotation about z (degrees)"},
      {"--pixels-per-line", "/pixels_per_line", ParamKind::kInteger, "image pixels per line"},
      {"--lines", "/lines", ParamKind::kInteger, "image lines per frame"},
      {"--line-rate-hz", "/line_rate_hz", ParamKind::kNumber,
       "fast-axis cycles per second (clears --tip-speed-nm-s)"},
      {"--tip-speed-nm-s", "/tip_speed_nm_s", ParamKind::kNumber,
       "forward tip speed, nm/s (clears --line-rate-hz)"},
      {"--backward-speed-ratio", "/backward_speed_ratio", ParamKind::kNumber,
       "backward speed / forward speed"},
      {"--overscan", "/overscan", ParamKind::kNumber,
       "stroke beyond each end of a line, a fraction of its length"},
  };
}

// scan.mode.set: the mode is the positional argument; these are the modes' options.
std::vector<ParamFlag> mode_table() {
  return {
      {"--idle-speed-ratio", "/idle_speed_ratio", ParamKind::kNumber,
       "raster_idle: retrace speed / forward speed"},
      {"--spiral-linear-speed", "/spiral_constant_linear_speed", ParamKind::kOnOff,
       "spiral: constant linear (on) or angular (off) speed"},
      {"--spiral-turns", "/spiral_turns", ParamKind::kInteger, "spiral: turns centre to edge"},
      {"--cycloid-radius", "/cycloid_radius", ParamKind::kNumber,
       "cycloid: circle radius, frame units (0 … 1]"},
  };
}

// move.to: the target is positional; these shape the move.
std::vector<ParamFlag> move_table() {
  return {
      {"--speed,--speed-nm-s", "/speed_nm_s", ParamKind::kNumber, "tip speed of the move (nm/s)"},
      {"--approach-deg", "/approach_deg", ParamKind::kNumber,
       "direction the target is approached from (degrees)"},
      {"--approach-nm", "/approach_nm", ParamKind::kNumber,
       "length of the straight final approach (nm)"},
      {"--settle-s", "/settle_s", ParamKind::kNumber, "time to hold at the target (s)"},
  };
}

void add_scan_start(CLI::App& scan, ClientRun& run) {
  struct Start {
    bool wait = false;
    WaitOptions w;
  };
  auto s = std::make_shared<Start>();
  CLI::App* cmd =
      add_client_command(scan, "start", "start scanning (compulsory correction, approach, frames)",
                         run, [s](ClientSession& session) {
                           if (!s->wait) return call_and_print(session, "scan.start");
                           Connection& c = session.connection();
                           c.call("scan.start");
                           session.run().exit_code = wait_for_frames(c, session.options(), s->w);
                         });
  cmd->add_flag("--wait", s->wait,
                "follow the scan until --frames frames complete, with a progress bar on stderr, "
                "then print a summary");
  cmd->add_option("--frames", s->w.frames, "with --wait: frames to wait for")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rate-hz", s->w.rate_hz, "with --wait: status updates per second")
      ->check(CLI::Range(0.1, 50.0))
      ->capture_default_str();
}

void add_scan_frame(CLI::App& scan, ClientRun& run) {
  CLI::App* frame =
      add_call_command(scan, "frame", "the frame: window and line timing (`frame` alone: get)", run,
                       "scan.frame.get");
  add_call_command(*frame, "get", "the frame in use", run, "scan.frame.get");
  auto flags = std::make_shared<ParamFlags>(frame_table());
  CLI::App* set = add_call_command(*frame, "set", "change the given members of the frame", run,
                                   "scan.frame.set", [flags] {
                                     json p = flags->params();
                                     require_some(p, "scan frame set", flags->flag_list());
                                     return p;
                                   });
  flags->add_to(*set, "Frame");
}

void add_scan_mode(CLI::App& scan, ClientRun& run) {
  struct Mode {
    std::string name;
    ParamFlags flags{mode_table()};
  };
  auto m = std::make_shared<Mode>();
  CLI::App* cmd =
      add_client_command(scan, "mode", "the scan mode and its options (without MODE: get)", run,
                         [m](ClientSession& s) {
                           json p = m->flags.params();
                           if (m->name.empty()) {
                             if (!p.empty())
                               throw UsageError("scan mode: the mode options need a MODE");
                             return call_and_print(s, "scan.mode.get");
                           }
                           p["mode"] = m->name;
                           call_and_print(s, "scan.mode.set", p);
                         });
  cmd->add_option("MODE", m->name, "the scan mode to set")
      ->check(CLI::IsMember({"raster", "raster_idle", "circle", "spiral", "cycloid"}));
  m->flags.add_to(*cmd, "Mode options");
}

void add_move(CLI::App& app, ClientRun& run) {
  struct Move {
    double x_nm = 0, y_nm = 0;
    ParamFlags flags{move_table()};
  };
  auto m = std::make_shared<Move>();
  CLI::App* cmd = add_call_command(app, "move", "move the tip to a point (scanning stopped)", run,
                                   "move.to", [m] {
                                     json p = m->flags.params();
                                     p["x_nm"] = m->x_nm;
                                     p["y_nm"] = m->y_nm;
                                     return p;
                                   });
  cmd->add_option("X_NM", m->x_nm, "target X (nm)")->required();
  cmd->add_option("Y_NM", m->y_nm, "target Y (nm)")->required();
  m->flags.add_to(*cmd, "Move");
}

}  // namespace

void add_scan_commands(CLI::App& app, ClientRun& run) {
  CLI::App* scan = app.add_subcommand("scan", "start, stop, pause and shape the scan (spmscand)");
  scan->require_subcommand(1);
  add_scan_start(*scan, run);
  add_call_command(*scan, "stop", "stop scanning and park", run, "scan.stop");
  add_call_command(*scan, "pause", "hold at the present point, history kept", run, "scan.pause");
  add_call_command(*scan, "resume", "continue a paused scan", run, "scan.resume");
  add_scan_frame(*scan, run);
  add_scan_mode(*scan, run);
  add_move(app, run);
}

}  // namespace spmscan::cli
