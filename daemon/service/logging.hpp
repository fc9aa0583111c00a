// logging.hpp: spdlog to stderr — sd-daemon "<N>" level prefixes under journald, timestamps else.
#pragma once

#include <string>

#include "model/result.hpp"

namespace spmscan::service {

/// True when stderr is the journal's stream: JOURNAL_STREAM ("dev:inode", set by systemd) names
/// the device and inode of file descriptor 2 (systemd.exec(5)).
bool stderr_is_journal();

/// Points the default spdlog logger at stderr. Under journald (stderr_is_journal()) each line
/// starts with its sd-daemon(3) priority ("<6>" SD_INFO, "<4>" SD_WARNING, …) and carries no
/// timestamp, which the journal adds; otherwise lines are timestamped. The level is set too
/// (see set_log_level).
Result<bool> setup_logging(const std::string& level, const std::string& field = "/log_level");

/// Sets the level by spdlog name (trace, debug, info, warn, error, critical, off); an unknown
/// name is refused naming `field` (the config's /log_level or the --log-level flag), changing
/// nothing.
Result<bool> set_log_level(const std::string& level, const std::string& field = "/log_level");

}  // namespace spmscan::service
