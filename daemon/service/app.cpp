// app.cpp: spmscand itself — config, driver, engine, API methods, socket, signals and systemd.
#include "service/app.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pthread.h>

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "api/data_dir.hpp"
#include "api/methods.hpp"
#include "api/persistence.hpp"
#include "api/state_lock.hpp"
#include "config/config.hpp"
#include "drivers/driver.hpp"
#include "engine/engine.hpp"
#include "rpc/auth.hpp"
#include "rpc/server.hpp"
#include "service/args.hpp"
#include "service/last_run.hpp"
#include "service/logging.hpp"
#include "service/monitor.hpp"
#include "service/notify.hpp"
#include "service/privileges.hpp"
#include "service/signals.hpp"

namespace spmscan::service {

namespace {

constexpr const char* kVersion = SPMSCAN_VERSION;  // the CMake project version
/// The longest the shutdown ramp to park may take before the engine is stopped regardless.
constexpr double kParkTimeoutS = 5.0;
/// After park, how long the exit waits for a request still running on the worker (a fit);
/// beyond it the daemon exits without waiting (outputs parked, engine stopped, files atomic).
constexpr auto kWorkerJoinTimeout = std::chrono::seconds(2);

void log_rt_report(const engine::RtReport& rt) {
  if (rt.sched_fifo) {
    spdlog::info("real time: SCHED_FIFO granted");
  } else {
    spdlog::warn("real time: SCHED_FIFO refused: {}; running without it", rt.sched_reason);
  }
  if (rt.memory_locked) {
    spdlog::info("real time: memory locked (mlockall)");
  } else {
    spdlog::warn("real time: mlockall refused: {}; running without it", rt.memory_reason);
  }
}

void log_client_event(std::uint64_t id, rpc::ClientEvent event, const std::string& detail) {
  switch (event) {
    case rpc::ClientEvent::kConnected:
    case rpc::ClientEvent::kClosed:
      spdlog::debug("api: client {} {} ({})", id, rpc::client_event_name(event), detail);
      break;
    default:
      spdlog::warn("api: client {} {}: {}", id, rpc::client_event_name(event), detail);
  }
}

/// Starts the engine with the service's signals blocked, so that the RT thread (and any driver
/// thread) inherits a mask that keeps them on the API thread.
Result<engine::RtReport> start_engine(engine::Engine& e) {
  sigset_t service_signals, previous;
  sigemptyset(&service_signals);
  for (int s : {SIGTERM, SIGINT, SIGHUP})
    sigaddset(&service_signals, s);
  pthread_sigmask(SIG_BLOCK, &service_signals, &previous);
  auto report = e.start();
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return report;
}

/// The running daemon: what main owns, and the stop and reload sequences.
class Daemon {
 public:
  Daemon(const Args& args, config::DaemonConfig& cfg, engine::Engine& engine,
         api::Persistence& persistence)
      : args_(args),
        cfg_(cfg),
        engine_(engine),
        server_(io_, cfg.api),
        ctx_{engine, cfg, persistence},
        notifier_(
            io_, [&engine] { return engine.ready(); }, [&engine] { return engine.alive(); }),
        monitor_(io_, engine, notifier_),
        signals_(
            io_, [this](int signal) { stop(signal); }, [this] { reload(); }),
        park_timer_(io_) {
    ctx_.version = kVersion;
    ctx_.warn = [](const std::string& w) { spdlog::warn("{}", w); };
  }

