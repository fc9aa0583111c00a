// test_notify.cpp: the systemd notify component against a datagram socket the test owns.
#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <boost/asio/io_context.hpp>

#include "service/notify.hpp"

namespace spmscan::service {
namespace {

using namespace std::chrono_literals;

/// The service manager's end: an AF_UNIX SOCK_DGRAM socket, as systemd's NOTIFY_SOCKET is.
class ManagerSocket {
 public:
  ManagerSocket() {
    char name[] = "/tmp/spmscan-notify-XXXXXX";
    dir_ = ::mkdtemp(name);
    path_ = dir_ + "/notify.sock";
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path_.copy(addr.sun_path, sizeof addr.sun_path - 1);
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~ManagerSocket() {
    ::close(fd_);
    ::unlink(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  bool bound() const { return bound_; }
  const std::string& path() const { return path_; }
  /// Every datagram waiting now, in order.
  std::vector<std::string> drain() {
    std::vector<std::string> got;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) return got;
      got.emplace_back(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string dir_, path_;
  int fd_ = -1;
  bool bound_ = false;
};

int count(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<int>(std::count(v.begin(), v.end(), s));
}

class NotifyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(manager_.bound());
    ::setenv("NOTIFY_SOCKET", manager_.path().c_str(), 1);
    ::setenv("WATCHDOG_USEC", "20000", 1);  // ping every 10 ms
    ::unsetenv("WATCHDOG_PID");
  }
  void TearDown() override {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
  }
  /// Runs the io_context (the "API thread") until `want` datagrams matching `what` arrived in
  /// total, or a 10 s guard passed; every datagram received is appended to seen_.
  bool run_until(const std::string& what, int want) {
    for (int i = 0; i < 1000; ++i) {
      io_.run_for(10ms);
      for (auto& d : manager_.drain())
        seen_.push_back(std::move(d));
      if (count(seen_, what) >= want) return true;
    }
    return false;
  }

  /// Runs the io_context for about `slices` × 10 ms, draining between slices (the datagram
  /// queue is short: an undrained socket would block the sender).
  void run_draining(int slices) {
    for (int i = 0; i < slices; ++i) {
      io_.run_for(10ms);
      for (auto& d : manager_.drain())
        seen_.push_back(std::move(d));
    }
  }

  ManagerSocket manager_;
  boost::asio::io_context io_;
  bool ready_ = false, alive_ = true;
  std::vector<std::string> seen_;
};

TEST_F(NotifyTest, ReadyThenWatchdogOnlyWhileAliveThenStopping) {
  Notifier n(
      io_, [this] { return ready_; }, [this] { return alive_; });
  EXPECT_TRUE(n.enabled());
  EXPECT_EQ(n.watchdog_period(), 10ms);
  n.start();
  run_draining(10);
  EXPECT_EQ(count(seen_, "READY=1"), 0) << "not ready yet";
  EXPECT_EQ(count(seen_, "WATCHDOG=1"), 0) << "no watchdog before READY=1";

  ready_ = true;
  ASSERT_TRUE(run_until("READY=1", 1));
  EXPECT_TRUE(n.readied());
  ASSERT_TRUE(run_until("WATCHDOG=1", 3));
  EXPECT_EQ(count(seen_, "READY=1"), 1);
  EXPECT_EQ(seen_.front(), "READY=1") << "READY=1 comes first";

  // The RT heartbeat stalls: every tick from now on finds alive() false and sends nothing.
  alive_ = false;
  seen_.clear();
  run_draining(15);
  EXPECT_EQ(count(seen_, "WATCHDOG=1"), 0);

  // It recovers: the pings resume.
  alive_ = true;
  ASSERT_TRUE(run_until("WATCHDOG=1", 2));

  n.status("scanning frame 3");
  n.status("scanning frame 3");  // unchanged: not resent
  n.stopping();
  for (auto& d : manager_.drain())
    seen_.push_back(std::move(d));
  EXPECT_EQ(count(seen_, "STATUS=scanning frame 3"), 1);
  EXPECT_EQ(count(seen_, "STOPPING=1"), 1);
}

TEST_F(NotifyTest, WithoutWatchdogUsecOnlyReady) {
  ::unsetenv("WATCHDOG_USEC");
  ready_ = true;
  Notifier n(
      io_, [this] { return ready_; }, [this] { return alive_; });
  EXPECT_EQ(n.watchdog_period(), 0us);
  n.start();
  ASSERT_TRUE(run_until("READY=1", 1));
  run_draining(10);
  EXPECT_EQ(count(seen_, "WATCHDOG=1"), 0);
}

TEST_F(NotifyTest, WithoutNotifySocketNothingHappens) {
  ::unsetenv("NOTIFY_SOCKET");
  ready_ = true;
  int asked = 0;
  Notifier n(
      io_, [&] { return ++asked, ready_; }, [&] { return ++asked, alive_; });
  EXPECT_FALSE(n.enabled());
  n.start();
  n.status("idle");
  n.stopping();
  io_.run_for(100ms);
  EXPECT_TRUE(manager_.drain().empty());
  EXPECT_EQ(asked, 0) << "the engine is not even asked";
  EXPECT_FALSE(n.readied());
}

}  // namespace
}  // namespace spmscan::service
