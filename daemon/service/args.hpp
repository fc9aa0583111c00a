// args.hpp: spmscand's command line — [--config PATH] [--log-level L] [--check-config].
#pragma once

#include <string>
#include <vector>

namespace spmscan::service {

/// What the command line asks for.
struct Args {
  std::string config_path;    ///< --config PATH; empty: the embedded default
  std::string log_level;      ///< --log-level L; empty: the config's log_level
  bool check_config = false;  ///< --check-config: validate config and driver, then exit
  bool help = false;          ///< --help / -h
  bool version = false;       ///< --version
  std::string error;          ///< why the command line is refused (empty when it is not)
};

/// Parses argv[1…] ("--config PATH" or "--config=PATH", likewise --log-level); an unknown or
/// malformed argument sets `error`.
Args parse_args(const std::vector<std::string>& argv);

/// The --help text.
std::string usage();

}  // namespace spmscan::service
