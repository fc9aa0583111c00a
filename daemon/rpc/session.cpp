// session.cpp: one client connection — line reader, bounded send queue, status subscription.
#include "rpc/session.hpp"

#include <exception>
#include <iterator>
#include <utility>

#include <boost/asio/buffer.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>

#include "rpc/dispatch.hpp"
#include "rpc/status_diff.hpp"

namespace spmscan::rpc {

namespace asio = boost::asio;
using nlohmann::json;

Session::Session(Socket socket, std::uint64_t id, std::size_t max_line_bytes,
                 std::size_t send_queue_messages, SessionHost& host, Transport transport)
    : socket_(std::move(socket)),
      id_(id),
      send_queue_messages_(send_queue_messages),
      host_(host),
      ctx_{id, transport, transport != Transport::kTcp},
      in_(max_line_bytes + 1),  // the line and its newline
      push_timer_(socket_.get_executor()) {}

void Session::start() {
  read();
}

void Session::read() {
  asio::async_read_until(socket_, in_, '\n',
                         [self = shared_from_this()](const boost::system::error_code& ec,
                                                     std::size_t n) { self->on_read(ec, n); });
}

void Session::on_read(const boost::system::error_code& ec, std::size_t n) {
  if (closed_ || finishing_) return;
  if (ec == asio::error::not_found) {
    // The buffer filled without a newline: the line is longer than max_line_bytes.
    const std::string why =
        "request line exceeds max_line_bytes = " + std::to_string(in_.max_size() - 1) + " bytes";
    send(to_line(error_reply(code::kParseError, why, nullptr)));
    finish(ClientEvent::kLineTooLong, why);
    return;
  }
  if (ec == asio::error::eof) {
    // The client sent its last request (perhaps without a newline) and half-closed: answer it,
    // then close.
    if (in_.size() > 0) {
      auto data = in_.data();
      handle(std::string(asio::buffers_begin(data), asio::buffers_end(data)));
    }
    finish(ClientEvent::kClosed, "end of stream");
    return;
  }
  if (ec) {
    close(ClientEvent::kClosed, ec.message());
    return;
  }
  auto data = in_.data();
  std::string line(asio::buffers_begin(data), asio::buffers_begin(data) + n);
  in_.consume(n);
  handle(std::move(line));
  if (!closed_ && !finishing_) read();
}

void Session::handle(std::string line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
    line.pop_back();
  if (line.find_first_not_of(" \t") == std::string::npos) return;  // blank lines are framing
  ++awaiting_;
  host_.dispatch(line, ctx_, [weak = weak_from_this()](std::string reply) {
    if (auto self = weak.lock()) self->answer(std::move(reply));
  });
  if (ctx_.close_after_reply && !closed_) finish(ClientEvent::kError, "too many failed auth.login");
}

void Session::answer(std::string reply) {
  if (awaiting_ > 0) --awaiting_;
  if (closed_) return;
  if (!reply.empty()) send(std::move(reply));
  close_if_done();
}

void Session::close_if_done() {
  if (finishing_ && !writing_ && awaiting_ == 0) close(finish_event_, finish_detail_);
}

void Session::send(std::string line) {
  if (closed_) return;
  if (out_.size() >= send_queue_messages_) {
    close(ClientEvent::kDropped,
          "send queue full: " + std::to_string(send_queue_messages_) + " messages unread");
    return;
  }
  line += '\n';
  out_.push_back(std::move(line));
  if (!writing_) write();
}

void Session::write() {
  writing_ = true;
  asio::async_write(socket_, asio::buffer(out_.front()),
                    [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                      if (self->closed_) return;
                      self->writing_ = false;
                      if (ec) {
                        self->close(ClientEvent::kClosed, ec.message());
                        return;
                      }
                      self->out_.pop_front();
                      if (!self->out_.empty()) {
                        self->write();
                      } else {
                        self->close_if_done();
                      }
                    });
}

void Session::finish(ClientEvent event, const std::string& detail) {
  finishing_ = true;
  finish_event_ = event;
  finish_detail_ = detail;
  unsubscribe();
  close_if_done();
}

void Session::subscribe(double rate_hz) {
  push_period_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / rate_hz));
  subscribed_ = true;
  last_pushed_ = nullptr;
  next_push_ = std::chrono::steady_clock::now();
  ++push_generation_;
  push_timer_.cancel();
  arm_push();
}

bool Session::unsubscribe() {
  const bool was = subscribed_;
  subscribed_ = false;
  ++push_generation_;
  push_timer_.cancel();
  return was;
}

void Session::arm_push() {
  push_timer_.expires_at(next_push_);
  push_timer_.async_wait([self = shared_from_this(),
                          generation = push_generation_](const boost::system::error_code& ec) {
    if (ec || self->closed_ || !self->subscribed_ || generation != self->push_generation_) return;
    self->push();
    if (self->closed_ || !self->subscribed_) return;
    // A fixed rate; pushes missed while the API thread was busy are skipped, never bursted.
    const auto now = std::chrono::steady_clock::now();
    self->next_push_ += self->push_period_;
    if (self->next_push_ < now) self->next_push_ = now + self->push_period_;
    self->arm_push();
  });
}

void Session::push() {
  json now;
  try {
    now = host_.status();
  } catch (const std::exception& e) {
    if (!status_failing_) host_.session_event(id_, ClientEvent::kError, e.what());
    status_failing_ = true;
    return;
  }
  if (!now.is_object()) {
    if (!status_failing_) {
      host_.session_event(id_, ClientEvent::kError,
                          std::string("status source gave ") + now.type_name() + ", not an object");
    }
    status_failing_ = true;
    return;
  }
  status_failing_ = false;
  json patch = status_diff(last_pushed_, now);
  if (patch.empty()) return;
  last_pushed_ = std::move(now);
  send(
      to_line(json{{"jsonrpc", "2.0"}, {"method", "status.update"}, {"params", std::move(patch)}}));
}

void Session::close(ClientEvent event, const std::string& detail) {
  if (closed_) return;
  closed_ = true;
  subscribed_ = false;
  push_timer_.cancel();
  boost::system::error_code ignored;
  socket_.shutdown(Socket::shutdown_both, ignored);
  socket_.close(ignored);  // a write in flight completes aborted; out_ keeps its buffer till then
  host_.session_event(id_, event, detail);
  host_.session_closed(id_);
}

}  // namespace spmscan::rpc
