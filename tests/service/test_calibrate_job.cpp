// test_calibrate_job.cpp: the calibration job on a simulated piezo's sensor — runs, cancels,
// failures, and the profile it saves read back by the profile codec.
#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "api/calibrate_job.hpp"
#include "api/calibrate_profile.hpp"
#include "calib_sim_player.hpp"
#include "codec/fields.hpp"
#include "codec/model_json.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr double kRate = 10000.0;

// A short sequence (a few seconds per axis): what the e2e test runs through the daemon.
CalibSequenceOptions short_options() {
  CalibSequenceOptions o;
  o.settle_cycles = 1;
  o.recorded_cycles = 1;
  o.minor_turns = 4;
  o.hold_s = 0.5;
  return o;
}

api::CalibPlan make_plan(const CalibSequenceOptions& o = short_options()) {
  api::CalibPlan plan;
  plan.profile = "cal";
  plan.sample_rate_hz = kRate;
  plan.poll_s = 0.005;
  for (int a = 0; a < 2; ++a) {
    auto seq =
        calib_sequence({.max_volts = 300.0, .slew_v_per_s = 3e4, .sample_rate_hz = kRate}, o);
    EXPECT_TRUE(seq.ok());
    plan.axes.push_back({a, seq.value(), 0.0});
  }
  return plan;
}

// Records what the job saves.
struct Saved {
  int calls = 0;
  std::string name;
  config::ModelProfile profile;
  api::CalibSave save() {
    return [this](const std::string& n, const config::ModelProfile& p, const std::atomic<bool>&) {
      ++calls;
      name = n;
      profile = p;
      return Result<bool>(true);
    };
  }
};

json wait_over(const api::CalibJob& job, std::chrono::seconds timeout = 180s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (job.busy() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(job.busy()) << "the job did not end in " << timeout.count() << " s";
  return job.status();
}

TEST(CalibJob, PlaysBothAxesIdentifiesFromTheSensorAndSavesAProfileThatReadsBack) {
  auto player = std::make_shared<SimPlayer>(kRate);
  api::CalibJob job(player);
  EXPECT_EQ(job.status()["state"], "idle");
  Saved saved;
  ASSERT_TRUE(job.begin(make_plan(), saved.save()));
  const json s = wait_over(job);
  ASSERT_EQ(s["state"], "done") << s.dump(2);
  EXPECT_EQ(player->starts.load(), 2);
  EXPECT_EQ(s["progress"], 1.0);
  EXPECT_TRUE(s["error"].is_null());
  EXPECT_EQ(s["result"]["profile"], "cal");
  for (const char* axis : {"x", "y"}) {
    const json& r = s["result"][axis];
    ASSERT_TRUE(r.is_object()) << axis;
    EXPECT_GT(r["mean_rel_percent"].get<double>(), 0.0);
    EXPECT_LT(r["mean_rel_percent"].get<double>(), 5.0);
    EXPECT_GT(r["predicted_residual_percent"].get<double>(), 0.0);
    const std::string law = r["creep"]["chosen"];
    EXPECT_TRUE(law == "log" || law == "modes") << law;
    EXPECT_TRUE(r["minor_loop"]["law"].is_object());
    std::printf("%s: <delta> %.3f %%, creep %s, minor %s, predicted %.3f %%\n", axis,
                r["mean_rel_percent"].get<double>(), law.c_str(),
                r["minor_loop"]["chosen"].get<std::string>().c_str(),
                r["predicted_residual_percent"].get<double>());
  }
  ASSERT_EQ(saved.calls, 1);
  EXPECT_EQ(saved.name, "cal");
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(saved.profile.loops[i].by, 800.0);  // ±300 V → about ±955 nm
    EXPECT_LT(saved.profile.loops[i].by, 1100.0);
    EXPECT_TRUE(saved.profile.creep[i].has_value());
  }
  // Decode what is encoded: the saved profile reads back unchanged.
  config::ModelProfile back;
  api::read_profile(json::parse(api::profile_json(saved.profile).dump()), "", back);
  EXPECT_EQ(back, saved.profile);
}

