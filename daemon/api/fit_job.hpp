// fit_job.hpp: the model.fit in progress — one at a time, its progress, its cancellation.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "fit/fit.hpp"

namespace spmscan::api {

/// The one model.fit that may run (on the request worker). The worker writes it, the control
/// path (status.get, model.fit.cancel on the API thread) reads and cancels it: atomics only, so
/// neither ever waits for the other.
class FitJob {
 public:
  /// Claims the slot for a fit of `points` points; `model` is a static string ("improved",
  /// "1995" or a family's registry name). False when a fit already runs.
  bool begin(std::size_t points, const char* model);
  void end();  ///< frees the slot

  /// The FitStopCheck for lib/fit: counts the iterations, true once cancel() was called.
  FitStopCheck stop_check();
  /// True when the running fit was asked to stop (then its result is discarded).
  bool cancelled() const { return cancel_.load(std::memory_order_acquire); }

  /// Asks the running fit to stop at its next iteration; false when none runs.
  bool cancel();

  /// {"model", "points", "iterations", "elapsed_s", "cancelling"}, or null when none runs.
  nlohmann::json status() const;

 private:
  std::atomic<bool> running_{false};
  std::atomic<bool> cancel_{false};
  std::atomic<const char*> model_{""};
  std::atomic<std::uint64_t> points_{0};
  std::atomic<std::uint64_t> iterations_{0};
  std::atomic<std::int64_t> started_ns_{0};
};

/// Frees the FitJob's slot when the fit's scope ends (reply, error or exception).
class FitSlot {
 public:
  explicit FitSlot(FitJob& job) : job_(job) {}
  ~FitSlot() { job_.end(); }
  FitSlot(const FitSlot&) = delete;
  FitSlot& operator=(const FitSlot&) = delete;

 private:
  FitJob& job_;
};

}  // namespace spmscan::api
