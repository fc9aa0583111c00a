// server.cpp: JSON-RPC 2.0 over line-delimited JSON on a Unix socket (and TCP when configured).
#include "rpc/server.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include "rpc/auth.hpp"
#include "rpc/dispatch.hpp"
#include "rpc/session.hpp"
#include "rpc/socket_file.hpp"
#include "rpc/tcp_address.hpp"
#include "rpc/worker.hpp"

namespace spmscan::rpc {

namespace asio = boost::asio;
using nlohmann::json;

const char* client_event_name(ClientEvent e) {
  switch (e) {
    case ClientEvent::kConnected:
      return "connected";
    case ClientEvent::kClosed:
      return "closed";
    case ClientEvent::kDropped:
      return "dropped";
    case ClientEvent::kRefused:
      return "refused";
    case ClientEvent::kLineTooLong:
      return "line too long";
    case ClientEvent::kError:
      return "error";
  }
  return "?";
}

namespace {

/// A number printed the way a user typed it ("10", "0.5").
std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// status.subscribe's rate: params absent, {} or {"rate_hz": r} with kMinStatusRateHz ≤ r ≤ max.
double subscribe_rate(const json& params, double max_rate_hz) {
  const double default_rate = std::min(10.0, max_rate_hz);
  if (params.is_null() || (params.is_array() && params.empty())) return default_rate;
  if (!params.is_object()) {
    throw RpcError{code::kInvalidParams, "/params must be an object {\"rate_hz\": r}"};
  }
  for (const auto& [key, value] : params.items()) {
    if (key != "rate_hz") {
      throw RpcError{code::kInvalidParams,
                     "/" + key + " is not a parameter of status.subscribe (allowed: rate_hz)"};
    }
  }
  if (!params.contains("rate_hz")) return default_rate;
  const json& r = params["rate_hz"];
  const std::string allowed = number_text(kMinStatusRateHz) +
                              " <= rate_hz <= max_status_rate_hz = " + number_text(max_rate_hz);
  if (!r.is_number() || !std::isfinite(r.get<double>()) || r.get<double>() < kMinStatusRateHz ||
      r.get<double>() > max_rate_hz) {
    throw to_rpc_error(ParamError{"/rate_hz", r.dump(), allowed, ""});
  }
  return r.get<double>();
}

}  // namespace

struct Server::Impl : SessionHost {
  Impl(asio::io_context& io_context, const ServerConfig& config)
      : io(io_context),
        cfg(config),
        dispatcher(config.max_batch),
        unix_acceptor(io_context),
        tcp_acceptor(io_context),
        worker(std::make_unique<Worker>(config.work_queue_total)) {}

  /// Control calls run here and now; the line's work calls go to the worker as one job, and
  /// the reply is sent when it is done (posted back to the API thread).
  /// A line over kInlineParseBytes is parsed on the worker, and its control calls run (back on
  /// the API thread) once its work is done.
  void dispatch(const std::string& line, CallContext& ctx, ReplySink reply) override {
    const bool big = line.size() > kInlineParseBytes;
    if (big && !ctx.authenticated) {
      // Not even parsed: only a short auth.login line is taken before the login.
      reply(to_line(error_reply(code::kAuthRequired,
                                "authentication required: call auth.login {\"token\": …} first "
                                "on a TCP connection",
                                nullptr)));
      return;
    }
    auto plan = std::make_shared<Plan>(big ? Plan{} : dispatcher.plan(line));
    if (auto shared = shared_text_reply(*plan, ctx)) {
      reply(std::move(*shared));
      return;
    }
    for (const Call& c : plan->calls) {
      if (c.method_class != MethodClass::kControl) continue;
      // In order: an auth.login changes the session's own login state for the calls after it.
      plan->replies[c.slot] = admitted(c, ctx) ? run_call(c, ctx) : auth_required(c);
    }
    gate(*plan, ctx);  // the work calls, with the login state the control calls left
    bool work = big;
    for (const Call& c : plan->calls) {
      if (c.method_class != MethodClass::kControl) work = true;
    }
    if (!work) {
      reply(reply_line(*plan));
      return;
    }
    std::size_t& queued = work_queued[ctx.client_id];
    PostResult posted = PostResult::kFull;
    if (queued < cfg.work_queue_per_client) {
      auto text = big ? std::make_shared<std::string>(line) : nullptr;
      posted = worker->post([this, plan, text, big, ctx, reply, token = std::weak_ptr<int>(alive)] {
        CallContext there = ctx;
        if (text) *plan = dispatcher.plan(*text);
        for (const Call& c : plan->calls) {
          if (c.method_class == MethodClass::kWork) plan->replies[c.slot] = run_call(c, there);
        }
        asio::post(io, [this, plan, big, reply, token, ctx] {
          if (token.expired()) return;
          work_done(ctx.client_id);
          // A big line's control calls run here, on the API thread, after its work.
          CallContext back = ctx;
          for (const Call& c : plan->calls) {
            if (big && c.method_class == MethodClass::kControl) {
              plan->replies[c.slot] = run_call(c, back);
            }
          }
          reply(reply_line(*plan));
        });
      });
    }
    if (posted == PostResult::kQueued) {
      ++queued;
      return;
    }
    if (queued == 0) work_queued.erase(ctx.client_id);
    refuse_work(*plan, posted);
    reply(reply_line(*plan));
  }

