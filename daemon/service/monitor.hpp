// monitor.hpp: the API thread's watch on the engine — RT events logged, a 1 Hz stats line, STATUS=.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "engine/engine.hpp"
#include "service/notify.hpp"

namespace spmscan::service {

/// Drains Engine::poll_event() every 50 ms and logs each event (the RT thread never logs;
/// overruns are summed into one line a second),
/// keeps the service manager's STATUS= line current ("scanning frame 3", "fault: driver
/// error"), and logs one stats line a second while a scan runs: state, frame, line, overruns,
/// maximum wake latency and underruns.
class Monitor {
 public:
  /// A monitor of `engine` reporting through `notifier` (both outlive it).
  Monitor(boost::asio::io_context& io, engine::Engine& engine, Notifier& notifier);

  void start();  ///< starts the timers
  void stop();   ///< drains the last events and stops

 private:
  void tick();
  void drain();
  void log_stats(const engine::Status& s) const;
  void log_overruns();

  engine::Engine& engine_;
  Notifier& notifier_;
  boost::asio::steady_timer timer_;
  std::chrono::steady_clock::time_point next_stats_{};
  // Overruns can come every period: counted here, logged once a second.
  std::uint64_t overruns_ = 0, first_overrun_ = 0, last_overrun_ = 0;
  bool stopped_ = false;
};

/// The STATUS= text of a status ("idle", "scanning frame 3", "fault: driver error").
std::string status_text(const engine::Status& s);

}  // namespace spmscan::service
