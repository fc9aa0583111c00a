// client_wait.hpp: `spmscan scan start --wait` — follow the scan's status until frames complete.
#pragma once

#include <cstdint>

#include "client_command.hpp"

namespace spmscan::cli {

/// How to wait.
struct WaitOptions {
  std::uint64_t frames = 1;  ///< --frames: frames to complete before returning
  double rate_hz = 10;       ///< --rate-hz: status.update rate asked for
};

/// Subscribes to status and follows the scan just started until `w.frames` frames complete,
/// the scan ends (fault, stop) or SIGINT/SIGTERM arrives. Progress goes to stderr — a
/// redrawn bar on a terminal, else a line per 10 % — and a summary to stdout (JSON with
/// o.json). Returns the exit code: 0 done, 1 the scan ended first, kExitInterrupted.
int wait_for_frames(Connection& c, const ClientOptions& o, const WaitOptions& w);

}  // namespace spmscan::cli