  /// The reply line of a lone, admitted call to a shared-text method with params absent, null or
  /// {}, built around its shared text ("" for a notification); nullopt for anything else, which
  /// the dispatcher answers. The text is framed as to_line() frames a result: keys in order.
  std::optional<std::string> shared_text_reply(const Plan& plan, const CallContext& ctx) const {
    if (plan.batch || plan.calls.size() != 1) return std::nullopt;
    const Call& c = plan.calls.front();
    if (c.handler == nullptr || c.method_class != MethodClass::kControl || !admitted(c, ctx)) {
      return std::nullopt;
    }
    if (!c.params.is_null() && !(c.params.is_object() && c.params.empty())) return std::nullopt;
    const auto source = shared_text.find(c.method);
    if (source == shared_text.end()) return std::nullopt;
    std::shared_ptr<const std::string> text;
    try {
      text = source->second();
    } catch (const std::exception&) {
      return std::nullopt;  // the handler answers with the error
    }
    if (!text) return std::nullopt;
    if (c.notification) return std::string();
    static constexpr std::string_view kMiddle = ",\"jsonrpc\":\"2.0\",\"result\":";
    const std::string id = to_line(c.id);
    std::string line;
    line.reserve(7 + id.size() + kMiddle.size() + text->size() + 1);
    line.append("{\"id\":").append(id).append(kMiddle).append(*text).push_back('}');
    return line;
  }

  /// Answers every work call of `plan` with kQueueFull (the worker did not take it); a big
  /// line, not parsed yet, gets one such error with id null.
  void refuse_work(Plan& plan, PostResult why) const {
    const std::string text =
        why == PostResult::kStopped
            ? std::string("server busy: the request worker has stopped (the daemon is exiting)")
            : "server busy: request queue full (at most " +
                  std::to_string(cfg.work_queue_per_client) + " lines of work per client, " +
                  std::to_string(cfg.work_queue_total) + " in all): retry once replies come";
    const json data{{"work_queue_per_client", cfg.work_queue_per_client},
                    {"work_queue_total", cfg.work_queue_total}};
    for (const Call& c : plan.calls) {
      if (c.method_class == MethodClass::kWork && !c.notification) {
        plan.replies[c.slot] = error_reply(code::kQueueFull, text, c.id, data);
      }
    }
    if (plan.replies.empty())
      plan.replies.push_back(error_reply(code::kQueueFull, text, nullptr, data));
  }

  void work_done(std::uint64_t client) {
    const auto it = work_queued.find(client);
    if (it != work_queued.end() && --it->second == 0) work_queued.erase(it);
  }

  static std::string reply_line(const Plan& plan) {
    const json r = plan_reply(plan);
    return r.is_null() ? std::string() : to_line(r);
  }
  json status() override {
    if (!status_source) throw std::runtime_error("the server has no status source");
    return status_source();
  }
  void session_event(std::uint64_t id, ClientEvent event, const std::string& detail) override {
    if (event == ClientEvent::kDropped) ++dropped;
    report(id, event, detail);
  }
  void session_closed(std::uint64_t id) override { sessions.erase(id); }

  void report(std::uint64_t id, ClientEvent event, const std::string& detail) const {
    if (on_event) on_event(id, event, detail);
  }

  std::shared_ptr<Session> session(const CallContext& ctx, const char* method) const {
    const auto it = sessions.find(ctx.client_id);
    if (it == sessions.end()) {
      throw RpcError{code::kInvalidRequest, std::string(method) + " needs a socket connection"};
    }
    return it->second;
  }

