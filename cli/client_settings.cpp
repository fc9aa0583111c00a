// client_settings.cpp: `spmscan drift …` and `spmscan limits …` — the drift and output limits.
#include <memory>

#include "client_command.hpp"
#include "client_params.hpp"
#include "commands.hpp"
#include "table.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

// drift.set: a velocity and an offset per axis; a table comes from --table-csv.
std::vector<ParamFlag> drift_table() {
  return {
      {"--velocity-x-nm-s", "/velocity_nm_s/x", ParamKind::kNumber, "drift velocity, X (nm/s)"},
      {"--velocity-y-nm-s", "/velocity_nm_s/y", ParamKind::kNumber, "drift velocity, Y (nm/s)"},
      {"--offset-x-nm", "/offset_nm/x", ParamKind::kNumber,
       "drift offset, X (nm): a one-knot table at t = 0"},
      {"--offset-y-nm", "/offset_nm/y", ParamKind::kNumber, "drift offset, Y (nm)"},
  };
}

// limits.set: per channel x, y, z the output range, slew and park value; the window's slews.
std::vector<ParamFlag> limits_table() {
  std::vector<ParamFlag> t;
  for (const std::string ax : {"x", "y", "z"}) {
    t.push_back({"--" + ax + "-min-V", "/" + ax + "/min_V", ParamKind::kNumber,
                 "lowest " + ax + " drive (V)"});
    t.push_back({"--" + ax + "-max-V", "/" + ax + "/max_V", ParamKind::kNumber,
                 "highest " + ax + " drive (V)"});
    t.push_back({"--" + ax + "-slew-V-per-s", "/" + ax + "/slew_V_per_s", ParamKind::kNumber,
                 "largest " + ax + " slew (V/s)"});
    t.push_back({"--" + ax + "-park-V", "/" + ax + "/park_V", ParamKind::kNumber,
                 ax + " drive at rest (V)"});
  }
  t.push_back({"--centre-slew-nm-s", "/centre_slew_nm_s", ParamKind::kNumber,
               "window centre and drift offset slew (nm/s)"});
  t.push_back(
      {"--size-slew-nm-s", "/size_slew_nm_s", ParamKind::kNumber, "window size slew (nm/s)"});
  t.push_back({"--rotation-slew-deg-s", "/rotation_slew_deg_s", ParamKind::kNumber,
               "window rotation slew (degrees/s)"});
  return t;
}

// The drift table's knots from a file: columns headed t_s, x_nm, y_nm, else 1, 2, 3.
json drift_knots(const std::string& path) {
  const Table t = read_table(path);
  int col[3] = {t.named("t_s"), t.named("x_nm"), t.named("y_nm")};
  const char* names[3] = {"t_s", "x_nm", "y_nm"};
  std::vector<std::size_t> rows(t.rows());
  for (std::size_t r = 0; r < rows.size(); ++r)
    rows[r] = r;
  std::vector<double> values[3];
  for (int k = 0; k < 3; ++k) {
    if (col[k] == 0) col[k] = k + 1;
    t.check_column(col[k], std::string("--table-csv (") + names[k] + ")");
    values[k] = t.values(col[k], rows);
  }
  json knots = json::array();
  for (std::size_t r = 0; r < rows.size(); ++r)
    knots.push_back({{"t_s", values[0][r]}, {"x_nm", values[1][r]}, {"y_nm", values[2][r]}});
  return knots;
}

void add_drift_set(CLI::App& drift, ClientRun& run) {
  struct Set {
    std::string table_csv;
    ParamFlags flags{drift_table()};
  };
  auto s = std::make_shared<Set>();
  CLI::App* cmd = add_call_command(
      drift, "set", "change the user drift: velocity, offset or a table of offsets", run,
      "drift.set", [s] {
        json p = s->flags.params();
        if (!s->table_csv.empty()) p["table"] = drift_knots(s->table_csv);
        require_some(p, "drift set", s->flags.flag_list() + ", --table-csv");
        return p;
      });
  s->flags.add_to(*cmd);
  cmd->add_option("--table-csv", s->table_csv,
                  "offsets over time: columns t_s, x_nm, y_nm (by header, else 1, 2, 3), '-' "
                  "for stdin; instead of --offset-*")
      ->type_name("FILE")
      ->excludes("--offset-x-nm")
      ->excludes("--offset-y-nm");
}

void add_limits_set(CLI::App& limits, ClientRun& run) {
  auto flags = std::make_shared<ParamFlags>(limits_table());
  CLI::App* cmd = add_call_command(limits, "set",
                                   "narrow the output and slew limits (never beyond the "
                                   "configured ones)",
                                   run, "limits.set", [flags] {
                                     json p = flags->params();
                                     require_some(p, "limits set", flags->flag_list());
                                     return p;
                                   });
  flags->add_to(*cmd, "Limits");
}

}  // namespace

void add_settings_commands(CLI::App& app, ClientRun& run) {
  CLI::App* drift = app.add_subcommand("drift", "the user's drift compensation (spmscand)");
  drift->require_subcommand(1);
  add_call_command(*drift, "get", "the user drift in use", run, "drift.get");
  add_drift_set(*drift, run);

  CLI::App* limits = app.add_subcommand("limits", "the output and slew limits (spmscand)");
  limits->require_subcommand(1);
  add_call_command(*limits, "get", "the limits in use", run, "limits.get");
  add_limits_set(*limits, run);
}

}  // namespace spmscan::cli
