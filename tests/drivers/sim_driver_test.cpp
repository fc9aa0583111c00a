// sim_driver_test.cpp: the sim driver's record is the physics — a separate SimPiezo fed the
// same volts gives the recorded true displacement bit for bit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "drivers/record_file.hpp"
#include "drivers/sim_driver.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

constexpr double kRate = 1e5;

TEST(SimDriver, DefaultsAreCreepDriftAndNoiseOffMechanicsOn) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json::object(), kRate).ok());
  const PiezoConfig& c = d.piezo_config();
  EXPECT_EQ(c.sample_rate_Hz, kRate);
  EXPECT_FALSE(c.creep.enabled);
  EXPECT_FALSE(c.drift.enabled);
  EXPECT_FALSE(c.noise.enabled);
  EXPECT_EQ(c.mechanics.order, PiezoConfig{}.mechanics.order);
  EXPECT_EQ(c.hysteresis.y_sat_nm, PiezoConfig{}.hysteresis.y_sat_nm);
  ASSERT_TRUE(
      d.configure(json{{"piezo", {{"creep", true}, {"drift", true}, {"mechanics", false}}}}, kRate)
          .ok());
  EXPECT_TRUE(d.piezo_config().creep.enabled);
  EXPECT_TRUE(d.piezo_config().drift.enabled);
  EXPECT_EQ(d.piezo_config().mechanics.order, 0);
}

// "creep" is a boolean (the default power law) or an object choosing the law and its constants.
TEST(SimDriver, CreepObjectChoosesTheLawAndNamesBadFields) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json{{"piezo", {{"creep", true}}}}, kRate).ok());
  EXPECT_EQ(d.piezo_config().creep.law, CreepLaw::kPower);
  const json log{{"law", "log"}, {"gamma_per_decade", 0.02}, {"t0_s", 0.5}};
  ASSERT_TRUE(d.configure(json{{"piezo", {{"creep", log}}}}, kRate).ok());
  EXPECT_TRUE(d.piezo_config().creep.enabled);
  EXPECT_EQ(d.piezo_config().creep.law, CreepLaw::kLog);
  EXPECT_EQ(d.piezo_config().creep.gamma_per_decade, 0.02);
  EXPECT_EQ(d.piezo_config().creep.t0_s, 0.5);
  ASSERT_TRUE(d.configure(json{{"piezo", {{"creep", {{"exponent", 0.1}}}}}}, kRate).ok());
  EXPECT_EQ(d.piezo_config().creep.exponent, 0.1);
  auto field = [&](const json& creep) {
    const auto r = d.configure(json{{"piezo", {{"creep", creep}}}}, kRate);
    return r.ok() ? std::string("ok") : r.error().field;
  };
  EXPECT_EQ(field({{"law", "stretched"}}), "driver.options.piezo.creep.law");
  EXPECT_EQ(field({{"exponent", 0.9}}), "driver.options.piezo.creep.exponent");
  EXPECT_EQ(field({{"gamma_per_decade", -1}}), "driver.options.piezo.creep.gamma_per_decade");
  EXPECT_EQ(field({{"tau", 1}}), "driver.options.piezo.creep.tau");
  EXPECT_EQ(field("yes"), "driver.options.piezo.creep");
  EXPECT_EQ(d.piezo_config().creep.exponent, 0.1) << "a refused configuration changes nothing";
}

// Runs blocks through a recording sim driver and replays the record's volts through fresh
// axes built from the same configuration, reset the same way.
void check_record_is_the_physics(const json& piezo) {
  test::TempDir dir;
  const std::string path = dir.file("sim.rec");
  SimDriver d;
  const auto info =
      d.configure(json{{"record_path", path}, {"fifo_samples", 1 << 16}, {"piezo", piezo}}, kRate);
  ASSERT_TRUE(info.ok()) << info.error().message();
  ASSERT_EQ(d.activate(), DriverCode::kOk) << d.last_error();
  constexpr int kBlocks = 30;
  constexpr std::size_t kN = 700;  // not a divisor of the 400-sample triangle
  for (int k = 0; k < kBlocks; ++k) {
    test::BlockData b(k * kN, kN, kRate, 280.0);
    const DriverCode c = d.write(b.block);
    ASSERT_TRUE(c == DriverCode::kOk || c == DriverCode::kUnderrun) << driver_code_text(c);
  }
  double px = 0, py = 0;
  ASSERT_TRUE(d.true_position(&px, &py));
  ASSERT_EQ(d.deactivate(), DriverCode::kOk) << d.last_error();

  const RecordFile f = read_record_file(path);
  EXPECT_EQ(f.sample_rate_hz, kRate);
  EXPECT_TRUE(f.has_true_position);
  ASSERT_EQ(f.records.size(), kBlocks * kN);
  auto x = SimPiezo::make(d.piezo_config());
  auto y = SimPiezo::make(d.piezo_config_y());
  ASSERT_TRUE(x.ok() && y.ok());
  x.value().reset(0);
  y.value().reset(0);
  double span_lo = 0, span_hi = 0;
  for (std::size_t i = 0; i < f.records.size(); ++i) {
    const Record& r = f.records[i];
    ASSERT_EQ(r.sample, i);
    ASSERT_EQ(r.true_x_nm, x.value().step(r.x_V)) << "sample " << i;
    ASSERT_EQ(r.true_y_nm, y.value().step(r.y_V)) << "sample " << i;
    span_lo = std::min(span_lo, r.true_x_nm);
    span_hi = std::max(span_hi, r.true_x_nm);
  }
  EXPECT_EQ(px, f.records.back().true_x_nm);
  EXPECT_EQ(py, f.records.back().true_y_nm);
  // ±280 V moves the default axis by several hundred nm each way: the physics did run.
  EXPECT_LT(span_lo, -500.0);
  EXPECT_GT(span_hi, 500.0);
}