  void add_builtins() {
    add_auth_methods(dispatcher, cfg.tcp_token);
    // They act on the session, which lives on the API thread: control methods.
    dispatcher.add(
        "status.subscribe",
        [this](const json& params, CallContext& ctx) {
          const double rate = subscribe_rate(params, cfg.max_status_rate_hz);
          if (!status_source) {
            throw RpcError{code::kInternal, "status.subscribe: the server has no status source"};
          }
          session(ctx, "status.subscribe")->subscribe(rate);
          return json{{"subscribed", true}, {"rate_hz", rate}};
        },
        MethodClass::kControl);
    dispatcher.add(
        "status.unsubscribe",
        [this](const json& params, CallContext& ctx) {
          if (!params.is_null() && !params.empty()) {
            throw RpcError{code::kInvalidParams, "status.unsubscribe takes no params"};
          }
          const bool was = session(ctx, "status.unsubscribe")->unsubscribe();
          return json{{"subscribed", false}, {"was_subscribed", was}};
        },
        MethodClass::kControl);
  }

  Result<bool> open_unix() {
    if (auto r = prepare_socket_path(cfg.socket_path); !r) return r;
    auto& acceptor = unix_acceptor;
    boost::system::error_code ec, ignored;
    const asio::local::stream_protocol::endpoint endpoint(cfg.socket_path);
    acceptor.open(endpoint.protocol(), ec);
    if (!ec) acceptor.bind(endpoint, ec);
    if (ec) {
      acceptor.close(ignored);
      return ParamError{"/api/socket_path", "\"" + cfg.socket_path + "\"",
                        "a path the daemon may create", "bind: " + ec.message()};
    }
    socket_file = file_id(cfg.socket_path);
    // Mode and group before listen(): nobody can connect to a socket that is not listening.
    auto access = set_socket_access(cfg.socket_path, cfg.socket_mode, cfg.socket_group);
    if (access) acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (!access || ec) {
      acceptor.close(ignored);
      remove_socket_file();
      if (!access) return access;
      return ParamError{"/api/socket_path", "\"" + cfg.socket_path + "\"",
                        "a path the daemon may listen on", "listen: " + ec.message()};
    }
    return true;
  }

  Result<bool> open_tcp() {
    // The config checks these too; the server holds to them whoever configured it.
    if (auto r = check_tcp_address(cfg.tcp_address, cfg.tcp_allow_remote); !r) return r;
    if (cfg.tcp_token.empty()) {
      return ParamError{"/api/tcp/token_file", "\"" + cfg.tcp_token_file + "\"",
                        "a token file (TCP needs a token)", "no token loaded"};
    }
    boost::system::error_code ec, ignored;
    const auto address = tcp_bind_address(cfg.tcp_address);
    if (!address) return address.error();
    const asio::ip::tcp::endpoint endpoint(address.value(), cfg.tcp_port);
    auto& acceptor = tcp_acceptor;
    acceptor.open(endpoint.protocol(), ec);
    if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(endpoint, ec);
    if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
      acceptor.close(ignored);
      return ParamError{"/api/tcp_port", std::to_string(cfg.tcp_port),
                        "a free port the daemon may bind",
                        cfg.tcp_address + ":" + std::to_string(cfg.tcp_port) + ": " + ec.message()};
    }
    return true;
  }

  /// Removes the socket file if it is still the one we bound (a successor may own the path).
  void remove_socket_file() {
    const FileId now = file_id(cfg.socket_path);
    if (socket_file.valid && now.valid && now.dev == socket_file.dev &&
        now.ino == socket_file.ino) {
      ::unlink(cfg.socket_path.c_str());
    }
    socket_file = {};
  }

  template <class Acceptor>
  void accept(Acceptor& acceptor, const char* kind) {
    acceptor.async_accept([this, &acceptor, kind, token = std::weak_ptr<int>(alive)](
                              const boost::system::error_code& ec,
                              typename Acceptor::protocol_type::socket peer) {
      if (token.expired() || ec == asio::error::operation_aborted || !acceptor.is_open()) return;
      if (ec) {
        // Out of descriptors or similar: say so and retry shortly rather than spin.
        report(0, ClientEvent::kError, std::string(kind) + " accept: " + ec.message());
        auto retry = std::make_shared<asio::steady_timer>(io, std::chrono::milliseconds(100));
        retry->async_wait([this, &acceptor, kind, token, retry](const boost::system::error_code&) {
          if (!token.expired() && acceptor.is_open()) accept(acceptor, kind);
        });
        return;
      }
      if constexpr (std::is_same_v<Acceptor, asio::ip::tcp::acceptor>) {
        boost::system::error_code ignored;
        peer.set_option(asio::ip::tcp::no_delay(true), ignored);
      }
      constexpr bool tcp = std::is_same_v<Acceptor, asio::ip::tcp::acceptor>;
      admit(Session::Socket(std::move(peer)), kind, tcp ? Transport::kTcp : Transport::kUnix);
      accept(acceptor, kind);
    });
  }

