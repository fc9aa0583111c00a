// test_fit_control.cpp: a long model.fit (100 000 points from a CSV of the data directory) runs on
// the request worker while status.get shows it and emergency_stop is answered; model.fit.cancel
// ends it (issue 11 §2).
#include <cmath>
#include <fstream>
#include <numbers>

#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

constexpr int kPoints = 100000;

class FitControlTest : public DaemonTest {
 protected:
  // A noisy 5-cycle hysteretic loop (as heavy_request.hpp's) in <state>/data/<name>.
  void write_csv(const std::string& name) {
    std::ofstream f(state_dir() / "data" / name);
    f << "drive_V,displacement_nm\n";
    f.precision(8);
    for (int i = 0; i < kPoints; ++i) {
      const double t = 10.0 * std::numbers::pi * i / kPoints;
      const double v = 100.0 * std::sin(t);
      const double noise = 0.5 * std::sin(12345.678 * i);  // deterministic, noise-like
      f << v << "," << 3.0 * v - 40.0 * std::cos(t) + noise << "\n";
    }
  }
  RpcClient fitter_;
};

TEST_F(FitControlTest, StatusAndEmergencyStopAnswerDuringALongFitAndCancelEndsIt) {
  ASSERT_TRUE(start());
  ASSERT_TRUE(fs::is_directory(state_dir() / "data"));
  write_csv("long.csv");
  ASSERT_TRUE(fitter_.connect(socket_path().string())) << fitter_.error();
  ASSERT_TRUE(fitter_.send_line(
      R"({"jsonrpc":"2.0","id":7,"method":"model.fit","params":{"axis":"x","csv":"long.csv"}})"));

  // status.get (the control path) shows the fit while it runs.
  const json running =
      wait_status([](const json& s) { return s["fit"].is_object() && s["fit"]["iterations"] > 0; },
                  120s, "a running fit with iterations");
  ASSERT_FALSE(running.is_null());
  EXPECT_EQ(running["fit"]["points"], kPoints);
  EXPECT_EQ(running["fit"]["model"], "improved");
  EXPECT_GE(running["fit"]["elapsed_s"].get<double>(), 0.0);
  std::cout << "[measured] running fit: " << running["fit"].dump() << "\n";

  // emergency_stop is answered while the fit still runs (its reply has not come).
  const json stop = client_.call("emergency_stop", nullptr, 30s);
  ASSERT_TRUE(stop.contains("result")) << stop.dump();
  const json during = ok("status.get");
  ASSERT_TRUE(during["fit"].is_object()) << "the fit ended before the cancel: " << during.dump();
  EXPECT_FALSE(fitter_.read_line(0ms)) << "the fit replied before it was cancelled";

  // model.fit.cancel ends it: its reply is the cancellation, and status.get shows none.
  const json cancel = ok("model.fit.cancel");
  EXPECT_EQ(cancel["cancelled"], true) << cancel.dump();
  const auto line = fitter_.read_line(120s);
  ASSERT_TRUE(line) << fitter_.error();
  const json reply = json::parse(*line);
  ASSERT_TRUE(reply.contains("error")) << line->substr(0, 300);
  EXPECT_EQ(reply["error"]["code"], -32001);
  EXPECT_NE(reply["error"]["message"].get<std::string>().find("cancelled"), std::string::npos);
  EXPECT_TRUE(ok("status.get")["fit"].is_null());
  EXPECT_EQ(ok("model.fit.cancel")["cancelled"], false);
  // The daemon still fits: a path outside the data directory is refused by name.
  const json outside = refused("model.fit", {{"axis", "x"}, {"csv", "../state/tunables.json"}});
  EXPECT_EQ(outside["data"]["field"], "/csv") << outside.dump();
}

}  // namespace
}  // namespace spmscan::e2e
