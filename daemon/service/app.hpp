// app.hpp: spmscand itself — config, driver, engine, API methods, socket, signals and systemd.
#pragma once

namespace spmscan::service {

/// Exit statuses of spmscand.
namespace exit_code {
inline constexpr int kOk = 0;       ///< stopped by SIGTERM/SIGINT with the outputs parked
inline constexpr int kFailure = 1;  ///< the engine or the socket could not start
inline constexpr int kConfig = 2;   ///< a bad command line, config or driver options
}  // namespace exit_code

/// Runs spmscand with its command line (see usage()) and returns the exit status.
int run(int argc, char** argv);

}  // namespace spmscan::service
