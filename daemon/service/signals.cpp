// signals.cpp: SIGTERM/SIGINT (stop: park, exit 0) and SIGHUP (reload the config) on the
// io_context.
#include "service/signals.hpp"

#include <csignal>
#include <utility>

namespace spmscan::service {

Signals::Signals(boost::asio::io_context& io, std::function<void(int)> on_stop,
                 std::function<void()> on_reload)
    : set_(io, SIGTERM, SIGINT, SIGHUP),
      on_stop_(std::move(on_stop)),
      on_reload_(std::move(on_reload)) {
  wait();
}

void Signals::cancel() {
  boost::system::error_code ignored;
  set_.cancel(ignored);
}

void Signals::wait() {
  set_.async_wait([this](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    if (signal == SIGHUP) {
      on_reload_();
    } else {
      on_stop_(signal);
    }
    wait();
  });
}

}  // namespace spmscan::service
