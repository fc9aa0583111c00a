// client_command.hpp: what every client subcommand shares — --socket, --timeout, --json, a run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "client_connection.hpp"

namespace spmscan::cli {

/// Exit codes of the client subcommands besides 0 and those main gives errors (1, and 2 for an
/// invalid-params error reply).
inline constexpr int kExitInterrupted = 130;  ///< a wait ended by SIGINT/SIGTERM (128 + 2)

/// The options every client subcommand takes.
struct ClientOptions {
  std::string socket;      ///< --socket / $SPMSCAN_SOCKET; default_socket_path() when empty
  std::string tcp;         ///< --tcp HOST:PORT / $SPMSCAN_TCP: TCP instead of the socket
  std::string token_file;  ///< --token-file / $SPMSCAN_TOKEN_FILE: the token auth.login sends
  double timeout_s = 5;    ///< --timeout: the longest wait for a connect or a reply
  bool json = false;       ///< --json: the raw result as JSON instead of aligned lines
};

/// Where a client subcommand leaves its exit status, for main to return.
struct ClientRun {
  int exit_code = 0;  ///< 0 unless a subcommand set it (e.g. kExitInterrupted)
};

/// One run of a client subcommand: its options, and the connection, opened on first use so
/// that invalid input is reported before the daemon is contacted.
class ClientSession {
 public:
  /// A session with the options given; nothing is opened yet.
  ClientSession(const ClientOptions& o, ClientRun& run) : options_(o), run_(run) {}
  /// The connection to the socket of the options, opened on the first call.
  Connection& connection();
  const ClientOptions& options() const { return options_; }  ///< the subcommand's options
  ClientRun& run() { return run_; }                          ///< where the exit status goes

 private:
  const ClientOptions& options_;
  ClientRun& run_;
  std::optional<Connection> connection_;
};

/// A subcommand's work; it may set run().exit_code.
using ClientBody = std::function<void(ClientSession& s)>;

/// Adds subcommand `name` to `parent` with --socket, --timeout and --json; when chosen (and
/// none of its own subcommands is), it runs `body`. Returns the subcommand, for its options.
CLI::App* add_client_command(CLI::App& parent, const std::string& name,
                             const std::string& description, ClientRun& run, ClientBody body);

/// Calls `method` and prints its result: JSON with --json, else aligned key/value lines.
void call_and_print(ClientSession& s, const std::string& method,
                    const nlohmann::json& params = nullptr);

/// A client subcommand that calls `method` with the params `params()` builds (none when
/// unset; built before connecting, so it may throw UsageError first) and prints the result.
CLI::App* add_call_command(CLI::App& parent, const std::string& name,
                           const std::string& description, ClientRun& run,
                           const std::string& method,
                           std::function<nlohmann::json()> params = nullptr);

/// A JSON document from `path` ("-" is stdin); throws UsageError naming the file and the
/// parse error's position. `what` says what the file is for ("--x-file").
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace spmscan::cli
