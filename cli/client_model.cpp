// client_model.cpp: `spmscan model …` — the hysteresis model in use, its profiles and fits.
#include <memory>

#include "client_command.hpp"
#include "client_params.hpp"
#include "commands.hpp"
#include "loop_args.hpp"
#include "table.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

// model.set members given as plain flags; the loops come from files (--x-file, --y-file).
std::vector<ParamFlag> model_table() {
  return {
      {"--hce", "/hce_enabled", ParamKind::kOnOff,
       "hysteresis compensation on, or off (linear drive)"},
      {"--minor-split-exponent", "/minor_split_exponent", ParamKind::kNumber,
       "minor-loop split exponent of the HCE"},
  };
}

// model.fit options besides the points: the model and fixed powers.
std::vector<ParamFlag> fit_table() {
  return {
      {"--model", "/model", ParamKind::kChoice, "the loop model fitted", {"1995", "improved"}},
      {"--m", "/m", ParamKind::kInteger, "fixed power m, odd (default: chosen by the fit)"},
      {"--n", "/n", ParamKind::kInteger, "fixed power n (default: chosen by the fit)"},
  };
}

void add_model_set(CLI::App& model, ClientRun& run) {
  struct Set {
    std::string x_file, y_file;
    ParamFlags flags{model_table()};
  };
  auto s = std::make_shared<Set>();
  CLI::App* cmd = add_call_command(
      model, "set", "change the model in use: loops, compensation, split exponent", run,
      "model.set", [s] {
        json p = s->flags.params();
        if (!s->x_file.empty()) p["x"] = read_json_file(s->x_file, "--x-file");
        if (!s->y_file.empty()) p["y"] = read_json_file(s->y_file, "--y-file");
        require_some(p, "model set", "--x-file, --y-file, " + s->flags.flag_list());
        return p;
      });
  cmd->add_option("--x-file", s->x_file,
                  "the X axis loop: a loop parameter object (docs/loop-schema.md), '-' for stdin")
      ->type_name("FILE");
  cmd->add_option("--y-file", s->y_file, "the Y axis loop, as --x-file")->type_name("FILE");
  s->flags.add_to(*cmd);
}

void add_model_profiles(CLI::App& model, ClientRun& run) {
  struct Profiles {
    std::string action, name, description;
    CLI::Option* name_opt = nullptr;
    CLI::Option* description_opt = nullptr;
  };
  auto s = std::make_shared<Profiles>();
  CLI::App* cmd = add_call_command(
      model, "profiles", "list the model profiles, or select, save or delete one by name", run,
      "model.profiles", [s] {
        json p = {{"action", s->action}};
        if (s->action == "list") {
          if (s->name_opt->count() > 0) {
            throw UsageError("invalid NAME = " + s->name + ": allowed none with list");
          }
        } else if (s->name_opt->count() == 0) {
          throw UsageError("model profiles " + s->action + ": NAME is required");
        } else {
          p["name"] = s->name;
        }
        if (s->description_opt->count() > 0) {
          if (s->action != "save") {
            throw UsageError("--description is for save, not " + s->action);
          }
          p["description"] = s->description;
        }
        return p;
      });
  cmd->add_option("ACTION", s->action, "what to do")
      ->required()
      ->check(CLI::IsMember({"list", "select", "save", "delete"}));
  s->name_opt = cmd->add_option("NAME", s->name, "the profile (select, save, delete)");
  s->description_opt =
      cmd->add_option("--description", s->description, "save: what the profile is for");
}

void add_model_fit(CLI::App& model, ClientRun& run) {
  struct Fit {
    std::string axis, csv;
    int drive_col = 0, displacement_col = 0;
    bool apply = false;
    ParamFlags flags{fit_table()};
  };
  auto s = std::make_shared<Fit>();
  CLI::App* cmd = add_call_command(
      model, "fit", "fit an axis' loop to measured drive voltages and displacements", run,
      "model.fit", [s] {
        const Table t = read_table(s->csv);
        // Columns by option, else by header ("drive_V", "displacement_nm"), else 1 and 2.
        int v = s->drive_col != 0 ? s->drive_col : t.named("drive_V");
        int d = s->displacement_col != 0 ? s->displacement_col : t.named("displacement_nm");
        if (v == 0) v = d == 1 ? 2 : 1;
        if (d == 0) d = v == 2 ? 1 : 2;
        t.check_column(v, "--drive-col");
        t.check_column(d, "--displacement-col");
        std::vector<std::size_t> rows(t.rows());
        for (std::size_t r = 0; r < rows.size(); ++r)
          rows[r] = r;
        json p = s->flags.params();
        p["axis"] = s->axis;
        p["drive_V"] = t.values(v, rows);
        p["displacement_nm"] = t.values(d, rows);
        p["apply"] = s->apply;
        return p;
      });
  cmd->add_option("--axis", s->axis, "the axis whose loop is fitted")
      ->required()
      ->check(CLI::IsMember({"x", "y"}));
  cmd->add_option("--csv", s->csv,
                  "the measured points: CSV or whitespace columns, '-' for stdin; header "
                  "cells drive_V and displacement_nm pick the columns, else columns 1 and 2")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--drive-col", s->drive_col, "column of the drive voltages (from 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--displacement-col", s->displacement_col,
                  "column of the displacements, nm (from 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--apply", s->apply, "use the fitted loop for the axis at once");
  s->flags.add_to(*cmd, "Fit");
}

}  // namespace

void add_model_commands(CLI::App& app, ClientRun& run) {
  CLI::App* model = app.add_subcommand("model", "the hysteresis model in use (spmscand)");
  model->require_subcommand(1);
  add_call_command(*model, "get", "the loops, compensation and profile in use", run, "model.get");
  add_model_set(*model, run);
  add_model_profiles(*model, run);
  add_model_fit(*model, run);
}

}  // namespace spmscan::cli
