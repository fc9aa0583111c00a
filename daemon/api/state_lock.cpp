// state_lock.cpp: the exclusive flock on <state_dir>/spmscand.lock, with the holder's pid inside.
#include "api/state_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

namespace spmscan::api {

namespace {

/// The pid the holder wrote into the lock file, or "unknown" (it may not have written it yet).
std::string holder_pid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' '))
    pid.pop_back();
  const bool digits = !pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos;
  return digits ? pid : std::string("unknown");
}

}  // namespace

StateLock::StateLock(StateLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      outcome_(other.outcome_),
      path_(std::move(other.path_)),
      message_(std::move(other.message_)) {}

StateLock& StateLock::operator=(StateLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
    outcome_ = other.outcome_;
    path_ = std::move(other.path_);
    message_ = std::move(other.message_);
  }
  return *this;
}

StateLock::~StateLock() {
  release();
}

void StateLock::release() {
  // The file stays: unlinking it would let a third daemon lock a new inode beside a holder.
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

StateLock StateLock::acquire(const std::string& state_dir) {
  StateLock lock;
  lock.path_ = state_dir + "/spmscand.lock";
  std::error_code ec;
  std::filesystem::create_directories(state_dir, ec);
  const int fd = ::open(lock.path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0640);
  if (fd < 0) {
    lock.message_ = "cannot create the lock file " + lock.path_ + ": " + std::strerror(errno) +
                    "; the state directory is not locked";
    return lock;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      lock.outcome_ = Outcome::kHeld;
      lock.message_ = "the state directory " + state_dir + " is in use by another spmscand (pid " +
                      holder_pid(fd) + " holds " + lock.path_ +
                      "); give each daemon its own state_dir";
    } else {
      lock.message_ = "cannot lock " + lock.path_ + ": " + std::strerror(err) +
                      "; the state directory is not locked";
    }
    ::close(fd);
    return lock;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // Locked all the same; only the message of a second daemon loses the pid.
  }
  lock.fd_ = fd;
  lock.outcome_ = Outcome::kLocked;
  return lock;
}

}  // namespace spmscan::api
