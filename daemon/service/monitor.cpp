// monitor.cpp: the API thread's watch on the engine — RT events logged, a 1 Hz stats line, STATUS=.
#include "service/monitor.hpp"

#include <cstdint>

#include <spdlog/spdlog.h>

namespace spmscan::service {

namespace {
constexpr auto kDrainPeriod = std::chrono::milliseconds(50);
constexpr auto kStatsPeriod = std::chrono::seconds(1);

bool scan_running(engine::State s) {
  return s == engine::State::kCorrecting || s == engine::State::kApproach ||
         s == engine::State::kScanning || s == engine::State::kPaused;
}
}  // namespace

std::string status_text(const engine::Status& s) {
  if (s.state == engine::State::kFault) return std::string("fault: ") + engine::fault_text(s.fault);
  if (s.state == engine::State::kScanning) return "scanning frame " + std::to_string(s.frame);
  return engine::state_name(s.state);
}

Monitor::Monitor(boost::asio::io_context& io, engine::Engine& engine, Notifier& notifier)
    : engine_(engine), notifier_(notifier), timer_(io) {}

void Monitor::start() {
  next_stats_ = std::chrono::steady_clock::now() + kStatsPeriod;
  tick();
}

void Monitor::stop() {
  stopped_ = true;
  timer_.cancel();
  drain();
  log_overruns();
}

void Monitor::tick() {
  drain();
  const engine::Status s = engine_.status();
  notifier_.status(status_text(s));
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_stats_) {
    log_overruns();
    if (scan_running(s.state)) log_stats(s);
    next_stats_ = now + kStatsPeriod;
  }
  timer_.expires_after(kDrainPeriod);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopped_) tick();
  });
}

void Monitor::drain() {
  using Kind = engine::Engine::Event::Kind;
  engine::Engine::Event e{};
  while (engine_.poll_event(&e)) {
    switch (e.kind) {
      case Kind::kStateChanged:
        spdlog::info("engine: {} (frame {}, period {})", engine::state_name(e.state), e.frame,
                     e.heartbeat);
        break;
      case Kind::kFaultLatched:
        spdlog::error(
            "engine: fault latched: {} (period {}); outputs ramp to park, fault.reset "
            "clears it",
            engine::fault_text(e.fault), e.heartbeat);
        if (e.fault == engine::Fault::kDriverError)
          spdlog::error("engine: the driver says: {}", engine_.driver_error());
        break;
      case Kind::kFrameDone:
        spdlog::info("engine: frame {} done", e.frame);
        break;
      case Kind::kOverrun:
        if (overruns_++ == 0) first_overrun_ = e.heartbeat;
        last_overrun_ = e.heartbeat;
        break;
    }
  }
}

void Monitor::log_overruns() {
  if (overruns_ == 0) return;
  spdlog::warn("engine: {} RT period overrun(s), periods {} … {} (skipped, never bursted)",
               overruns_, first_overrun_, last_overrun_);
  overruns_ = 0;
}

void Monitor::log_stats(const engine::Status& s) const {
  spdlog::info(
      "stats: {} frame {} line {} ({:.0f} %), overruns {}, max wake latency {} us, "
      "underrun samples {}",
      engine::state_name(s.state), s.frame, s.line, s.frame_progress * 100, s.overruns,
      s.wake_latency_max_us, s.underrun_samples);
}

}  // namespace spmscan::service
