// test_control_path.cpp: the control path never waits behind a heavy request — emergency_stop
// is answered and the outputs park before the heavy reply; SIGTERM parks and exits without it.
#include <string>

#include "daemon_fixture.hpp"
#include "heavy_request.hpp"
#include "record_log.hpp"

namespace spmscan::e2e {
namespace {

/// Points per fit and fits per batch of the heavy request: model.fit of 200000 points with n
/// chosen by BIC, several in one batch, takes many seconds on this machine whatever the range
/// check costs (the range check of the frame setters may become O(lines)).
constexpr int kFitPoints = 200000;
constexpr int kFits = 4;

/// A batch of kFits fits: the heavy request.
std::string heavy_batch() {
  std::string line = "[";
  for (int k = 0; k < kFits; ++k)
    line += (k ? "," : "") + heavy_fit_request(kFitPoints, 100 + k);
  return line + "]";
}

class ControlPathTest : public DaemonTest {
 protected:
  /// The daemon scanning (so that parking is a ramp), with room for the heavy line.
  void start_scanning() {
    json cfg = config();
    cfg["api"]["max_line_bytes"] = 64 << 20;
    ASSERT_TRUE(start(cfg));
    ASSERT_FALSE(ok("scan.start").is_null());
    ASSERT_FALSE(wait_state("scanning", 60s).is_null());
    ASSERT_TRUE(heavy_.connect(socket_path().string())) << heavy_.error();
    ASSERT_TRUE(heavy_.send_line(heavy_batch())) << heavy_.error();
    // Let the daemon read the line (the ordering below holds whether or not the fit started).
    std::this_thread::sleep_for(200ms);
  }

  RpcClient heavy_;
};

TEST_F(ControlPathTest, EmergencyStopAnswersAndParksBeforeAHeavyRequestsReply) {
  start_scanning();
  const json stop = client_.call("emergency_stop", nullptr, 30s);
  ASSERT_TRUE(stop.contains("result")) << stop.dump() << " " << client_.error();
  const json parked = wait_status(
      [](const json& s) {
        return s.value("state", "") == "fault" && s["outputs"].value("parked", false);
      },
      60s, "fault, parked");
  ASSERT_FALSE(parked.is_null());
  EXPECT_EQ(parked["outputs"]["amplifier_enable"], false);
  // Ordering: the heavy request's reply has not come yet (it would be waiting in the socket).
  const auto early = heavy_.read_line(50ms);
  ASSERT_FALSE(early) << "the heavy reply came before the emergency stop was parked: "
                      << early.value_or("").substr(0, 200);
  // It still comes, in one batch reply.
  const auto late = heavy_.read_line(600s);
  ASSERT_TRUE(late) << heavy_.error();
  const json replies = json::parse(*late);
  ASSERT_TRUE(replies.is_array()) << late->substr(0, 200);
  EXPECT_EQ(replies.size(), static_cast<std::size_t>(kFits));
}

TEST_F(ControlPathTest, SigtermDuringAHeavyRequestParksAndExitsZeroWithoutWaitingForIt) {
  start_scanning();
  ASSERT_EQ(stop(), 0) << "exit status after SIGTERM";
  // The exit did not wait for the heavy request: its connection closed without its reply.
  const auto reply = heavy_.read_line(10s);
  EXPECT_FALSE(reply) << "the heavy request was answered before the exit: "
                      << reply.value_or("").substr(0, 200);
  EXPECT_NE(stderr_text().find("stopped: outputs parked"), std::string::npos);
  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  ASSERT_FALSE(log.records.empty());
  const Record& end = log.records.back();
  EXPECT_NEAR(end.x_V, 0.0, 1e-9) << "x not parked at exit";
  EXPECT_NEAR(end.y_V, 0.0, 1e-9) << "y not parked at exit";
  EXPECT_EQ(end.enable, 0) << "amplifier enable still on at exit";
}

}  // namespace
}  // namespace spmscan::e2e