TEST(SimDriver, RecordedTrueDisplacementIsWhatASeparatePiezoGives) {
  check_record_is_the_physics(json::object());
}

TEST(SimDriver, RecordIsThePhysicsWithCreepAndDriftToo) {
  check_record_is_the_physics(json{{"creep", true}, {"drift", true}});
}

TEST(SimDriver, RecordIsThePhysicsWithSelfHeatingToo) {
  check_record_is_the_physics(json{{"creep", true}, {"self_heating", {{"joule_per_nm_V", 1e-5}}}});
}

// "self_heating": a boolean (Y expands opposite to X) or an object with per-axis coefficients.
TEST(SimDriver, SelfHeatingOptionSetsBothAxesAndNamesBadFields) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json::object(), kRate).ok());
  EXPECT_FALSE(d.piezo_config().self_heating.enabled);
  ASSERT_TRUE(d.configure(json{{"piezo", {{"self_heating", true}}}}, kRate).ok());
  EXPECT_TRUE(d.piezo_config().self_heating.enabled);
  EXPECT_TRUE(d.piezo_config_y().self_heating.enabled);
  EXPECT_EQ(d.piezo_config().self_heating.tube_nm_per_K, SelfHeatingConfig{}.tube_nm_per_K);
  EXPECT_EQ(d.piezo_config_y().self_heating.tube_nm_per_K, -SelfHeatingConfig{}.tube_nm_per_K);
  const json heat{{"tube_nm_per_K", {30.0, 20.0}}, {"housing_to_ambient_W_per_K", 0.2}};
  ASSERT_TRUE(d.configure(json{{"piezo", {{"self_heating", heat}}}}, kRate).ok());
  EXPECT_EQ(d.piezo_config().self_heating.tube_nm_per_K, 30.0);
  EXPECT_EQ(d.piezo_config_y().self_heating.tube_nm_per_K, 20.0);
  EXPECT_EQ(d.piezo_config_y().self_heating.housing_nm_per_K,
            -SelfHeatingConfig{}.housing_nm_per_K);
  EXPECT_EQ(d.piezo_config_y().self_heating.housing_to_ambient_W_per_K, 0.2);
  auto field = [&](const json& h) {
    const auto r = d.configure(json{{"piezo", {{"self_heating", h}}}}, kRate);
    return r.ok() ? std::string("ok") : r.error().field;
  };
  const std::string path = "driver.options.piezo.self_heating.";
  EXPECT_EQ(field({{"tube_to_housing_W_per_K", 0.0}}), path + "tube_to_housing_W_per_K");
  EXPECT_EQ(field({{"tube_nm_per_K", {1.0}}}), path + "tube_nm_per_K");
  EXPECT_EQ(field({{"housing_nm_per_K", {1.0, 2e7}}}), path + "housing_nm_per_K");
  EXPECT_EQ(field({{"watts", 1}}), path + "watts");
  EXPECT_EQ(d.piezo_config().self_heating.tube_nm_per_K, 30.0) << "a refused one changes nothing";
}

// A backlash-dominated scanner: the Preisach part (±955 nm, 210 nm between the branches at
// 0 V) beside a play bank of ±1800 nm with 1200 nm between them, and two relays.
const json kBacklash = {
    {"play", {{"thresholds_V", {0.0, 60.0, 120.0}}, {"weights_nm_per_V", {1.0, 4.0, 3.0}}}},
    {"relays", {{"up_V", {50.0, -20.0}}, {"down_V", {-10.0, -90.0}}, {"weights_nm", {4.0, 2.0}}}}};

