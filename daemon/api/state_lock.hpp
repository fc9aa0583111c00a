// state_lock.hpp: one daemon per state directory — an exclusive flock on <state_dir>/spmscand.lock.
#pragma once

#include <string>

namespace spmscan::api {

/// The lock that keeps a second spmscand off a state directory in use (two daemons would
/// overwrite each other's tunables.json). Held from acquire() until destruction or the process
/// ends (the kernel drops a flock with its last descriptor, so a crash leaves no stale lock).
class StateLock {
 public:
  /// What acquire() achieved.
  enum class Outcome {
    kLocked,       ///< this process holds the lock
    kHeld,         ///< another process holds it: do not start
    kUnavailable,  ///< the lock file cannot be created (an unwritable directory): not locked
  };

  StateLock() = default;  ///< not locked (kUnavailable, no message)
  StateLock(StateLock&& other) noexcept;
  StateLock& operator=(StateLock&& other) noexcept;
  StateLock(const StateLock&) = delete;
  StateLock& operator=(const StateLock&) = delete;
  ~StateLock();

  /// Creates `state_dir` when missing, opens <state_dir>/spmscand.lock (0640, no symlinks),
  /// takes flock(LOCK_EX | LOCK_NB) and writes this process' pid into it. The message of kHeld
  /// names the path and the holder's pid; that of kUnavailable the path and the error.
  static StateLock acquire(const std::string& state_dir);

  Outcome outcome() const { return outcome_; }
  const std::string& message() const { return message_; }  ///< why not kLocked ("" if locked)
  const std::string& path() const { return path_; }        ///< <state_dir>/spmscand.lock

 private:
  void release();

  int fd_ = -1;
  Outcome outcome_ = Outcome::kUnavailable;
  std::string path_;
  std::string message_;
};

}  // namespace spmscan::api
