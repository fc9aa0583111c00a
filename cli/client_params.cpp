// client_params.cpp: registering a mapping table's flags and collecting the ones given.
#include "client_params.hpp"

#include "loop_args.hpp"

namespace spmscan::cli {

using nlohmann::json;

ParamFlags::ParamFlags(std::vector<ParamFlag> table) {
  for (ParamFlag& row : table)
    slots_.emplace_back().row = std::move(row);
}

void ParamFlags::add_to(CLI::App& cmd, const std::string& group) {
  for (Slot& s : slots_) {
    switch (s.row.kind) {
      case ParamKind::kNumber:
        s.option = cmd.add_option(s.row.flag, s.number, s.row.help)->type_name("NUMBER");
        break;
      case ParamKind::kInteger:
        s.option = cmd.add_option(s.row.flag, s.integer, s.row.help)->type_name("INT");
        break;
      case ParamKind::kOnOff:
        s.option = cmd.add_option(s.row.flag, s.text, s.row.help)
                       ->check(CLI::IsMember({"on", "off"}))
                       ->type_name("on|off");
        break;
      case ParamKind::kChoice:
        s.option = cmd.add_option(s.row.flag, s.text, s.row.help)
                       ->check(CLI::IsMember(s.row.choices))
                       ->type_name(CLI::detail::join(s.row.choices, "|"));
        break;
    }
    if (!group.empty()) s.option->group(group);
  }
}

json ParamFlags::params() const {
  json p = json::object();
  for (const Slot& s : slots_) {
    if (s.option == nullptr || s.option->count() == 0) continue;
    json& at = p[json::json_pointer(s.row.pointer)];
    switch (s.row.kind) {
      case ParamKind::kNumber:
        at = s.number;
        break;
      case ParamKind::kInteger:
        at = s.integer;
        break;
      case ParamKind::kOnOff:
        at = s.text == "on";
        break;
      case ParamKind::kChoice:
        at = s.text;
        break;
    }
  }
  return p;
}

std::string ParamFlags::flag_list() const {
  std::string s;
  for (const Slot& slot : slots_)
    s += (s.empty() ? "" : ", ") + slot.row.flag;
  return s;
}

void require_some(const json& params, const std::string& command, const std::string& flags) {
  if (params.empty()) {
    throw UsageError(command + ": nothing to set: give at least one of " + flags);
  }
}

}  // namespace spmscan::cli