  void admit(Session::Socket socket, const char* kind, Transport transport) {
    if (sessions.size() >= cfg.max_clients) {
      refuse_client(std::move(socket));
      report(0, ClientEvent::kRefused,
             std::string(kind) + ": max_clients = " + std::to_string(cfg.max_clients) + " reached");
      return;
    }
    const std::uint64_t id = next_id++;
    auto s = std::make_shared<Session>(std::move(socket), id, cfg.max_line_bytes,
                                       cfg.send_queue_messages, *this, transport);
    sessions.emplace(id, s);
    report(id, ClientEvent::kConnected, kind);
    s->start();
  }

  /// One kServerFull error line (id null), then the close: the client learns why.
  void refuse_client(Session::Socket socket) {
    auto peer = std::make_shared<Session::Socket>(std::move(socket));
    auto text = std::make_shared<std::string>(
        to_line(error_reply(code::kServerFull,
                            "server full: max_clients = " + std::to_string(cfg.max_clients) +
                                " clients are connected; retry later",
                            nullptr, json{{"max_clients", cfg.max_clients}})) +
        "\n");
    asio::async_write(*peer, asio::buffer(*text),
                      [peer, text](const boost::system::error_code&, std::size_t) {
                        boost::system::error_code ignored;
                        peer->shutdown(Session::Socket::shutdown_both, ignored);
                        peer->close(ignored);
                      });
  }

  void close_all() {
    boost::system::error_code ignored;
    // The acceptors stay (closed): a completed accept still queued must find them.
    if (unix_acceptor.is_open()) {
      unix_acceptor.close(ignored);
      remove_socket_file();
    }
    tcp_acceptor.close(ignored);
    auto closing = std::move(sessions);
    sessions.clear();
    for (auto& [id, s] : closing)
      s->close(ClientEvent::kClosed, "server closing");
  }

  asio::io_context& io;
  ServerConfig cfg;
  Dispatcher dispatcher;
  std::function<json()> status_source;
  std::map<std::string, std::function<std::shared_ptr<const std::string>()>, std::less<>>
      shared_text;
  ClientEventCallback on_event;
  asio::local::stream_protocol::acceptor unix_acceptor;
  asio::ip::tcp::acceptor tcp_acceptor;
  FileId socket_file;
  std::map<std::uint64_t, std::shared_ptr<Session>> sessions;
  std::uint64_t next_id = 1;
  std::uint64_t dropped = 0;
  std::map<std::uint64_t, std::size_t> work_queued;  // per client: lines on the worker
  std::shared_ptr<int> alive =
      std::make_shared<int>(0);  // accept handlers outliving us see it gone
  // Last: stopped (joined) first, before anything its jobs use goes away.
  std::unique_ptr<Worker> worker;
};

Server::Server(asio::io_context& io, const ServerConfig& cfg)
    : impl_(std::make_unique<Impl>(io, cfg)) {
  impl_->add_builtins();
}

Server::~Server() {
  close();
}

void Server::add_method(const std::string& name, Handler h, MethodClass c) {
  impl_->dispatcher.add(name, std::move(h), c);
}

void Server::set_status_source(std::function<json()> source) {
  impl_->status_source = std::move(source);
}

void Server::add_shared_text(const std::string& name,
                             std::function<std::shared_ptr<const std::string>()> text) {
  impl_->shared_text[name] = std::move(text);
}

void Server::on_client_event(ClientEventCallback callback) {
  impl_->on_event = std::move(callback);
}

Result<bool> Server::listen() {
  if (impl_->unix_acceptor.is_open()) {
    return ParamError{"/api/socket_path", "\"" + impl_->cfg.socket_path + "\"",
                      "one listen() per server", "already listening"};
  }
  if (auto r = impl_->open_unix(); !r) return r;
  if (impl_->cfg.tcp_enabled) {
    if (auto r = impl_->open_tcp(); !r) {
      impl_->close_all();  // all or nothing
      return r;
    }
  }
  impl_->accept(impl_->unix_acceptor, "unix");
  if (impl_->tcp_acceptor.is_open()) impl_->accept(impl_->tcp_acceptor, "tcp");
  return true;
}

void Server::close() {
  impl_->close_all();
}

bool Server::post_work(std::function<void()> job) {
  return impl_->worker->post(std::move(job)) == PostResult::kQueued;
}

bool Server::stop_worker(std::chrono::milliseconds timeout) {
  return impl_->worker->stop(timeout);
}

std::string Server::handle_line(const std::string& line, CallContext& ctx) {
  return impl_->dispatcher.handle_line(line, ctx);
}

std::size_t Server::clients() const {
  return impl_->sessions.size();
}

std::uint64_t Server::dropped_clients() const {
  return impl_->dropped;
}

}  // namespace spmscan::rpc