  /// Registers the methods, listens, starts the engine, drops to `identity` when given, and
  /// serves until stopped.
  int run(const std::optional<Identity>& identity) {
    if (auto r =
            api::DataDir(cfg_.data_dir)
                .create(identity ? identity->uid : uid_t(-1), identity ? identity->gid : gid_t(-1));
        !r) {
      spdlog::error("data_dir: {}", r.error().message());
      return exit_code::kFailure;
    }
    api::register_methods(server_, ctx_);
    server_.on_client_event(log_client_event);
    if (auto r = server_.listen(); !r) {
      spdlog::error("api: {}", r.error().message());
      return exit_code::kFailure;
    }
    spdlog::info("api: listening on {}{}", cfg_.api.socket_path,
                 cfg_.api.tcp_enabled
                     ? " and tcp " + cfg_.api.tcp_address + ":" + std::to_string(cfg_.api.tcp_port)
                     : std::string());
    if (cfg_.api.tcp_enabled && !rpc::is_loopback_address(cfg_.api.tcp_address)) {
      spdlog::warn(
          "api: tcp {} is not a loopback address: reachable from the network "
          "(api.tcp.allow_remote is true; auth.login with the token is required)",
          cfg_.api.tcp_address);
    }
    auto rt = start_engine(engine_);
    if (!rt) {
      spdlog::error("engine: cannot start: {}", rt.error().message());
      server_.close();
      return exit_code::kFailure;
    }
    log_rt_report(rt.value());
    if (identity) {  // real time, memory lock and sockets are ours: give up root for good
      std::string note;
      if (auto r = drop_privileges(*identity, rt.value().memory_locked, &note); !r) {
        spdlog::error("privileges: {}", r.error().message());
        engine_.shutdown(1.0);
        server_.close();
        return exit_code::kFailure;
      }
      if (!note.empty()) spdlog::warn("privileges: {}", note);
      spdlog::info("privileges: running as {} (uid {}, gid {})", identity->user, identity->uid,
                   identity->gid);
    }
    notifier_.start();
    monitor_.start();
    io_.run();
    // The worker touches ctx_ and the engine: it ends before they go.
    if (!server_.stop_worker(kWorkerJoinTimeout)) {
      spdlog::warn("exit: a request still runs on the worker after {} s; exiting without it",
                   std::chrono::duration<double>(kWorkerJoinTimeout).count());
      spdlog::shutdown();
      std::_Exit(exit_code::kOk);  // no destructors: the worker still uses them
    }
    return exit_code::kOk;
  }

 private:
  /// SIGTERM/SIGINT: STOPPING=1, no more requests, ramp to park at once — never behind a
  /// request on the worker (the io_context keeps running, so the watchdog and the event log go
  /// on) — then stop the engine and leave run(), which joins the worker.
  void stop(int signal) {
    if (stopping_) {
      spdlog::info("{}: already parking", strsignal(signal));
      return;
    }
    stopping_ = true;
    spdlog::info("{}: parking the outputs, then exiting", strsignal(signal));
    notifier_.stopping();
    notifier_.status("stopping: parking the outputs");
    server_.close();
    if (auto r = engine_.scan_stop(); !r) spdlog::debug("park: {}", r.error().message());
    park_deadline_ = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(kParkTimeoutS));
    await_park();
  }

  void await_park() {
    const engine::Status s = engine_.status();
    const bool settled =
        s.parked && (s.state == engine::State::kIdle || s.state == engine::State::kFault);
    const auto now = std::chrono::steady_clock::now();
    if (!settled && now < park_deadline_) {
      park_timer_.expires_after(std::chrono::milliseconds(10));
      park_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec) await_park();
      });
      return;
    }
    if (!settled) spdlog::warn("park: not parked after {} s; stopping the engine", kParkTimeoutS);
    engine_.shutdown(1.0);  // parked already: returns at once
    monitor_.stop();
    signals_.cancel();
    spdlog::info("stopped: outputs parked");
    io_.stop();
  }

  /// SIGHUP: reload the same config file and reapply it through the API layer, on the request
  /// worker (in turn with the work methods, which read the config; the reload's range check
  /// must not hold up the API thread); a config that fails to load or that the engine refuses
  /// changes nothing.
  void reload() {
    if (stopping_) return;
    if (!server_.post_work([this] { reload_now(); })) {
      spdlog::error("SIGHUP: reload refused: the request queue is full; send SIGHUP again");
    }
  }

  void reload_now() {
    const std::string source = args_.config_path.empty() ? "(embedded default)" : args_.config_path;
    spdlog::info("SIGHUP: reloading the config from {}", source);
    auto fresh = config::load(args_.config_path);
    if (!fresh) {
      spdlog::error("reload refused, keeping the running config: {}: {}", source,
                    fresh.error().message());
      return;
    }
    if (auto r = api::reload(ctx_, fresh.value()); !r) {
      spdlog::error("reload refused, keeping the running config: {}", r.error().message());
      return;
    }
    if (args_.log_level.empty()) set_log_level(cfg_.log_level);
    spdlog::info("config reloaded: limits, profiles and defaults reapplied");
  }

  const Args& args_;
  config::DaemonConfig& cfg_;
  engine::Engine& engine_;
  boost::asio::io_context io_;
  rpc::Server server_;
  api::Context ctx_;
  Notifier notifier_;
  Monitor monitor_;
  Signals signals_;
  boost::asio::steady_timer park_timer_;
  std::chrono::steady_clock::time_point park_deadline_{};
  bool stopping_ = false;
};

