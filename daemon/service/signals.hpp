// signals.hpp: SIGTERM/SIGINT (stop: park, exit 0) and SIGHUP (reload the config) on the
// io_context.
#pragma once

#include <functional>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

namespace spmscan::service {

/// Delivers the service's signals as calls on the API thread (boost::asio::signal_set, so no
/// work runs in a signal handler): SIGTERM and SIGINT call on_stop with the signal's number,
/// SIGHUP calls on_reload.
class Signals {
 public:
  /// Catches the signals from now on.
  Signals(boost::asio::io_context& io, std::function<void(int signal)> on_stop,
          std::function<void()> on_reload);
  void cancel();  ///< stops catching (the io_context can then run out of work)

 private:
  void wait();

  boost::asio::signal_set set_;
  std::function<void(int)> on_stop_;
  std::function<void()> on_reload_;
};

}  // namespace spmscan::service
