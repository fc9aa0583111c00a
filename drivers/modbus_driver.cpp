// modbus_driver.cpp: the Modbus driver's life cycle, its RT side (a copy into the ring) and its
// I/O thread (paced set-point writes, fault latching, reconnection with backoff, status bits).
#include "drivers/modbus_driver.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <ctime>

#include "model/param_check.hpp"
#include "rt/clock.hpp"

namespace spmscan {
namespace {

using modbus::LinkError;
using rt::now_ns;

constexpr std::int64_t kIdlePollNs = 200'000;  // the I/O thread looks at an empty ring this often
constexpr DriverFaultKind kStatusFault[modbus::kStatusKinds] = {
    DriverFaultKind::kDeviceFault,      // the amplifier enable dropped: nothing is driven
    DriverFaultKind::kOverTemperature,  // still driven: the engine parks it
    DriverFaultKind::kLinkLost,         // the module's watchdog fired: it holds its safe value
};

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// The channels a fault of this kind leaves reachable: only over temperature keeps the module
// listening; a lost link, a fired watchdog or a dropped enable leave nothing the driver drives.
ChannelMask reachable_after(DriverFaultKind k) {
  return k == DriverFaultKind::kOverTemperature ? kAllChannels : ChannelMask{0};
}

}  // namespace

ModbusDriver::~ModbusDriver() {
  deactivate();
}

Result<DriverInfo> ModbusDriver::configure(const nlohmann::json& options, double sample_rate_hz) {
  if (active_.load())
    return ParamError{"driver", "modbus (active)", "an inactive driver", "deactivate first"};
  auto c = modbus::read_config(options, sample_rate_hz);
  if (!c) return c.error();
  config_ = c.value();
  sample_rate_hz_ = sample_rate_hz;
  ring_ = std::make_unique<rt::SpscRing<SetPoint>>(config_.fifo_samples);
  configured_ = true;
  return modbus::info(config_);
}

DriverCode ModbusDriver::activate() {
  if (active_.load()) return DriverCode::kOk;
  std::lock_guard lock(status_mutex_);
  status_ = {};
  if (!configured_) {
    status_.last_error = "modbus: activate() before configure()";
    return DriverCode::kDeviceError;
  }
  link_ = std::make_unique<modbus::Link>(config_);
  LinkError e;
  if (!link_->connect(&e) ||
      (config_.read_back && !link_->read_setpoints(&status_.read_back, &e))) {
    status_.last_error = "modbus: " + e.text;
    link_.reset();
    return DriverCode::kDeviceError;
  }
  status_.connected = true;
  status_.has_read_back = config_.read_back;
  rtt_s_.assign(kRttWindow, 0.0f);
  rtt_count_ = 0;
  accepted_.store(0);
  done_.store(0);
  pending_.store(0);
  rt_error_.store(nullptr);
  stop_.store(false);
  paced_ = false;
  dry_ = true;
  next_status_ns_ = 0;
  thread_ = std::thread([this] { run(); });
  active_.store(true, std::memory_order_release);
  return DriverCode::kOk;
}

bool ModbusDriver::read_back(std::array<double, kChannels>* volts) {
  std::lock_guard lock(status_mutex_);
  if (!status_.has_read_back) return false;
  *volts = status_.read_back;
  return true;
}

DriverCode ModbusDriver::write(const OutputBlock& block) noexcept {
  if (!active_.load(std::memory_order_acquire)) return DriverCode::kNotActive;
  if (block.sample_rate_hz > config_.update_rate_hz) return DriverCode::kRateTooHigh;
  const std::size_t n = block.volts[0].size();
  if (block.volts[1].size() != n || block.volts[2].size() != n) {
    rt_error_.store("write(): the spans of a block differ in length", std::memory_order_relaxed);
    return DriverCode::kDeviceError;
  }
  const bool ok = ring_->try_emplace_n(n, [&](std::size_t i) {
    return SetPoint{block.first_sample + i,
                    {block.volts[0][i], block.volts[1][i], block.volts[2][i]}};
  });
  if (!ok) return DriverCode::kQueueFull;
  accepted_.fetch_add(n, std::memory_order_relaxed);
  return DriverCode::kOk;
}

std::uint32_t ModbusDriver::queued_samples() const noexcept {
  const std::uint64_t a = accepted_.load(std::memory_order_relaxed);
  const std::uint64_t d = done_.load(std::memory_order_relaxed);
  return a > d ? static_cast<std::uint32_t>(a - d) : 0;
}

bool ModbusDriver::poll_fault(DriverFault* fault) noexcept {
  const std::uint32_t p = pending_.load(std::memory_order_acquire);
  if (p == 0) return false;
  const unsigned bit = static_cast<unsigned>(std::countr_zero(p));
  pending_.fetch_and(~(1u << bit), std::memory_order_acq_rel);
  fault->kind = static_cast<DriverFaultKind>(bit);
  fault->reachable = reachable_after(fault->kind);
  fault->sample = fault_sample_.load(std::memory_order_relaxed);
  return true;
}

DriverCode ModbusDriver::deactivate() {
  if (!active_.exchange(false)) return DriverCode::kOk;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  link_.reset();
  std::lock_guard lock(status_mutex_);
  status_.connected = false;
  return DriverCode::kOk;
}

std::string ModbusDriver::last_error() const {
  if (const char* rt = rt_error_.load(std::memory_order_relaxed))
    return std::string("modbus: ") + rt;
  std::lock_guard lock(status_mutex_);
  return status_.last_error;
}

ModbusLinkStatus ModbusDriver::link_status() const {
  std::lock_guard lock(status_mutex_);
  return status_;
}

double ModbusDriver::round_trip_quantile(double q) const {
  std::vector<float> v;
  {
    std::lock_guard lock(status_mutex_);
    v.assign(rtt_s_.begin(), rtt_s_.begin() + std::min(rtt_count_, kRttWindow));
  }
  if (v.empty()) return 0.0;
  const auto k =
      static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

void ModbusDriver::raise(DriverFaultKind kind, std::uint64_t sample) noexcept {
  fault_sample_.store(sample, std::memory_order_relaxed);
  pending_.fetch_or(1u << static_cast<unsigned>(kind), std::memory_order_release);
}

// A failed request: an exception reply latches a device fault (the link stays); a link error
// latches link lost, closes the link and starts the reconnection. Nothing more is written.
void ModbusDriver::fail(const LinkError& e, std::uint64_t sample) {
  const bool link = e.exception == 0;
  {
    std::lock_guard lock(status_mutex_);
    status_.latched = true;
    status_.last_error = "modbus: " + e.text;
    if (link) {
      ++status_.losses;
      status_.connected = false;
      status_.attempts = 0;
      status_.backoff_s = config_.reconnect_initial_s;
      status_.last_error += " — link lost at sample " + std::to_string(sample) +
                            ": every channel unreachable, the module's comms watchdog holds its "
                            "safe value; reconnecting";
    } else {
      status_.last_error += " — set-point writes stopped at sample " + std::to_string(sample);
    }
  }
  if (link) {
    link_->close();
    next_attempt_ns_ = now_ns() + static_cast<std::int64_t>(config_.reconnect_initial_s * 1e9);
  }
  raise(link ? DriverFaultKind::kLinkLost : DriverFaultKind::kDeviceFault, sample);
}

bool ModbusDriver::reconnect_step() {
  if (now_ns() < next_attempt_ns_) return false;
  LinkError e;
  std::array<double, kChannels> v{};
  const bool ok = link_->connect(&e) && (!config_.read_back || link_->read_setpoints(&v, &e));
  std::lock_guard lock(status_mutex_);
  ++status_.attempts;
  if (!ok) {
    link_->close();
    const double wait = status_.backoff_s;
    status_.backoff_s = std::min(2.0 * wait, config_.reconnect_max_s);
    next_attempt_ns_ = now_ns() + static_cast<std::int64_t>(wait * 1e9);
    status_.last_error = "modbus: link lost, reconnection attempt " +
                         std::to_string(status_.attempts) + " failed (" + e.text + "); next in " +
                         check::num(wait) + " s";
    return false;
  }
  ++status_.reconnects;
  status_.connected = true;
  status_.has_read_back = config_.read_back;
  if (config_.read_back) status_.read_back = v;
  status_.last_error = "modbus: reconnected to " + link_->where() + " after " +
                       std::to_string(status_.attempts) +
                       " attempt(s); set-points read back; writes resume after the next "
                       "activate (the engine ramps from the read-back)";
  return true;
}

void ModbusDriver::discard_queue() {
  SetPoint p;
  while (ring_->try_pop(p))
    done_.fetch_add(1, std::memory_order_relaxed);
}

void ModbusDriver::write_next(const SetPoint& p) {
  const auto period = static_cast<std::int64_t>(1e9 / sample_rate_hz_);
  std::int64_t now = now_ns();
  std::int64_t due = t0_ns_ + static_cast<std::int64_t>(p.sample - k0_) * period;
  // Restart the schedule at the first sample, or when the queue ran dry and this sample came
  // late (the producer's gap). A slow reply only delays: the samples after it catch up.
  if (!paced_ || p.sample < k0_ || (dry_ && due < now - period)) {
    if (paced_) {
      std::lock_guard lock(status_mutex_);
      ++status_.late;
    }
    paced_ = true;
    t0_ns_ = now;
    k0_ = p.sample;
    due = now;
  }
  dry_ = false;
  if (due > now) sleep_until_ns(due);
  LinkError e;
  const std::int64_t t = now_ns();
  if (!link_->write(p.volts, &e)) {
    fail(e, p.sample);
  } else {
    const auto rtt = static_cast<float>(static_cast<double>(now_ns() - t) * 1e-9);
    std::lock_guard lock(status_mutex_);
    ++status_.written;
    rtt_s_[rtt_count_++ % kRttWindow] = rtt;
  }
  done_.fetch_add(1, std::memory_order_relaxed);
}

void ModbusDriver::poll_status() {
  bool any = false;
  for (const auto& s : config_.status)
    any = any || s.used;
  const std::int64_t now = now_ns();
  if (!any || now < next_status_ns_) return;
  next_status_ns_ = now + static_cast<std::int64_t>(1e9 / config_.status_poll_hz);
  std::array<int, modbus::kStatusKinds> bits{};
  LinkError e;
  if (!link_->read_status(&bits, &e)) {
    fail(e, done_.load());
    return;
  }
  std::lock_guard lock(status_mutex_);
  for (int k = 0; k < modbus::kStatusKinds; ++k) {
    const auto& s = config_.status[k];
    const bool was = status_.status_bits[k] == s.fault_when && s.used;
    status_.status_bits[k] = bits[k];
    if (s.used && bits[k] == s.fault_when && !was) raise(kStatusFault[k], done_.load());
  }
}

void ModbusDriver::run() {
  {
    std::lock_guard lock(status_mutex_);  // the bits' no-fault values until the first read
    for (int k = 0; k < modbus::kStatusKinds; ++k)
      status_.status_bits[k] = 1 - config_.status[k].fault_when;
  }
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    bool latched;
    {
      std::lock_guard lock(status_mutex_);
      latched = status_.latched;
    }
    if (latched) {
      discard_queue();
      if (stopping) break;
      if (!link_->connected()) reconnect_step();
      sleep_until_ns(now_ns() + kIdlePollNs);
      continue;
    }
    SetPoint p;
    if (ring_->try_pop(p)) {
      write_next(p);
    } else if (stopping) {
      break;
    } else {
      dry_ = true;
      sleep_until_ns(now_ns() + kIdlePollNs);
    }
    if (link_->connected()) poll_status();
  }
}

}  // namespace spmscan
