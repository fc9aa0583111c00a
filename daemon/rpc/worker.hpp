// worker.hpp: the request worker — one thread running the API's "work" jobs in FIFO order.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace spmscan::rpc {

/// Why Worker::post() did not take a job.
enum class PostResult : unsigned char {
  kQueued,   ///< taken: it runs after every job posted before it
  kFull,     ///< max_jobs are waiting or running: refused at once, never blocks the caller
  kStopped,  ///< stop() was called
};

/// One thread running jobs one at a time, in the order they were posted, so that the API
/// thread (sessions, signals, watchdog, control methods) never waits behind a setter's
/// validation or a fit. post() never blocks. stop() discards what has not started; the job
/// running then finishes on its own (a job cannot be interrupted), and stop() waits for it at
/// most the given time.
class Worker {
 public:
  using Job = std::function<void()>;

  /// A worker holding at most max_jobs jobs (the running one included); starts its thread.
  explicit Worker(std::size_t max_jobs);
  ~Worker();  ///< stop() without a time limit
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  /// Queues `job` (any exception it throws is swallowed: jobs report through their own code).
  PostResult post(Job job);
  /// Refuses further jobs, drops the queued ones and waits up to `timeout` for the running one.
  /// True when the thread has ended (then joined); false when a job still runs after timeout.
  bool stop(std::chrono::milliseconds timeout);

  std::size_t pending() const;  ///< jobs queued or running
  std::size_t max_jobs() const { return max_jobs_; }

 private:
  void run();

  const std::size_t max_jobs_;
  mutable std::mutex mu_;
  std::condition_variable wake_, ended_;
  std::deque<Job> queue_;
  bool running_job_ = false;
  bool stopping_ = false;
  bool ended_flag_ = false;
  std::thread thread_;
};

}  // namespace spmscan::rpc