TEST(CalibJob, CancelDuringThePlayStopsItAndSavesNothing) {
  auto player = std::make_shared<SimPlayer>(kRate, 5.0);  // 5 samples per ms: a minute a play
  api::CalibJob job(player);
  Saved saved;
  ASSERT_TRUE(job.begin(make_plan(), saved.save()));
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (job.status()["progress"].get<double>() == 0.0 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  const json during = job.status();
  EXPECT_EQ(during["state"], "running");
  EXPECT_EQ(during["axis"], "x");
  EXPECT_GT(during["progress"].get<double>(), 0.0);
  EXPECT_FALSE(job.begin(make_plan(), saved.save())) << "a second run while one runs";
  EXPECT_TRUE(job.cancel());
  const json s = wait_over(job, 10s);
  EXPECT_EQ(s["state"], "cancelled");
  EXPECT_GE(player->stops.load(), 1);
  EXPECT_EQ(player->starts.load(), 1) << "the Y axis must not play after a cancel";
  EXPECT_EQ(saved.calls, 0);
  EXPECT_FALSE(job.cancel()) << "nothing runs any more";
}

TEST(CalibJob, AFaultDuringThePlayFailsTheRunAndSavesNothing) {
  auto player = std::make_shared<SimPlayer>(kRate);
  player->ending = engine::PlayOutcome::kFault;
  api::CalibJob job(player);
  Saved saved;
  ASSERT_TRUE(job.begin(make_plan(), saved.save()));
  const json s = wait_over(job);
  EXPECT_EQ(s["state"], "failed");
  EXPECT_NE(s["error"].get<std::string>().find("fault"), std::string::npos) << s["error"];
  EXPECT_EQ(saved.calls, 0);
}

TEST(CalibJob, ARefusedPlayFailsWithTheRefusalAndAFailedSaveFailsTheRun) {
  auto player = std::make_shared<SimPlayer>(kRate);
  player->refuse = true;
  api::CalibJob job(player);
  Saved saved;
  ASSERT_TRUE(job.begin(make_plan(), saved.save()));
  json s = wait_over(job);
  EXPECT_EQ(s["state"], "failed");
  EXPECT_NE(s["error"].get<std::string>().find("the test's player refuses"), std::string::npos);
  // The job runs again after a failure; a save that fails fails the run.
  player->refuse = false;
  ASSERT_TRUE(job.begin(make_plan(),
                        [](const std::string&, const config::ModelProfile&,
                           const std::atomic<bool>&) -> Result<bool> {
                          return ParamError{"/profile", "cal", "saved", "disk full", {}};
                        }));
  s = wait_over(job);
  EXPECT_EQ(s["state"], "failed");
  EXPECT_NE(s["error"].get<std::string>().find("disk full"), std::string::npos);
}

TEST(CalibProfile, AnIdentificationTheCodecRefusesIsNotSavedAndNamesTheMember) {
  CalibIdentification id;
  id.loop.params = LoopParams{};
  id.hce.minor_split_exponent = 10.0;  // beyond the codec's 0.5 … 4
  const auto p = api::calib_profile(config::ModelProfile{}, {&id, nullptr}, "t");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().field, "/minor_split_exponent") << p.error().message();  // X's p
  id.hce.minor_split_exponent = 1.5;
  const auto good = api::calib_profile(config::ModelProfile{}, {&id, nullptr}, "t");
  ASSERT_TRUE(good.ok()) << good.error().message();
  EXPECT_EQ(good->hce[0].minor_split_exponent, 1.5);
  EXPECT_EQ(good->hce[1], HceOptions{}) << "the axis not calibrated keeps the base's law";
  EXPECT_TRUE(good->creep[0].has_value());
  EXPECT_FALSE(good->creep[1].has_value());
}

}  // namespace
}  // namespace spmscan::service_test
