// io_queue.cpp: the I/O thread that drains the record ring into a blocking sink.
#include "drivers/io_queue.hpp"

#include <chrono>
#include <limits>

namespace spmscan {
namespace {

// How often the I/O thread looks for records: long enough to batch writes, short enough that
// a ring of a few thousand records at 1 MS/s does not fill between looks.
constexpr std::chrono::milliseconds kPollPeriod{1};

}  // namespace

IoQueue::IoQueue(std::size_t capacity, std::size_t batch)
    : ring_(capacity), batch_(batch < 1 ? 1 : batch) {}

IoQueue::~IoQueue() {
  stop();
}

void IoQueue::start(std::unique_ptr<RecordSink> sink) {
  stop();
  sink_ = std::move(sink);
  {
    std::lock_guard lock(error_mutex_);
    error_.clear();
  }
  failed_.store(false, std::memory_order_release);
  stop_.store(false, std::memory_order_release);
  accepted_.store(0, std::memory_order_relaxed);
  refused_.store(0, std::memory_order_relaxed);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

DriverCode IoQueue::stop() {
  if (!thread_.joinable()) return failed() ? DriverCode::kDeviceError : DriverCode::kOk;
  {
    std::lock_guard lock(wake_mutex_);
    stop_.store(true, std::memory_order_release);
  }
  wake_.notify_one();
  thread_.join();
  running_.store(false, std::memory_order_release);
  sink_.reset();
  return failed() ? DriverCode::kDeviceError : DriverCode::kOk;
}

DriverCode IoQueue::try_submit(const OutputBlock& block, std::span<const double> true_x,
                               std::span<const double> true_y) noexcept {
  if (!running_.load(std::memory_order_acquire)) return DriverCode::kNotActive;
  if (failed_.load(std::memory_order_acquire)) return DriverCode::kDeviceError;
  const std::size_t n = block.volts[0].size();
  const bool has_true = !true_x.empty();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const bool ok = ring_.try_emplace_n(n, [&](std::size_t i) {
    Record r;
    r.sample = block.first_sample + i;
    r.x_V = block.volts[0][i];
    r.y_V = block.volts[1][i];
    r.z_V = block.volts[2][i];
    r.target_x_nm = block.target_x_nm[i];
    r.target_y_nm = block.target_y_nm[i];
    r.true_x_nm = has_true ? true_x[i] : kNaN;
    r.true_y_nm = has_true ? true_y[i] : kNaN;
    r.line = block.tags[i].line;
    r.pixel = block.tags[i].pixel;
    r.flags = block.tags[i].flags;
    r.enable = block.amplifier_enable ? 1 : 0;
    return r;
  });
  (ok ? accepted_ : refused_).fetch_add(n, std::memory_order_relaxed);
  return ok ? DriverCode::kOk : DriverCode::kQueueFull;
}

std::string IoQueue::last_error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

void IoQueue::latch(const std::string& why) {
  {
    std::lock_guard lock(error_mutex_);
    error_ = why;
  }
  failed_.store(true, std::memory_order_release);
}

void IoQueue::run() {
  for (;;) {
    // Read the stop flag before draining: once it is seen, the producer has stopped, so one
    // more drain that finds the ring empty has written everything.
    const bool stopping = stop_.load(std::memory_order_acquire);
    std::size_t total = 0;
    for (std::size_t n; (n = ring_.pop_n(batch_)) > 0; total += n) {
      // After a failure the records are discarded, so that the ring keeps draining.
      if (!failed() && !sink_->write(std::span<const Record>(batch_.data(), n)))
        latch(sink_->error());
    }
    if (stopping) break;
    if (total == 0) {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, kPollPeriod, [this] { return stop_.load(std::memory_order_acquire); });
    }
  }
  if (!sink_->close() && !failed()) latch(sink_->error());
}

}  // namespace spmscan
