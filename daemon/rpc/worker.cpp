// worker.cpp: the request worker — one thread running the API's "work" jobs in FIFO order.
#include "rpc/worker.hpp"

#include <csignal>
#include <utility>

#include <pthread.h>

namespace spmscan::rpc {

Worker::Worker(std::size_t max_jobs) : max_jobs_(max_jobs) {
  // The service's signals stay on the API thread (its signal_set): block them here.
  sigset_t service_signals, previous;
  sigemptyset(&service_signals);
  for (int s : {SIGTERM, SIGINT, SIGHUP})
    sigaddset(&service_signals, s);
  pthread_sigmask(SIG_BLOCK, &service_signals, &previous);
  thread_ = std::thread([this] { run(); });
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
}

Worker::~Worker() {
  stop(std::chrono::milliseconds::max());
}

PostResult Worker::post(Job job) {
  std::lock_guard lock(mu_);
  if (stopping_) return PostResult::kStopped;
  if (queue_.size() + (running_job_ ? 1 : 0) >= max_jobs_) return PostResult::kFull;
  queue_.push_back(std::move(job));
  wake_.notify_one();
  return PostResult::kQueued;
}

bool Worker::stop(std::chrono::milliseconds timeout) {
  std::deque<Job> dropped;  // destroyed outside the lock
  {
    std::unique_lock lock(mu_);
    stopping_ = true;
    dropped.swap(queue_);
    wake_.notify_all();
    const bool ended = timeout == std::chrono::milliseconds::max()
                           ? (ended_.wait(lock, [this] { return ended_flag_; }), true)
                           : ended_.wait_for(lock, timeout, [this] { return ended_flag_; });
    if (!ended) return false;
  }
  if (thread_.joinable()) thread_.join();
  return true;
}

std::size_t Worker::pending() const {
  std::lock_guard lock(mu_);
  return queue_.size() + (running_job_ ? 1 : 0);
}

void Worker::run() {
  std::unique_lock lock(mu_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) break;  // checked between jobs: nothing queued starts after stop()
    Job job = std::move(queue_.front());
    queue_.pop_front();
    running_job_ = true;
    lock.unlock();
    try {
      job();
    } catch (...) {  // NOLINT(bugprone-empty-catch): a job reports its own failures
    }
    job = nullptr;
    lock.lock();
    running_job_ = false;
  }
  ended_flag_ = true;
  ended_.notify_all();
}

}  // namespace spmscan::rpc
