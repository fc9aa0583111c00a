// notify.cpp: the systemd notify protocol — READY=1, WATCHDOG=1 on the engine's heartbeat, STATUS=.
#include "service/notify.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <utility>

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

namespace spmscan::service {

namespace {
constexpr auto kReadyPoll = std::chrono::milliseconds(10);
}  // namespace

Notifier::Notifier(boost::asio::io_context& io, std::function<bool()> ready,
                   std::function<bool()> alive)
    : ready_timer_(io),
      watchdog_timer_(io),
      ready_(std::move(ready)),
      alive_(std::move(alive)),
      enabled_(std::getenv("NOTIFY_SOCKET") != nullptr) {
  std::uint64_t usec = 0;
  // > 0 only when WATCHDOG_USEC is set (and WATCHDOG_PID, if set, is ours).
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_period_ = std::chrono::microseconds(usec / 2);
  }
}

void Notifier::start() {
  if (!enabled_) return;
  poll_ready();
}

void Notifier::poll_ready() {
  if (ready_()) {
    send("READY=1");
    readied_ = true;
    if (watchdog_period_.count() > 0) {
      spdlog::info("systemd watchdog: WATCHDOG=1 every {} ms while the RT heartbeat advances",
                   watchdog_period_.count() / 1000);
      ping();
    }
    return;
  }
  ready_timer_.expires_after(kReadyPoll);
  ready_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) poll_ready();
  });
}

void Notifier::ping() {
  if (alive_()) {
    if (withheld_) spdlog::info("RT heartbeat advances again: WATCHDOG=1 resumed");
    withheld_ = false;
    send("WATCHDOG=1");
  } else if (!withheld_) {
    withheld_ = true;
    spdlog::error("RT heartbeat stalled: WATCHDOG=1 withheld, systemd's WatchdogSec= will act");
  }
  watchdog_timer_.expires_after(watchdog_period_);
  watchdog_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) ping();
  });
}

void Notifier::status(const std::string& text) {
  if (!enabled_ || text == last_status_) return;
  last_status_ = text;
  send("STATUS=" + text);
}

void Notifier::stopping() {
  if (!enabled_) return;
  ready_timer_.cancel();
  send("STOPPING=1");
}

void Notifier::send(const std::string& assignments) {
  const int r = sd_notify(0, assignments.c_str());
  // Said once: a broken NOTIFY_SOCKET would otherwise log at every watchdog period.
  if (r < 0 && !send_failed_) spdlog::warn("sd_notify({}): {}", assignments, std::strerror(-r));
  send_failed_ = r < 0;
}

}  // namespace spmscan::service
