// client_params.hpp: command-line flags mapped one to one onto a method's params.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace spmscan::cli {

/// What a flag's value becomes in the params.
enum class ParamKind {
  kNumber,   ///< a JSON number (double)
  kInteger,  ///< a JSON integer
  kOnOff,    ///< "on" or "off" → true or false
  kChoice,   ///< one of ParamFlag::choices, as a string
};

/// One row of a subcommand's mapping table: a flag and the param it sets.
struct ParamFlag {
  std::string flag;     ///< the option, e.g. "--size-x-nm"
  std::string pointer;  ///< where it goes in params, a JSON pointer: "/size_x_nm", "/offset_nm/x"
  ParamKind kind;       ///< how the value is written
  std::string help;     ///< the option's help
  std::vector<std::string> choices = {};  ///< allowed values of a kChoice flag
};

/// The flags of one table registered on a subcommand. params() holds exactly the flags given,
/// so a partial update sends only what the user named.
class ParamFlags {
 public:
  /// The mapping table, one row per flag.
  explicit ParamFlags(std::vector<ParamFlag> table);
  ParamFlags(const ParamFlags&) = delete;
  ParamFlags& operator=(const ParamFlags&) = delete;

  /// Registers every flag of the table on `cmd` (in a group titled `group` when not empty).
  void add_to(CLI::App& cmd, const std::string& group = "");
  /// An object holding the given flags' values at their pointers; {} when none was given.
  nlohmann::json params() const;
  /// The table's flags, comma-separated ("--size-x-nm, --angle-deg, …"), for messages.
  std::string flag_list() const;

 private:
  struct Slot {
    ParamFlag row;
    double number = 0;
    std::int64_t integer = 0;
    std::string text;
    CLI::Option* option = nullptr;
  };
  std::deque<Slot> slots_;  // a deque: the options hold pointers into the slots
};

/// Throws UsageError "COMMAND: nothing to set: give at least one of FLAGS" when `params` is
/// empty: an update that would change nothing is a mistake.
void require_some(const nlohmann::json& params, const std::string& command,
                  const std::string& flags);

}  // namespace spmscan::cli
