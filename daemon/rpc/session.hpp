// session.hpp: one client connection — line reader, bounded send queue, status subscription.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include <boost/asio/generic/stream_protocol.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/streambuf.hpp>
#include <nlohmann/json.hpp>

#include "rpc/server.hpp"

namespace spmscan::rpc {

/// Receives the reply line to one request line ("" for none), on the API thread.
using ReplySink = std::function<void(std::string reply)>;

/// What a session needs from its server. Called on the API thread only, and never after the
/// session was closed (so the server may go away once it has closed every session).
class SessionHost {
 public:
  virtual ~SessionHost() = default;
  /// Handles one request line: calls `reply` once with the reply line, at once or later (after
  /// the worker ran the line's work methods), or never when the server stops meanwhile.
  virtual void dispatch(const std::string& line, CallContext& ctx, ReplySink reply) = 0;
  /// The status object to push; may throw.
  virtual nlohmann::json status() = 0;
  /// A client event to report.
  virtual void session_event(std::uint64_t id, ClientEvent event, const std::string& detail) = 0;
  /// The session closed (after its terminal event): forget it.
  virtual void session_closed(std::uint64_t id) = 0;
};

/// One connected client. Reads newline-delimited requests (each at most max_line_bytes),
/// answers through a send queue of at most send_queue_messages lines written asynchronously,
/// and pushes status.update at its subscribed rate. A client whose queue overflows is closed
/// (kDropped): it cannot stall the API thread or the other clients. Replies that come later
/// (from the worker) are sent in the order they complete; a session closed meanwhile drops
/// them, and one that finishes (end of stream) waits for them before closing.
class Session : public std::enable_shared_from_this<Session> {
 public:
  using Socket = boost::asio::generic::stream_protocol::socket;  ///< Unix or TCP stream

  /// A session on an accepted socket; start() begins reading.
  /// A TCP session must log in (auth.login) before any other method runs.
  Session(Socket socket, std::uint64_t id, std::size_t max_line_bytes,
          std::size_t send_queue_messages, SessionHost& host,
          Transport transport = Transport::kUnix);

  void start();  ///< starts the read loop
  /// Queues one line (the newline is added); drops the client when the queue is full.
  void send(std::string line);
  /// Pushes status.update every 1/rate_hz s from now; the next push holds the whole status.
  void subscribe(double rate_hz);  // kMinStatusRateHz ≤ rate_hz, checked by the caller
  /// Stops the pushes; false when there were none.
  bool unsubscribe();
  /// Closes the socket and reports `event` (once; later calls do nothing).
  void close(ClientEvent event, const std::string& detail);

  std::uint64_t id() const { return id_; }  ///< the client id

 private:
  void read();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void handle(std::string line);
  void answer(std::string reply);
  void close_if_done();
  void write();
  void finish(ClientEvent event, const std::string& detail);
  void arm_push();
  void push();

  Socket socket_;
  std::uint64_t id_;
  std::size_t send_queue_messages_;
  SessionHost& host_;
  CallContext ctx_;  // the connection's caller: transport and login state
  boost::asio::streambuf in_;
  std::deque<std::string> out_;
  bool writing_ = false;
  bool closed_ = false;
  bool finishing_ = false;    // no more reads or pushes: close once the queue is written
  std::size_t awaiting_ = 0;  // request lines whose reply has not come yet
  ClientEvent finish_event_ = ClientEvent::kClosed;
  std::string finish_detail_;

  boost::asio::steady_timer push_timer_;
  std::chrono::nanoseconds push_period_{};
  std::chrono::steady_clock::time_point next_push_{};
  std::uint64_t push_generation_ = 0;  // a stale timer completion carries an older one
  bool subscribed_ = false;
  bool status_failing_ = false;  // report a failing status source once, not at every push
  nlohmann::json last_pushed_;   // null: the next push holds everything
};

}  // namespace spmscan::rpc