TEST(SimDriver, ReadsThePlayAndRelayBanks) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json{{"piezo", kBacklash}}, kRate).ok());
  const PiezoConfig& c = d.piezo_config();
  EXPECT_EQ(c.hysteresis.y_sat_nm, PiezoConfig{}.hysteresis.y_sat_nm);
  EXPECT_EQ(c.play.thresholds_V, (std::vector<double>{0.0, 60.0, 120.0}));
  EXPECT_EQ(c.play.weights_nm_per_V, (std::vector<double>{1.0, 4.0, 3.0}));
  EXPECT_EQ(c.relays.up_V, (std::vector<double>{50.0, -20.0}));
  EXPECT_EQ(c.relays.down_V, (std::vector<double>{-10.0, -90.0}));
  EXPECT_EQ(c.relays.weights_nm, (std::vector<double>{4.0, 2.0}));
  EXPECT_TRUE(c.mechanics.order > 0);  // the other options keep their defaults
  EXPECT_FALSE(c.creep.enabled);
}

TEST(SimDriver, RecordIsThePhysicsOfABacklashScanner) {
  check_record_is_the_physics(kBacklash);
}

TEST(SimDriver, BankErrorsNameTheOptionPath) {
  auto err = [](const json& edit) {
    SimDriver d;
    json piezo = kBacklash;
    piezo.merge_patch(edit);
    auto r = d.configure(json{{"piezo", piezo}}, kRate);
    EXPECT_FALSE(r.ok());
    return r.ok() ? ParamError{} : r.error();
  };
  const std::string p = "driver.options.piezo.";
  EXPECT_EQ(err({{"play", {{"thresholds_V", {0.0, "a", 120.0}}}}}).field,
            p + "play.thresholds_V[1]");
  EXPECT_EQ(err({{"play", {{"thresholds_V", 5.0}}}}).field, p + "play.thresholds_V");
  const ParamError order = err({{"play", {{"thresholds_V", {0.0, 60.0, 20.0}}}}});
  EXPECT_EQ(order.field, p + "play.thresholds_V[2]");
  EXPECT_EQ(order.allowed, "60 … 300 V");
  EXPECT_EQ(err({{"play", {{"weights_nm_per_V", {1.0, 4.0}}}}}).field, p + "play.weights_nm_per_V");
  EXPECT_EQ(err({{"play", {{"gain", 1}}}}).field, p + "play.gain");
  EXPECT_EQ(err({{"relays", {{"down_V", {60.0, -90.0}}}}}).field, p + "relays.down_V[0]");
  EXPECT_EQ(err({{"relays", {{"weights_nm", {4.0, -2.0}}}}}).field, p + "relays.weights_nm[1]");
  EXPECT_EQ(err({{"relays", {{"up_V", {50.0, -20.0, 1.0}}}}}).field, p + "relays.down_V");
  // A rejected configuration leaves the previous one in place.
  SimDriver d;
  ASSERT_TRUE(d.configure(json{{"piezo", kBacklash}}, kRate).ok());
  EXPECT_FALSE(d.configure(json{{"piezo", {{"play", {{"thresholds_V", {-1.0}}}}}}}, kRate).ok());
  EXPECT_EQ(d.piezo_config().play.thresholds_V.size(), 3u);
}

TEST(SimDriver, WithoutARecordTheTruePositionStillFollows) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json{{"fifo_samples", 1 << 16}}, kRate).ok());
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  double x = 1, y = 1;
  ASSERT_TRUE(d.true_position(&x, &y));
  EXPECT_NEAR(x, 0.0, 5.0);  // demagnetized at 0 V: ≈ 0 nm of a ±955 nm range
  test::BlockData b(0, 100, kRate, 280.0);
  ASSERT_NE(d.write(b.block), DriverCode::kNotActive);
  auto ref = SimPiezo::make(d.piezo_config());
  ASSERT_TRUE(ref.ok());
  ref.value().reset(0);
  double want = 0;
  for (double v : b.volts[0])
    want = ref.value().step(v);
  ASSERT_TRUE(d.true_position(&x, &y));
  EXPECT_EQ(x, want);
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

// A block the FIFO refuses must not move the piezo.
TEST(SimDriver, ARefusedBlockLeavesThePhysicsUntouched) {
  SimDriver d;
  ASSERT_TRUE(d.configure(json{{"fifo_samples", 100}}, 1.0).ok());  // 1 S/s: nothing drains
  ASSERT_EQ(d.activate(), DriverCode::kOk);
  test::BlockData a(0, 80, 1.0, 280.0);
  ASSERT_EQ(d.write(a.block), DriverCode::kOk);
  double x0, y0, x1, y1;
  ASSERT_TRUE(d.true_position(&x0, &y0));
  test::BlockData b(80, 80, 1.0, 280.0);
  EXPECT_EQ(d.write(b.block), DriverCode::kQueueFull);
  ASSERT_TRUE(d.true_position(&x1, &y1));
  EXPECT_EQ(x0, x1);
  EXPECT_EQ(y0, y1);
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
