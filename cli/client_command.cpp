// client_command.cpp: the client subcommands' shared options, connection and result printing.
#include "client_command.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>

#include "client_print.hpp"
#include "loop_args.hpp"
#include "schema/json_guard.hpp"

namespace spmscan::cli {

using nlohmann::json;

namespace {

// The longest --timeout: an hour is long enough for any reply and far from overflowing
// milliseconds.
constexpr double kMaxTimeoutS = 3600.0;

std::chrono::milliseconds timeout_of(const ClientOptions& o) {
  return std::chrono::milliseconds(static_cast<long long>(std::ceil(o.timeout_s * 1000.0)));
}

/// The token in `path` (its first line), for auth.login; UsageError naming the file.
std::string read_token(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read --token-file " + path + ": " + std::strerror(errno));
  std::string token;
  std::getline(in, token);
  if (!token.empty() && token.back() == '\r') token.pop_back();
  if (token.empty()) throw UsageError("--token-file " + path + " is empty");
  return token;
}

}  // namespace

Connection& ClientSession::connection() {
  if (!connection_ && !options_.tcp.empty()) {
    if (options_.token_file.empty()) {
      throw UsageError("--tcp needs --token-file: spmscand requires auth.login on TCP");
    }
    connection_.emplace(options_.tcp, read_token(options_.token_file), timeout_of(options_));
  }
  if (!connection_) {
    const std::string path = options_.socket.empty() ? default_socket_path() : options_.socket;
    connection_.emplace(path, timeout_of(options_));
  }
  return *connection_;
}

CLI::App* add_client_command(CLI::App& parent, const std::string& name,
                             const std::string& description, ClientRun& run, ClientBody body) {
  CLI::App* cmd = parent.add_subcommand(name, description);
  auto o = std::make_shared<ClientOptions>();
  cmd->add_option("--socket", o->socket,
                  wrapped("spmscand's socket (default $RUNTIME_DIRECTORY/spmscand.sock, else "
                          "/run/spmscand/spmscand.sock)"))
      ->envname("SPMSCAN_SOCKET")
      ->type_name("PATH");
  cmd->add_option("--tcp", o->tcp,
                  wrapped("connect over TCP to HOST:PORT instead of the socket (needs "
                          "--token-file)"))
      ->envname("SPMSCAN_TCP")
      ->type_name("HOST:PORT");
  cmd->add_option("--token-file", o->token_file,
                  wrapped("the file holding spmscand's TCP token (api.tcp.token_file); sent in "
                          "auth.login first"))
      ->envname("SPMSCAN_TOKEN_FILE")
      ->type_name("PATH");
  cmd->add_option("--timeout", o->timeout_s, "longest wait for the connection and each reply, s")
      ->check(CLI::Range(0.001, kMaxTimeoutS))
      ->type_name("SECONDS")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the raw result as JSON (for scripts)");
  // A command with subcommands of its own (`scan frame`) runs only when none of them is chosen.
  cmd->callback([cmd, o, &run, body = std::move(body)] {
    if (!cmd->get_subcommands().empty()) return;
    ClientSession s(*o, run);
    body(s);
  });
  return cmd;
}

void call_and_print(ClientSession& s, const std::string& method, const json& params) {
  print_result(s.connection().call(method, params), s.options().json, std::cout);
}

CLI::App* add_call_command(CLI::App& parent, const std::string& name,
                           const std::string& description, ClientRun& run,
                           const std::string& method, std::function<json()> params) {
  return add_client_command(parent, name, description, run, [method, params](ClientSession& s) {
    const json p = params ? params() : json();
    call_and_print(s, method, p);
  });
}

json read_json_file(const std::string& path, const std::string& what) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), {});
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UsageError("cannot read " + what + " " + path + ": " + std::strerror(errno));
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto parsed = schema::parse_json(text);
  if (!parsed) {
    throw UsageError("invalid JSON in " + what + " " + (path == "-" ? "stdin" : path) + ": " +
                     parsed.error().message);
  }
  return std::move(parsed.value());
}

}  // namespace spmscan::cli
