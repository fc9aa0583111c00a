// notify.hpp: the systemd notify protocol — READY=1, WATCHDOG=1 on the engine's heartbeat, STATUS=.
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

namespace spmscan::service {

/// Talks to the service manager through libsystemd's sd_notify (the NOTIFY_SOCKET datagram
/// protocol). It asks the engine only through two probes, so it can be tested alone: READY=1
/// once ready() holds (the first RT period with the driver active), then WATCHDOG=1 every half
/// of WATCHDOG_USEC (when sd_watchdog_enabled) but only while alive() holds — a stalled RT
/// thread stops the pings and systemd's WatchdogSec= restarts the daemon. The pings run on the
/// API thread's io_context, the control path itself: they stop when it is stuck, and only then,
/// since no request's validation, fit or file I/O runs on it (those run on the request worker,
/// whose long jobs the watchdog rightly ignores). Without NOTIFY_SOCKET it does nothing at all.
class Notifier {
 public:
  /// A notifier asking `ready` and `alive` (called on the io_context's thread).
  Notifier(boost::asio::io_context& io, std::function<bool()> ready, std::function<bool()> alive);

  /// Starts waiting for ready() (polled every 10 ms); READY=1 and the watchdog follow.
  void start();
  /// STATUS=text, sent when it differs from the last one ("scanning frame 3", "fault: …").
  void status(const std::string& text);
  /// STOPPING=1: the shutdown ramp starts. The watchdog goes on pinging while alive(), since
  /// the ramp to park may take longer than WatchdogSec.
  void stopping();

  bool enabled() const { return enabled_; }  ///< NOTIFY_SOCKET was set at construction
  /// The ping period (half of WATCHDOG_USEC); zero when the watchdog is off.
  std::chrono::microseconds watchdog_period() const { return watchdog_period_; }
  bool readied() const { return readied_; }  ///< READY=1 was sent

 private:
  void poll_ready();
  void ping();
  void send(const std::string& assignments);

  boost::asio::steady_timer ready_timer_, watchdog_timer_;
  std::function<bool()> ready_, alive_;
  bool enabled_ = false;
  bool readied_ = false;
  bool withheld_ = false;     // the last tick found the engine not alive
  bool send_failed_ = false;  // the last sd_notify failed (warned once)
  std::chrono::microseconds watchdog_period_{0};
  std::string last_status_;
};

}  // namespace spmscan::service