/// Logs a refusal at start-up and returns its exit status.
int refuse(int status, const std::string& text) {
  spdlog::error("{}", text);
  return status;
}

}  // namespace

int run(int argc, char** argv) {
  // A file beyond RLIMIT_FSIZE (systemd LimitFSIZE=) must fail the write (EFBIG, reported as
  // save_error), not kill the daemon with the outputs live.
  std::signal(SIGXFSZ, SIG_IGN);
  const Args args = parse_args(std::vector<std::string>(argv + 1, argv + argc));
  if (!args.error.empty()) {
    std::cerr << "spmscand: " << args.error << "\n" << usage();
    return exit_code::kConfig;
  }
  if (args.help) {
    std::cout << usage();
    return exit_code::kOk;
  }
  if (args.version) {
    std::cout << "spmscand " << kVersion << "\n";
    return exit_code::kOk;
  }
  if (auto r = setup_logging(args.log_level.empty() ? "info" : args.log_level, "--log-level"); !r) {
    std::cerr << "spmscand: " << r.error().message() << "\n";
    return exit_code::kConfig;
  }

  auto loaded = config::load(args.config_path);
  const std::string source = args.config_path.empty() ? "(embedded default)" : args.config_path;
  if (!loaded)
    return refuse(exit_code::kConfig, "config " + source + ": " + loaded.error().message());
  config::DaemonConfig cfg = std::move(loaded.value());
  if (args.log_level.empty()) set_log_level(cfg.log_level);
  spdlog::info("spmscand {}: config {}, driver {}", kVersion, cfg.source, cfg.driver);
  // One daemon per state directory (two would overwrite each other's tunables.json).
  api::StateLock state_lock;
  if (!args.check_config) {
    state_lock = api::StateLock::acquire(cfg.state_dir);
    if (state_lock.outcome() == api::StateLock::Outcome::kHeld)
      return refuse(exit_code::kConfig, state_lock.message());
    if (state_lock.outcome() == api::StateLock::Outcome::kUnavailable)
      spdlog::warn("state: {}", state_lock.message());
  }

  std::unique_ptr<Driver> driver = make_driver(cfg.driver);
  if (!driver) {
    return refuse(exit_code::kConfig, "config " + source + ": /driver/name = \"" + cfg.driver +
                                          "\" is invalid: allowed one of " + driver_names());
  }
  auto info = driver->configure(cfg.driver_options, cfg.setup.sample_rate_hz);
  if (!info) return refuse(exit_code::kConfig, "config " + source + ": " + info.error().message());

  // --check-config leaves the state directory alone (loading it may set a corrupt file aside).
  api::Persistence persistence(cfg.state_dir);
  std::vector<std::string> warnings;
  if (!args.check_config) persistence.load(&warnings);
  const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
  for (const auto& w : warnings)
    spdlog::warn("tunables: {}", w);

  // The RT thread persists its outputs here; the previous run's record is read at make().
  if (!args.check_config)
    cfg.setup.output_page_path = cfg.state_dir + "/" + engine::kOutputPageFile;
  auto made = engine::Engine::make(cfg.setup, *driver, info.value(), initial, cfg.hard_limits);
  if (!made && persistence.tunables().size() > 0) {
    // The persisted tunables no longer fit this config: start from its defaults instead.
    spdlog::warn("tunables in {} refused ({}); starting from the config's defaults",
                 persistence.path(), made.error().message());
    made = engine::Engine::make(cfg.setup, *driver, info.value(), cfg.defaults, cfg.hard_limits);
  }
  if (!made) return refuse(exit_code::kConfig, "config " + source + ": " + made.error().message());
  std::optional<Identity> identity;
  if (!cfg.run_as_user.empty()) {
    auto who = lookup_identity(cfg.run_as_user, cfg.run_as_group);
    if (!who) return refuse(exit_code::kConfig, "config " + source + ": " + who.error().message());
    identity = who.value();
  }
  if (args.check_config) {
    std::cout << "spmscand: config " << cfg.source << " is valid (driver " << cfg.driver << ", "
              << cfg.setup.sample_rate_hz << " samples/s)\n";
    return exit_code::kOk;
  }

  std::unique_ptr<engine::Engine> engine = std::move(made.value());
  resume_from_last_run(*engine);  // an unclean stop is logged; its outputs ramp to park
  Daemon daemon(args, cfg, *engine, persistence);
  return daemon.run(identity);
}

}  // namespace spmscan::service
