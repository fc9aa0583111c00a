// client_connection.cpp: the synchronous client — Asio operations run against a deadline.
#include "client_connection.hpp"

#include <sys/un.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

#include <boost/asio/connect.hpp>
#include <boost/asio/generic/stream_protocol.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/write.hpp>

#include "schema/json_guard.hpp"

namespace spmscan::cli {

namespace asio = boost::asio;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using boost::system::error_code;

namespace {

// A reply longer than this is taken for a broken stream rather than buffered without end.
constexpr std::size_t kMaxMessageBytes = 64u << 20;

std::string seconds_text(std::chrono::milliseconds d) {
  const double s = static_cast<double>(d.count()) / 1000.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

RpcCallError::RpcCallError(int code, const std::string& message, json data)
    : std::runtime_error("error " + std::to_string(code) + ": " + message),
      code_(code),
      message_(message),
      data_(std::move(data)) {}

std::string default_socket_path() {
  // systemd sets RUNTIME_DIRECTORY to a colon-separated list when a unit has several.
  if (const char* rd = std::getenv("RUNTIME_DIRECTORY"); rd != nullptr && *rd != '\0') {
    std::string dir = rd;
    dir = dir.substr(0, dir.find(':'));
    if (!dir.empty()) return dir + "/spmscand.sock";
  }
  return "/run/spmscand/spmscand.sock";
}

struct Connection::Impl {
  asio::io_context io;
  asio::generic::stream_protocol::socket socket{io};  // Unix or TCP
  std::string buffer;  // bytes received and not yet taken as a message
  std::optional<asio::signal_set> signals;
  bool interrupted = false;

  // Runs the pending operation until its handler has set `done`. Returns false — with the
  // operation cancelled and its handler run — when the deadline passes first, or, if
  // `interruptible`, when a signal arrives; a signal otherwise only sets `interrupted`.
  bool wait(const bool& done, Clock::time_point deadline, bool interruptible) {
    // One handler at a time: the armed signal_set keeps the io_context from running out of
    // work, so running until idle would always last until the deadline.
    while (!done) {
      if (io.stopped()) io.restart();
      io.run_one_until(deadline);
      if (done) break;
      if (Clock::now() >= deadline || (interruptible && interrupted)) {
        socket.cancel();
        while (!done) {
          if (io.stopped()) io.restart();
          io.run_one();
        }
        return false;
      }
    }
    return true;
  }

  // Connects to `endpoint` within `timeout`; throws naming the peer (`fail` starts the text).
  void connect(const asio::generic::stream_protocol::endpoint& endpoint, const std::string& fail,
               std::chrono::milliseconds timeout) {
    bool done = false;
    error_code ec;
    socket.async_connect(endpoint, [&](const error_code& e) {
      ec = e;
      done = true;
    });
    if (!wait(done, Clock::now() + timeout, false)) {
      throw std::runtime_error(fail + "no answer within " + seconds_text(timeout) + " s");
    }
    if (ec) throw std::runtime_error(fail + ec.message() + " (is spmscand running?)");
  }
};

Connection::Connection(std::string socket_path, std::chrono::milliseconds timeout)
    : path_(std::move(socket_path)), timeout_(timeout), impl_(std::make_unique<Impl>()) {
  const std::string fail = "cannot connect to " + path_ + ": ";
  asio::local::stream_protocol::endpoint endpoint;
  try {
    endpoint = asio::local::stream_protocol::endpoint(path_);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error(fail + e.code().message() + " (a socket path has at most " +
                             std::to_string(sizeof(sockaddr_un::sun_path) - 1) + " bytes)");
  }
  impl_->connect(endpoint, fail, timeout_);
}

Connection::Connection(const std::string& host_port, const std::string& token,
                       std::chrono::milliseconds timeout)
    : path_(host_port), timeout_(timeout), impl_(std::make_unique<Impl>()) {
  const std::string fail = "cannot connect to " + path_ + ": ";
  const std::size_t colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size()) {
    throw std::runtime_error(fail + "expected HOST:PORT (e.g. 127.0.0.1:7766)");
  }
  std::string host = host_port.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  error_code ec;
  asio::ip::tcp::resolver resolver(impl_->io);
  const auto found = resolver.resolve(host, host_port.substr(colon + 1), ec);
  if (ec || found.empty()) {
    throw std::runtime_error(fail + (ec ? ec.message() : std::string("no address")));
  }
  impl_->connect(found.begin()->endpoint(), fail, timeout_);
  call("auth.login", json{{"token", token}});
}

Connection::~Connection() = default;

json Connection::call(const std::string& method, const json& params) {
  const std::uint64_t id = next_id_++;
  json request = {{"jsonrpc", "2.0"}, {"id", id}, {"method", method}};
  if (!params.is_null()) request["params"] = params;
  const std::string line = request.dump() + "\n";
  const Clock::time_point deadline = Clock::now() + timeout_;

  bool done = false;
  error_code ec;
  asio::async_write(impl_->socket, asio::buffer(line), [&](const error_code& e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!impl_->wait(done, deadline, false) || ec) {
    throw std::runtime_error("cannot send " + method + " to spmscand on " + path_ + ": " +
                             (ec ? ec.message() : "timed out"));
  }
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    std::optional<json> message = read_message(std::max(left, std::chrono::milliseconds(0)), false);
    if (!message) {
      throw std::runtime_error("no reply to " + method + " from spmscand on " + path_ + " within " +
                               seconds_text(timeout_) + " s (see --timeout)");
    }
    if (!message->contains("id")) {  // a notification, e.g. status.update: kept for later
      if (message->contains("method")) notifications_.push_back(std::move(*message));
      continue;
    }
    const json& rid = (*message)["id"];
    if (!rid.is_null() && rid != json(id)) continue;  // the late reply to an earlier request
    if (message->contains("error")) {
      const json& e = (*message)["error"];
      const int code = e.value("code", 0);
      const std::string text = e.contains("message") && e["message"].is_string()
                                   ? e["message"].get<std::string>()
                                   : e.dump();
      throw RpcCallError(code, text, e.value("data", json()));
    }
    if (!message->contains("result")) {
      throw std::runtime_error("reply to " + method + " from " + path_ +
                               " holds neither result nor error: " + message->dump());
    }
    return std::move((*message)["result"]);
  }
}

std::optional<json> Connection::next_notification(std::chrono::milliseconds wait) {
  if (!notifications_.empty()) {
    json n = std::move(notifications_.front());
    notifications_.pop_front();
    return n;
  }
  const Clock::time_point deadline = Clock::now() + wait;
  for (;;) {
    if (impl_->interrupted) return std::nullopt;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    std::optional<json> message = read_message(left, true);
    if (!message) return std::nullopt;
    if (!message->contains("id") && message->contains("method")) return message;
    // A reply nobody waits for (a timed-out request's): nothing to do with it.
  }
}

void Connection::catch_interrupts() {
  if (impl_->signals) return;
  impl_->signals.emplace(impl_->io, SIGINT, SIGTERM);
  impl_->signals->async_wait([this](const error_code& ec, int) {
    if (!ec) impl_->interrupted = true;
  });
}

bool Connection::interrupted() const {
  return impl_->interrupted;
}

std::optional<json> Connection::read_message(std::chrono::milliseconds wait, bool interruptible) {
  bool done = false;
  error_code ec;
  std::size_t n = 0;
  asio::async_read_until(impl_->socket, asio::dynamic_buffer(impl_->buffer, kMaxMessageBytes), '\n',
                         [&](const error_code& e, std::size_t bytes) {
                           ec = e;
                           n = bytes;
                           done = true;
                         });
  if (!impl_->wait(done, Clock::now() + wait, interruptible) &&
      ec == asio::error::operation_aborted) {
    return std::nullopt;
  }
  if (ec == asio::error::eof) {
    throw std::runtime_error("spmscand closed the connection on " + path_);
  }
  if (ec) throw std::runtime_error("cannot read from spmscand on " + path_ + ": " + ec.message());
  const std::string line = impl_->buffer.substr(0, n - 1);
  impl_->buffer.erase(0, n);
  auto parsed = schema::parse_json(line);
  if (!parsed) {
    throw std::runtime_error("garbled message from spmscand on " + path_ + ": " +
                             parsed.error().message);
  }
  json message = std::move(parsed.value());
  if (!message.is_object()) {
    throw std::runtime_error("garbled message from spmscand on " + path_ +
                             ": not a JSON object: " + line.substr(0, 80));
  }
  return message;
}

}  // namespace spmscan::cli
