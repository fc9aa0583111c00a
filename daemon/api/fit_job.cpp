// fit_job.cpp: the running model.fit's slot, its progress counters and its cancel flag.
#include "api/fit_job.hpp"

namespace spmscan::api {

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

bool FitJob::begin(std::size_t points, const char* model) {
  bool expected = false;
  if (!running_.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) return false;
  cancel_.store(false, std::memory_order_release);
  model_.store(model, std::memory_order_relaxed);
  points_.store(points, std::memory_order_relaxed);
  iterations_.store(0, std::memory_order_relaxed);
  started_ns_.store(now_ns(), std::memory_order_release);
  return true;
}

void FitJob::end() {
  running_.store(false, std::memory_order_release);
}

FitStopCheck FitJob::stop_check() {
  return [this] {
    iterations_.fetch_add(1, std::memory_order_relaxed);
    return cancel_.load(std::memory_order_acquire);
  };
}

bool FitJob::cancel() {
  if (!running_.load(std::memory_order_acquire)) return false;
  cancel_.store(true, std::memory_order_release);
  return true;
}

nlohmann::json FitJob::status() const {
  if (!running_.load(std::memory_order_acquire)) return nullptr;
  const double elapsed = 1e-9 * static_cast<double>(now_ns() - started_ns_.load());
  return {{"model", model_.load(std::memory_order_relaxed)},
          {"points", points_.load(std::memory_order_relaxed)},
          {"iterations", iterations_.load(std::memory_order_relaxed)},
          {"elapsed_s", elapsed},
          {"cancelling", cancel_.load(std::memory_order_acquire)}};
}

}  // namespace spmscan::api
